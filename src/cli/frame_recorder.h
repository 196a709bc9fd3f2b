// edgegrasp_live --record: captured frames to binary-compressed PCD files plus the
// camera profile they were taken with, written on a thread of their own so that the
// grabber never waits on the disk.
#pragma once

#include <edgegrasp/camera.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>

namespace edgegrasp {
namespace cli {

class FrameRecorder {
public:
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  struct Options {
    std::string dir;              ///< created when missing; must hold no recorded frame
    double fps = 0.0;             ///< frames per second kept; 0 = every captured frame
    std::size_t max_frames = 300; ///< the recording stops after this many files
  };

  /** Checks and creates `dir` (throws io::InputError naming it): a folder that already
   * holds frame_*.pcd or camera.yaml is refused, so sessions never mix. A folder
   * created here is removed again by the destructor when no frame was written. */
  explicit FrameRecorder(const Options& options);

  /** A file name of a recording: camera.yaml or frame_*.pcd (with `temps`, also the
   * temp of an interrupted frame write, .frame_*.pcd). */
  static bool
  isRecordingFile(const std::string& filename, bool temps);
  ~FrameRecorder();

  /** From the grabber's thread: keeps the frame when the rate allows and the count is
   * not reached, never waits for the disk (a frame still waiting when the next one is
   * kept is dropped and counted). */
  void
  offer(const Cloud::ConstPtr& cloud);
  /** The intrinsics written to DIR/camera.yaml (with the first frame, or now); the
   * first call wins. */
  void
  setCamera(const CameraIntrinsics& camera, const std::string& origin);
  /** Writes what is pending, then camera.yaml if still due, and joins the thread. */
  void
  stop();

  std::size_t
  written() const
  {
    return written_;
  }
  std::size_t
  dropped() const
  {
    return dropped_;
  }
  std::size_t
  failed() const
  {
    return failed_;
  }
  const std::string&
  dir() const
  {
    return options_.dir;
  }

private:
  void
  run();
  void
  writeCamera();

  Options options_;
  std::mutex mutex_;
  std::condition_variable cv_;
  Cloud::ConstPtr pending_;
  std::size_t accepted_ = 0;
  double last_kept_s_ = -1e300;
  bool stop_ = false;
  bool have_camera_ = false, camera_written_ = false;
  bool created_ =
      false; ///< the folder is ours: removed again when nothing was recorded
  CameraIntrinsics camera_;
  std::string camera_origin_;
  std::atomic<std::size_t> written_{0}, dropped_{0}, failed_{0};
  std::thread thread_;
};

} // namespace cli
} // namespace edgegrasp
