/**
 * \file depth_frame.h
 * \brief Raw depth images as a device delivers them (float millimetres, lens
 * distortion, possibly mirrored) → organized clouds in metres on edgegrasp's pinhole
 * model.
 *
 * The device-free half of the Kinect One grabber (io/kinect2_grabber.h), kept apart so
 * that the conversion is built and tested on every machine.
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/filters/organized_xyz.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace io {

/**
 * A depth camera's factory intrinsics and Brown–Conrady lens distortion, in the pixel
 * frame of the images the device delivers. Pixel centres sit at integer coordinates
 * (u − cx, as CameraIntrinsics), which is also how libfreenect2's own undistortion map
 * reads its parameters (its `getPointXYZ` alone adds half a pixel).
 *
 * Distortion of a normalized ray (x, y) = ((u − cx)/fx, (v − cy)/fy), r² = x² + y²:
 * x_d = x·(1 + k1·r² + k2·r⁴ + k3·r⁶) + 2·p1·x·y + p2·(r² + 2x²), y_d likewise with
 * p1 ↔ p2 — OpenCV's and libfreenect2's model.
 */
struct DepthLens {
  int width = 512;
  int height = 424;
  double fx = 365.5; ///< px
  double fy = 365.5; ///< px
  double cx = 255.5; ///< px, in the delivered (possibly mirrored) image
  double cy = 211.5; ///< px
  double k1 = 0.0, k2 = 0.0, k3 = 0.0; ///< radial
  double p1 = 0.0, p2 = 0.0;           ///< tangential
  /** The device delivers left-right mirrored images (libfreenect2 does: a point to the
   * camera's right appears on the image's left). The converter un-mirrors them, so the
   * clouds it makes are in a right-handed optical frame. */
  bool mirrored = false;

  /** Empty when valid, else one sentence naming the bad field. */
  std::string
  validate() const;
  /** Where the ray through undistorted pixel (u, v) of the delivered image lands on the
   * sensor (pixels of the delivered image). */
  void
  distort(double u, double v, double& ud, double& vd) const;
};

/**
 * Converts raw depth frames of one camera: undistorts (nearest raw pixel, so no depth
 * is blended across an edge), un-mirrors, and back-projects with the pinhole model of
 * intrinsics(). A raw depth that is 0, negative, NaN, infinite or outside
 * [min_depth_m, max_depth_m] becomes a NaN point, as does an output pixel whose
 * distorted position falls outside the raw image.
 */
class DepthFrameConverter {
public:
  /** Throws std::invalid_argument when the lens or the range is invalid. `undistort`
   * false keeps every raw pixel where it is (the delivered image is already
   * rectified). */
  DepthFrameConverter(const DepthLens& lens, double min_depth_m, double max_depth_m,
                      bool undistort = true);

  /** Pinhole intrinsics of the converted clouds: fx, fy, cy of the lens, cx mirrored
   * (width − 1 − cx) when the lens is. */
  const CameraIntrinsics&
  intrinsics() const
  {
    return intrinsics_;
  }
  const DepthLens&
  lens() const
  {
    return lens_;
  }

  /** `depth_mm`: width × height floats, row-major, millimetres along the optical axis.
   * Returns the number of valid points; throws std::invalid_argument when the frame
   * size differs from the lens'. */
  std::size_t
  convert(const float* depth_mm, std::size_t width, std::size_t height,
          filters::OrganizedXYZ& out) const;
  /** The same into interleaved points: x, y, z of point i at xyz[i·stride + 0..2]
   * (stride 4 for pcl::PointXYZ). */
  std::size_t
  convertInterleaved(const float* depth_mm, std::size_t width, std::size_t height,
                     float* xyz, std::size_t stride) const;

private:
  template <typename Sink>
  std::size_t
  run(const float* depth_mm, std::size_t width, std::size_t height, Sink&& sink) const;

  DepthLens lens_;
  CameraIntrinsics intrinsics_;
  float min_mm_, max_mm_;
  std::vector<std::int32_t> source_; ///< raw index per output pixel, −1 = none
  std::vector<float> ray_x_;         ///< (u − cx')/fx per output column
  std::vector<float> ray_y_;         ///< (v − cy)/fy per output row
};

} // namespace io
} // namespace edgegrasp
