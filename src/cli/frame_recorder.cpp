#include "frame_recorder.h"

#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/profiles.h>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace edgegrasp {
namespace cli {

namespace fs = std::filesystem;

FrameRecorder::FrameRecorder(const Options& options) : options_(options)
{
  const std::string& d = options.dir;
  if (d.empty())
    throw io::InputError("--record: expected a folder name");
  if (!(options.fps >= 0.0 && options.fps <= 1000.0))
    throw io::InputError(
        "--record-fps must be >= 0 and <= 1000 (0 = every frame), got " +
        std::to_string(options.fps));
  if (options.max_frames < 1 || options.max_frames > 1000000)
    throw io::InputError("--record-max must be 1..1000000, got " +
                         std::to_string(options.max_frames));
  std::error_code ec;
  const auto st = fs::symlink_status(d, ec);
  if (fs::is_symlink(st))
    throw io::InputError(
        d + ": --record folder is a symbolic link; give the folder itself");
  if (fs::exists(st) && !fs::is_directory(st))
    throw io::InputError(d + ": --record expects a folder, this is a file");
  if (!fs::exists(st)) {
    if (!fs::create_directories(d, ec))
      throw io::InputError(d + ": cannot create the --record folder: " + ec.message());
    created_ = true;
  }
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string n = e.path().filename().string();
    if (isRecordingFile(n, true))
      throw io::InputError(d + ": already holds a recording (" + n +
                           "); give an empty or new --record folder");
  }
  if (ec)
    throw io::InputError(d + ": cannot read the --record folder: " + ec.message());
  thread_ = std::thread([this] { run(); });
}

bool
FrameRecorder::isRecordingFile(const std::string& n, bool temps)
{
  if (n == "camera.yaml")
    return true;
  const bool pcd = fs::path(n).extension() == ".pcd";
  return pcd && (n.rfind("frame_", 0) == 0 || (temps && n.rfind(".frame_", 0) == 0));
}

FrameRecorder::~FrameRecorder()
{
  stop();
  // A session that recorded nothing (no device, an early error) leaves no folder
  // behind.
  std::error_code ec;
  if (created_ && written_ == 0 && fs::is_empty(options_.dir, ec))
    fs::remove(options_.dir, ec);
}

void
FrameRecorder::offer(const Cloud::ConstPtr& cloud)
{
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_ || accepted_ >= options_.max_frames)
      return;
    // A 2 % tolerance, so that 30 fps frames at --record-fps 30 (or 15) are all (every
    // other one) kept despite timing jitter.
    if (options_.fps > 0.0 && now - last_kept_s_ < 0.98 / options_.fps)
      return;
    last_kept_s_ = now;
    if (pending_)
      ++dropped_; // the writer is behind: the newer frame replaces the waiting one
    else
      ++accepted_;
    pending_ = cloud;
  }
  cv_.notify_one();
}

void
FrameRecorder::setCamera(const CameraIntrinsics& camera, const std::string& origin)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (have_camera_)
    return;
  camera_ = camera;
  camera_origin_ = origin;
  have_camera_ = true;
  cv_.notify_one();
}

void
FrameRecorder::stop()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable())
    thread_.join();
}

void
FrameRecorder::writeCamera()
{
  // Called by the writer thread with the lock released; camera_ no longer changes.
  const std::string path = (fs::path(options_.dir) / "camera.yaml").string();
  io::writeFileAtomic(
      path,
      io::cameraProfileText(camera_, "recorded",
                            "Camera of the frames recorded here by edgegrasp_live (" +
                                camera_origin_ + ")."));
  camera_written_ = true;
}

void
FrameRecorder::run()
{
  for (;;) {
    Cloud::ConstPtr cloud;
    bool camera_due = false, stopping = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] {
        return stop_ || pending_ || (have_camera_ && !camera_written_ && written_ > 0);
      });
      cloud = std::move(pending_);
      pending_.reset();
      stopping = stop_;
      camera_due = have_camera_ && !camera_written_;
    }
    try {
      if (cloud) {
        pcl::PCLPointCloud2 blob;
        pcl::toPCLPointCloud2(*cloud, blob);
        std::ostringstream os;
        pcl::PCDWriter writer;
        if (writer.writeBinaryCompressed(os, blob) != 0)
          throw io::InputError("cannot encode the frame as binary-compressed PCD");
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06zu.pcd", written_.load() + 1);
        io::OutputSet set;
        set.writeText((fs::path(options_.dir) / name).string(), os.str());
        set.commit();
        ++written_;
      }
    } catch (const std::exception& e) {
      ++failed_;
      std::cerr << "edgegrasp_live: --record: frame not written: " << e.what() << "\n";
    }
    if (camera_due && written_ > 0) {
      try {
        writeCamera();
      } catch (const std::exception& e) {
        ++failed_;
        camera_written_ = true; // reported once, not retried in a loop
        std::cerr << "edgegrasp_live: --record: " << e.what() << "\n";
      }
    }
    if (stopping) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_)
        break;
    }
  }
}

} // namespace cli
} // namespace edgegrasp
