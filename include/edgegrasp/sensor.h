/**
 * \file sensor.h
 * \brief What kind of depth sensor made a frame, and how noisy its depth is: the
 * thresholds of the edge labelling follow from it (applySensor()).
 */
#pragma once

#include <edgegrasp/filters/edge_params.h>

#include <cstddef>
#include <string>

namespace edgegrasp {

/**
 * Depth noise model of one sensor kind.
 *
 * Triangulating sensors (structured light, active stereo) measure a disparity d = f·b/z
 * with noise σd and a quantization step δd (px), so depth noise and depth steps grow as
 * z²: σz = z²·σd/(f·b), Δz = z²·δd/(f·b), with f the depth imager's focal length (px,
 * at the resolution the depth is computed) and b the baseline (m). Time-of-flight
 * sensors measure phase: σz = tof_sigma_m + tof_sigma_quad_m·z², nearly flat over the
 * table-top range, but pixels straddling a depth jump return a depth between the two
 * surfaces (flying pixels) and light bouncing in concave corners lengthens the depth
 * there (multipath).
 */
struct SensorModel {
  enum class Kind {
    Unspecified,     ///< unknown sensor: the edge parameters are used as given
    StructuredLight, ///< Kinect v1, Asus Xtion, PrimeSense Carmine
    ActiveStereo,    ///< Intel RealSense D4xx
    TimeOfFlight     ///< Kinect One (v2), Azure Kinect
  };
  Kind kind = Kind::Unspecified;
  /** Preset or profile name (kinect_v1, ...), empty when unspecified. */
  std::string name;

  /** Triangulating sensors: baseline (m), depth-imager focal length (px), disparity
   * noise and quantization step (px). */
  double baseline_m = 0.0;
  double focal_px = 0.0;
  double disparity_sigma_px = 0.0;
  double disparity_step_px = 0.0;

  /** Time of flight: σz(z) = tof_sigma_m + tof_sigma_quad_m·z² (m, z in m). */
  double tof_sigma_m = 0.0;
  double tof_sigma_quad_m = 0.0;

  /** Triangulating sensors match blocks of this many pixels (at the depth imager's
   * resolution): their depth noise is correlated over about that width, so smoothing
   * does not reduce it. The renderer correlates its noise over it; 0 = independent
   * pixels. Active stereo: half of it is how far a depth jump spreads (rampPx()), for
   * the renderer's ramps and the ramp pre-filter; 0 turns both off. */
  double correlation_px = 0.0;

  /** The range the sensor measures well (m); the edge labelling treats depth beyond
   * max_range_m as missing. */
  double min_range_m = 0.0;
  double max_range_m = 0.0;

  /** One pixel's axial depth noise (m) at depth z; 0 when unspecified. */
  double
  axialSigma(double z) const;
  /** Depth quantization step (m) at depth z; 0 when the sensor has none worth
   * modelling. */
  double
  depthStep(double z) const;

  /** Active stereo: how far (px of an image of focal length image_focal_px; ≤ 0: the
   * depth imager's) block matching spreads a depth jump onto the farther surface, half
   * the matching window: correlation_px/2·image_focal_px/focal_px, rounded, at most 50.
   * 0 for other sensor kinds and when correlation_px is 0. */
  int
  rampPx(double image_focal_px = 0.0) const;

  /** Empty when valid, else one sentence naming the bad field. */
  std::string
  validate() const;

  /** Kinect v1: structured light, b = 7.5 cm, f = 580 px, σd = 0.087 px (2.0 mm at 1
   * m), 1/8 px disparity steps (2.9 mm at 1 m), 0.5–4.5 m. */
  static SensorModel
  kinectV1();
  /** Kinect One: time of flight, σz = 1.2 mm + 0.3 mm·z² (1.5 mm at 1 m), 0.5–4.5 m. */
  static SensorModel
  kinectOne();
  /** RealSense D415: active stereo, b = 55 mm, f = 1000 px (1280x720 depth, the
   * datasheet's 65° field of view), σd = 0.08 px (1.5 mm at 1 m), 0.3–3 m. */
  static SensorModel
  realsenseD415();
  /** RealSense D435: active stereo, b = 50 mm, f = 384 px (640x480 depth), σd = 0.08 px
   * (4.2 mm at 1 m), 0.3–3 m. */
  static SensorModel
  realsenseD435();
  /** The preset called `name` (kinect_v1, kinect_one, realsense_d415, realsense_d435);
   * false when there is none. */
  static bool
  preset(const std::string& name, SensorModel& out);
  /** "kinect_v1, kinect_one, realsense_d415, realsense_d435". */
  static const char*
  presetNames();

  static const char*
  kindName(Kind kind);
  /** structured_light, active_stereo, time_of_flight; false for anything else. */
  static bool
  parseKind(const std::string& text, Kind& kind);
};

/** A DD jump between 4-neighbours must exceed this many σ of their difference
 * (√2·σ(z)) plus one quantization step, on top of the relative and absolute jump
 * thresholds (filters::EdgeParams::dd_noise_sigmas). */
constexpr float kDdNoiseSigmas = 3.0f;

/**
 * Edge parameters for frames of `sensor` seen with focal length `image_focal_px` (the
 * frame's own pixels; 0 = the sensor's focal_px, or 525 when it has none): the depth
 * noise model (used by the crease and DD tests), the DD noise floor of kDdNoiseSigmas,
 * the far end of the depth window cut to the sensor's range, and the crease baseline:
 * long enough that noise of σ(1 m) at the three chord ends of a frame at 1 m bends the
 * chords by less than the continuation angle, 2·atan(σ/chord) ≤ crease_low_angle_deg
 * (never shorter than the given crease_step_px; a Kinect v1 at f = 525 px gives its 5
 * px, a D435 aligned to 613 px colour 13 px). An unspecified sensor leaves `edges` as
 * it is.
 */
filters::EdgeParams
applySensor(const SensorModel& sensor, filters::EdgeParams edges,
            double image_focal_px = 0.0);

/** What prefilterDepth() removed. */
struct PrefilterCounts {
  /** Time of flight: pixels between the two sides of a depth jump. */
  std::size_t flying = 0;
  /** Active stereo: pixels of small islands cut off by depth jumps all round. */
  std::size_t speckle = 0;
  /** Active stereo: pixels inside a depth jump spread over several pixels. */
  std::size_t ramp = 0;
};

/**
 * The sensor's own artefacts, removed in place before edge labelling (set to NaN, so
 * the DD test sees the jump across them): flying pixels of time-of-flight sensors (a
 * pixel whose depth lies between its two neighbours along a row, column or diagonal, at
 * one or two pixels, more than the jump threshold from each; not in the 2-pixel frame
 * border); speckles of stereo sensors (4-connected islands of fewer than
 * kMaxSpecklePx·(w·h)/(640·480) pixels whose every border step is a depth jump, as
 * cv::filterSpeckles finds them in disparity), then stereo ramps: with k =
 * SensorModel::rampPx(image_focal_px), a pixel whose neighbours k pixels before and
 * after it along a row or column differ by more than twice the jump threshold, whose
 * depth lies in the middle half of that step, and beside which the depth changes by
 * less than a quarter of the step over the next k pixels on either side (a jump the
 * block matcher spread out, not a slanted surface; pixels within 2k of the frame's
 * edge along that row or column are not tested that way). Structured light and
 * unspecified sensors: nothing. `edges` gives the jump threshold (use applySensor()'s);
 * image_focal_px is the frame's focal length (≤ 0: the depth imager's).
 */
PrefilterCounts
prefilterDepth(const SensorModel& sensor, const filters::EdgeParams& edges,
               filters::OrganizedXYZ& xyz, double image_focal_px = 0.0);

/** Largest stereo speckle (px) at 640x480; scaled with the image area. */
constexpr int kMaxSpecklePx = 60;

} // namespace edgegrasp
