/**
 * \file camera.h
 * \brief Pinhole intrinsics of an organized depth camera, presets, and their recovery
 * from an organized cloud.
 */
#pragma once

#include <edgegrasp/filters/organized_xyz.h>
#include <edgegrasp/sensor.h>

#include <string>

namespace edgegrasp {

/** Pinhole model: u = fx·x/z + cx, v = fy·y/z + cy (pixels; x right, y down, z
 * forward). */
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
  /** Metres per unit of this camera's 16-bit depth images (io::loadDepthImage): 0.001
   * for Kinect and RealSense millimetre PNGs, 0.0002 for the TUM RGB-D benchmark. */
  double depth_unit_m = 0.001;
  /** The depth sensor behind these intrinsics, from a camera profile's `sensor` block;
   * unspecified in the presets and in intrinsics recovered from a cloud. */
  SensorModel sensor;

  /** Kinect v1 / OpenNI default at 640x480 (f = 525, mOSD's exact model). */
  static CameraIntrinsics
  kinectV1();
  /** Kinect One (v2) depth camera at 512x424, f ≈ 365.5. */
  static CameraIntrinsics
  kinectOne();

  /** Empty when valid, else one sentence naming the bad field. */
  std::string
  validate() const;
};

/** Result of recovering intrinsics from the points of an organized cloud. */
struct IntrinsicsFit {
  CameraIntrinsics intrinsics;
  /** RMS reprojection residual over the points used (px). */
  double rms_px = 0.0;
  std::size_t points_used = 0;
};

/** Largest RMS reprojection residual (px) of an accepted intrinsics estimate: a cloud
 * that a pinhole camera made fits to well under 0.01 px. */
constexpr double kMaxIntrinsicsRmsPx = 1.0;

/**
 * Recover fx, cx (from u = fx·x/z + cx) and fy, cy (from v) by linear least squares
 * over every valid point. Fails (false + error) with fewer than 16 valid points, when
 * the points do not spread over at least 2 columns and 2 rows, when the fit leaves more
 * than kMaxIntrinsicsRmsPx, or when the result fails CameraIntrinsics::validate().
 */
bool
estimateIntrinsics(const filters::OrganizedXYZ& xyz, IntrinsicsFit& fit,
                   std::string& error);

/** The focal length (px) of the image `xyz` was taken with: the profile's fx when
 * there is one, else the fx estimateIntrinsics() recovers from the cloud, else 0
 * (applySensor() and prefilterDepth() then take the sensor's own). The planner uses
 * the same, so the tools label edges with the thresholds it plans with. */
double
frameFocalPx(const filters::OrganizedXYZ& xyz, const CameraIntrinsics* camera);

/** Median distance (px) between each valid point's projection with `k` and its own
 * pixel, over a grid of about 60 x 60 samples; `points` receives the sample count. */
double
profileMedianResidualPx(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& k,
                        std::size_t& points);

} // namespace edgegrasp
