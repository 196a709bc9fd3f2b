/**
 * \file kinect2_grabber.h
 * \brief A pcl::Grabber for the Kinect One (Kinect v2) on libfreenect2: depth stream
 * only, factory IR intrinsics, lens undistortion, organized 512×424 pcl::PointXYZ in
 * metres (NaN = no depth), un-mirrored into a right-handed optical frame.
 *
 * Built against libfreenect2 ≥ 0.2 when CMake finds it (EDGEGRASP_FREENECT2); without
 * it the class still exists and its constructor throws Kinect2Error("built without
 * Kinect One support ..."), so callers need no #ifdef.
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/io/depth_frame.h>

#include <pcl/io/grabber.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace edgegrasp {
namespace io {

/** No device, an unknown serial, a pipeline libfreenect2 was built without, a device
 * that does not start, or a build without libfreenect2. */
class Kinect2Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

class Kinect2Grabber : public pcl::Grabber {
public:
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  /** The signal: one organized cloud per depth frame, on libfreenect2's thread; header
   * stamp = host time of arrival (µs since the epoch), seq = the device's frame
   * sequence, frame_id = "kinect2_<serial>_depth_optical_frame". */
  using Callback = void(const Cloud::ConstPtr&);

  /** libfreenect2's depth decoders. Cpu always exists; OpenGL needs a display (it calls
   * exit() without one) and OpenCL an ICD; both only when libfreenect2 was built with
   * them. */
  enum class Pipeline { Cpu, OpenGL, OpenCL };

  struct Options {
    std::string serial; ///< empty = the first device found
    Pipeline pipeline = Pipeline::Cpu;
    bool undistort = true;    ///< apply the factory lens model
    double min_depth_m = 0.5; ///< the device clips below this (m)
    double max_depth_m = 4.5; ///< and above this (m)
  };

  /** Opens the device (libfreenect2's log goes to stderr at warning level, or at
   * LIBFREENECT2_LOGGER_LEVEL when set); throws Kinect2Error with one sentence. */
  explicit Kinect2Grabber(const Options& options);
  ~Kinect2Grabber() noexcept override;

  /** Starts the depth stream; the intrinsics are known from here on. Throws
   * Kinect2Error when the device does not start. */
  void
  start() override;
  void
  stop() override;
  bool
  isRunning() const override;
  std::string
  getName() const override
  {
    return "edgegrasp::io::Kinect2Grabber";
  }
  /** The depth stream's nominal rate, 30 fps. */
  float
  getFramesPerSecond() const override
  {
    return 30.0f;
  }

  /** The opened device's serial number. */
  std::string
  serial() const;
  /** The factory lens model (valid after start()). */
  DepthLens
  lens() const;
  /** Intrinsics of the delivered clouds, with the kinect_one sensor model (valid after
   * start()). */
  CameraIntrinsics
  intrinsics() const;

  /** Whether this build links libfreenect2. */
  static bool
  available();
  /** The pipelines this build can use, e.g. "cpu" or "cpu, opengl". */
  static std::string
  pipelinesAvailable();
  /** "cpu" | "opengl" | "opencl" → Pipeline; false for anything else. */
  static bool
  parsePipeline(const std::string& name, Pipeline& out);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace io
} // namespace edgegrasp
