/**
 * \file edge_params.h
 * \brief Parameters of the organized edge labelling (DD + CD with convex/concave) and
 * the non-template labelling routine every filter front-end calls.
 */
#pragma once

#include <edgegrasp/filters/organized_xyz.h>

#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace filters {

/** Every tunable of the edge labelling, with units. Defaults start from the authors'
 * OSD set (METHOD.md) where one exists; the DD test is PCL's scale-aware jump test. */
struct EdgeParams {
  /** Depth window: depth outside [min, max] counts as missing. OSD: 0.1..8 m. max is
   * at most 10^6 times min (the smoothing's sums are then exact). */
  float min_depth_m = 0.1f;
  float max_depth_m = 8.0f;
  /** Band at the image border where no edge is reported. OSD: 5 px. */
  int border_px = 5;
  /** Region of interest in pixels; roi_width/height 0 = up to the image border. Pixels
   * outside the ROI count as missing. */
  int roi_u0 = 0;
  int roi_v0 = 0;
  int roi_width = 0;
  int roi_height = 0;
  /** A depth jump between 4-neighbours is a DD when it exceeds
   * max(depth_jump_ratio * z, depth_jump_min_m), z the nearer depth (and the noise
   * floor of dd_noise_sigmas; see jumpThreshold()). */
  float depth_jump_ratio = 0.02f;
  float depth_jump_min_m = 0.01f;
  /** How far (px) to look across missing depth for a farther surface: a valid pixel
   * whose neighbour is missing is a shadowed DD when the first valid pixel within this
   * distance is farther by more than the jump threshold; otherwise a NaN boundary. */
  int shadow_search_px = 40;
  /** A valid pixel beside missing depth that holds no return out to the edge of the
   * frame (or of the ROI) along its row or column is a DD toward the gap (EDGE_DD |
   * EDGE_OPEN): a surface seen against nothing (a background out of range, or masked
   * away) has its silhouette there. Off: such pixels are NaN boundaries, as beside any
   * other gap. Never open: a pixel whose missing neighbour lies outside the ROI, or in
   * a column with no depth in any row at the frame's (or ROI's) side, the band a stereo
   * camera leaves without depth: both are like the frame's edge. Not for clouds cropped
   * through the objects themselves (the crop's edge would become their silhouette). */
  bool open_gaps_are_dd = true;
  /** Radius (px) of the edge-preserving box smoothing applied before the crease test.
   */
  int smooth_radius_px = 2;
  /** Baseline (px) of the crease test: the 3D chords p-s..p and p..p+s are compared. */
  int crease_step_px = 5;
  /** Bend angle (deg) between the two chords that seeds a CD edge (hysteresis high). */
  float crease_angle_deg = 35.0f;
  /** Bend angle (deg) that continues a CD edge from a seed (hysteresis low). */
  float crease_low_angle_deg = 22.0f;
  /** A crease bends about as much over twice the baseline; a smooth surface (a cylinder
   * seen near its silhouette) about twice as much. Candidates whose bend over 2·step
   * exceeds this ratio times the bend over step are smooth, not CD. */
  float crease_scale_ratio_max = 1.5f;
  /** The sensor's depth noise, one pixel: σ(z) = noise_sigma_const_m +
   * noise_sigma_quad_m·z² (m, z in m), and its depth quantization step
   * noise_step_quad_m·z². The defaults are a Kinect v1's σ (2 mm at 1 m, growing as
   * z²); edgegrasp::applySensor() sets all three from a sensor model. */
  float noise_sigma_const_m = 0.0f;
  float noise_sigma_quad_m = 0.002f;
  float noise_step_quad_m = 0.0f;
  /** A bend counts as a crease only when it exceeds the bend crease_noise_sigmas·σ(z)
   * gives two chords, 2·atan(crease_noise_sigmas·σ(z) / chord). 0 = off. See README for
   * the measurement behind 1. */
  float crease_noise_sigmas = 1.0f;
  /** A DD jump must also exceed dd_noise_sigmas·√2·σ(z) + one quantization step (the
   * noise of the difference of two neighbours). 0 = off (the default: the relative
   * threshold alone, as tuned on Kinect v1 frames); applySensor() sets 3. */
  float dd_noise_sigmas = 0.0f;
  /** DD components (8-connected) with fewer pixels are removed. */
  int min_component_px = 6;
  /** CD components (8-connected, same type) with fewer pixels are removed: depth
   * quantization on slanted planes leaves short false creases. */
  int min_cd_component_px = 12;
  /** Threads the labeller runs on: the frame is cut into this many bands of rows (at
   * most one per 16 rows), each stage running its bands at once. 0 = one per hardware
   * thread. The labels are the same for every value. */
  int threads = 1;

  /** Empty when valid, otherwise one sentence naming the bad field and what was
   * expected. */
  std::string
  validate() const;

  /** One pixel's depth noise σ(z) (m). */
  float
  noiseSigma(float z) const
  {
    return noise_sigma_const_m + noise_sigma_quad_m * z * z;
  }

  /** Smallest depth step (m) between 4-neighbours that counts as a discontinuity at
   * depth z (the nearer of the two): PCL's scale-aware jump test, with the sensor's
   * noise floor when dd_noise_sigmas > 0. */
  float
  jumpThreshold(float z) const
  {
    const float r = depth_jump_ratio * z;
    const float t = r < depth_jump_min_m ? depth_jump_min_m : r; // std::max(r, min)
    if (!(dd_noise_sigmas > 0.0f))
      return t;
    const float floor =
        dd_noise_sigmas * 1.41421356f * noiseSigma(z) + noise_step_quad_m * z * z;
    return t < floor ? floor : t;
  }
};

/** Label every pixel of an organized frame. `labels` gets one `EdgeType`-coded word per
 * pixel (see edge_label.h). Returns false with `error` set when the input or the
 * parameters are invalid; labels are then empty. Frames with no valid pixel succeed
 * with all labels zero. */
bool
labelEdges(const OrganizedXYZ& xyz, const EdgeParams& params,
           std::vector<std::uint32_t>& labels, std::string& error);

/** labelEdges(), and `edge_pixels` the indices of the pixels with a DD or CD bit
 * (EDGE_DD, EDGE_CD_CONVEX, EDGE_CD_CONCAVE), in index order, from the lists the stages
 * keep: a consumer of the edges need not scan the frame for them. Empty on failure. */
bool
labelEdges(const OrganizedXYZ& xyz, const EdgeParams& params,
           std::vector<std::uint32_t>& labels, std::vector<std::size_t>& edge_pixels,
           std::string& error);

/** Name of the first invalid (inf) coordinate, or empty: NaN is "missing", inf is an
 * error. */
std::string
findInfinite(const OrganizedXYZ& xyz);

} // namespace filters
} // namespace edgegrasp
