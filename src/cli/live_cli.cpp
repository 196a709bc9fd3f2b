// edgegrasp_live: grasps on a live camera (OpenNI2, or a Kinect One on libfreenect2) or
// on replayed PCD frames, latest frame only, with the user picking the grasp (window)
// or a rank (headless); optionally recording what the camera sees.
#include "app_common.h"
#include "frame_recorder.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/kinect2_grabber.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/overlay.h>
#include <edgegrasp/io/profiles.h>

#include <CLI/CLI.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl/io/openni2_grabber.h>
#include <pcl/point_types.h>

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

namespace edgegrasp {
namespace cli {

namespace {

using Clock = std::chrono::steady_clock;
using CloudXYZ = pcl::PointCloud<pcl::PointXYZ>;

std::atomic<bool> g_interrupted{false};

extern "C" void
onSignal(int)
{
  g_interrupted = true;
}

// One JSON line; bytes of a file name that are not UTF-8 become U+FFFD.
std::string
jsonLine(const nlohmann::json& j)
{
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The hand-over between the grabber thread and the planner: one slot holding the latest
// frame. The callback only swaps a pointer in under the lock; a frame that is replaced
// before the planner took it is counted as dropped. Nothing queues, so memory stays
// bounded.
class LatestFrame {
public:
  /** Sees every frame before it enters the slot (the recorder), on the source's thread.
   */
  void
  setTap(std::function<void(const CloudXYZ::ConstPtr&)> tap)
  {
    tap_ = std::move(tap);
  }
  /** `source`: index of the replayed file, 0 for a device. */
  void
  push(const CloudXYZ::ConstPtr& cloud, std::size_t source = 0)
  {
    if (tap_)
      tap_(cloud);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (fresh_)
        ++dropped_;
      cloud_ = cloud;
      source_ = source;
      seq_ = captured_++;
      fresh_ = true;
    }
    cv_.notify_one();
  }

  /** Waits up to `timeout` for a frame the planner has not seen; false on timeout. */
  bool
  take(filters::OrganizedXYZ& xyz, std::size_t& seq, std::size_t& source,
       std::chrono::milliseconds timeout)
  {
    CloudXYZ::ConstPtr cloud;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!cv_.wait_for(lock, timeout, [&] { return fresh_; }))
        return false;
      cloud = cloud_;
      seq = seq_;
      source = source_;
      fresh_ = false;
    }
    filters::toOrganizedXYZ(*cloud,
                            xyz); // outside the lock: the callback never waits on it
    return true;
  }

  std::size_t
  captured() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return captured_;
  }
  std::size_t
  dropped() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }
  bool
  pending() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return fresh_;
  }

private:
  std::function<void(const CloudXYZ::ConstPtr&)> tap_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  CloudXYZ::ConstPtr cloud_;
  std::size_t captured_ = 0, dropped_ = 0, seq_ = 0, source_ = 0;
  bool fresh_ = false;
};

// Recorded frames at a fixed rate, read by edgegrasp's own PCD reader (or, for depth
// images, the camera profile) on a thread of their own. A frame that does not load is
// reported by name and skipped; the sequence goes on and ends (or loops) as if it had
// not been there.
class ReplaySource {
public:
  ReplaySource(std::vector<std::string> files, double fps, bool loop, LatestFrame& slot,
               const CameraIntrinsics* camera)
  : files_(std::move(files)), period_(1.0 / fps), loop_(loop), slot_(slot)
  {
    if (camera)
      camera_ = std::make_unique<CameraIntrinsics>(*camera);
  }
  ~ReplaySource()
  {
    stop();
  }
  void
  start()
  {
    thread_ = std::thread([this] { run(); });
  }
  void
  stop()
  {
    stop_ = true;
    if (thread_.joinable())
      thread_.join();
  }
  /** Every frame was offered (no loop), or stop() was called. */
  bool
  done() const
  {
    return done_;
  }
  std::size_t
  skipped() const
  {
    return skipped_;
  }

private:
  io::Frame
  load(const std::string& path) const
  {
    if (!io::isDepthImagePath(path))
      return io::loadFrame(path);
    if (!camera_)
      throw io::InputError(path + ": a depth image needs --camera (a profile with its "
                                  "intrinsics and depth_unit_m)");
    return io::loadDepthImage(path, *camera_);
  }

  void
  run()
  {
    auto next = Clock::now();
    bool any_good = false;
    do {
      for (std::size_t k = 0; k < files_.size() && !stop_; ++k) {
        while (!stop_ && Clock::now() < next)
          std::this_thread::sleep_for(std::min<Clock::duration>(
              next - Clock::now(), std::chrono::milliseconds(20)));
        if (stop_)
          break;
        next += std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(period_));
        auto cloud = std::make_shared<CloudXYZ>();
        try {
          const io::Frame f = load(files_[k]);
          cloud->width = static_cast<std::uint32_t>(f.xyz.width);
          cloud->height = static_cast<std::uint32_t>(f.xyz.height);
          cloud->is_dense = false;
          cloud->resize(f.xyz.size());
          for (std::size_t i = 0; i < f.xyz.size(); ++i)
            (*cloud)[i] = pcl::PointXYZ(f.xyz.x[i], f.xyz.y[i], f.xyz.z[i]);
        } catch (const std::exception& e) {
          ++skipped_;
          std::cerr << "edgegrasp_live: replay frame " << k + 1 << " of "
                    << files_.size() << " skipped: " << e.what() << "\n";
          continue;
        }
        any_good = true;
        slot_.push(cloud, k);
      }
    } while (loop_ && any_good && !stop_);
    if (loop_ && !any_good && !stop_)
      std::cerr << "edgegrasp_live: no replay frame loads; the loop ends\n";
    done_ = true;
  }

  std::vector<std::string> files_;
  std::unique_ptr<CameraIntrinsics> camera_;
  double period_;
  bool loop_;
  LatestFrame& slot_;
  std::thread thread_;
  std::atomic<bool> stop_{false}, done_{false};
  std::atomic<std::size_t> skipped_{0};
};

// A mirrored device frame (column u shows what lies at column W−1−u, x negated) as the
// right-handed cloud the planner expects.
CloudXYZ::ConstPtr
unmirrored(const CloudXYZ& in)
{
  auto out = std::make_shared<CloudXYZ>(in.width, in.height);
  out->header = in.header;
  out->is_dense = in.is_dense;
  for (std::uint32_t v = 0; v < in.height; ++v)
    for (std::uint32_t u = 0; u < in.width; ++u) {
      const pcl::PointXYZ& p = in(in.width - 1 - u, v);
      (*out)(u, v) = pcl::PointXYZ(-p.x, p.y, p.z);
    }
  return out;
}

// A folder edgegrasp_live --record wrote: camera.yaml beside frame_*.pcd files.
bool
isRecording(const std::string& dir)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec) ||
      !fs::is_regular_file(fs::path(dir) / "camera.yaml", ec))
    return false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n != "camera.yaml" && FrameRecorder::isRecordingFile(n, false))
      return true;
  }
  return false;
}

struct Latency {
  double edges = 0, segments = 0, pairs = 0, geometry = 0, ranking = 0, total = 0;
  std::size_t n = 0;
  void
  add(const PlanTiming& t)
  {
    edges += t.edges_ms;
    segments += t.segments_ms;
    pairs += t.pairs_ms;
    geometry += t.geometry_ms;
    ranking += t.ranking_ms;
    total += t.total_ms;
    ++n;
  }
  std::string
  text() const
  {
    std::ostringstream s;
    const double k = n ? 1.0 / n : 0.0;
    s << std::fixed << std::setprecision(2) << "latency ms: edges " << edges * k
      << ", segments " << segments * k << ", pairs " << pairs * k << ", geometry "
      << geometry * k << ", ranking " << ranking * k << ", total " << total * k;
    return s.str();
  }
  nlohmann::json
  json() const
  {
    const double k = n ? 1.0 / n : 0.0;
    return {{"edges", edges * k},     {"segments", segments * k},
            {"pairs", pairs * k},     {"geometry", geometry * k},
            {"ranking", ranking * k}, {"total", total * k}};
  }
};

long
peakRssKb()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// Index of the candidate whose label box holds (x, y), else the one whose contact line
// passes nearest to it (within 25 px), or -1.
int
nearestCandidate(const PlanResult& r, int top, int x, int y,
                 const std::vector<cv::Rect>& labels)
{
  for (std::size_t k = 0; k < labels.size() && static_cast<int>(k) < top; ++k)
    if (labels[k].contains({x, y}))
      return static_cast<int>(k);
  int best = -1;
  double best_d = 25.0;
  for (int k = 0; k < std::min<int>(top, static_cast<int>(r.grasps.size())); ++k) {
    // Every line between two contacts (one for jaws, three for three fingers).
    const std::vector<Contact>& cs = r.grasps[k].contacts;
    for (std::size_t i = 0; i < cs.size(); ++i)
      for (std::size_t j = i + 1; j < cs.size(); ++j) {
        const Eigen::Vector2d a = cs[i].pixel, b = cs[j].pixel;
        const Eigen::Vector2d p(x, y);
        const double t = std::clamp(
            (p - a).dot(b - a) / std::max(1e-9, (b - a).squaredNorm()), 0.0, 1.0);
        const double d = (a + t * (b - a) - p).norm();
        if (d < best_d) {
          best_d = d;
          best = k;
        }
      }
  }
  return best;
}

struct Click {
  int x = -1, y = -1;
  bool fresh = false;
};

void
onMouse(int event, int x, int y, int, void* data)
{
  if (event == cv::EVENT_LBUTTONDOWN) {
    auto* c = static_cast<Click*>(data);
    c->x = x;
    c->y = y;
    c->fresh = true;
  }
}

} // namespace

int
runLive(int argc, char** argv)
{
  CLI::App app{
      "Plan grasps on a live camera (OpenNI2: Kinect v1, Xtion, ...; a Kinect One on "
      "libfreenect2 with --kinect2) or on replayed PCD frames; pick one and write it "
      "as JSON. --record keeps what the camera saw as a replayable set."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::string device, gripper_path, camera_path, output, lines_path;
  std::vector<std::string> replay;
  float fps = 30.0f;
  bool loop = false, headless = false, exit_on_stall = false, live = false;
  int select_rank = 1, top = 9, slow_ms = 0;
  double stall_s = 5.0, duration_s = 0.0;
  auto* dev =
      app.add_option("--device", device,
                     "OpenNI2 device: empty = first, '#N' = N-th, or a URI/serial");
  auto* live_flag = app.add_flag("--live", live,
                                 "use the first OpenNI2 device (same as --device '')");
  bool mirrored = false;
  auto* mirror_flag = app.add_flag(
      "--mirrored", mirrored,
      "OpenNI2: the device delivers mirrored images (libfreenect2's OpenNI2 driver): "
      "flip each frame left-right into a right-handed cloud");
  std::string kinect2_serial, kinect2_pipeline = "cpu";
  auto* k2 =
      app.add_option("--kinect2", kinect2_serial,
                     "Kinect One on libfreenect2: the first one, or the one with "
                     "this serial; intrinsics and lens model from the device")
          ->expected(0, 1);
  app.add_option(
         "--kinect2-pipeline", kinect2_pipeline,
         "libfreenect2 depth decoder: cpu, or opengl / opencl when libfreenect2 "
         "was built with them")
      ->capture_default_str();
  std::string record_dir;
  double record_fps = 0.0;
  std::size_t record_max = 300;
  app.add_option("--record", record_dir,
                 "write the captured frames (binary-compressed PCD) and their "
                 "camera.yaml into this new folder, replayable with --replay");
  app.add_option("--record-fps", record_fps,
                 "frames per second recorded (0 = every captured frame)")
      ->capture_default_str();
  app.add_option("--record-max", record_max,
                 "the recording stops after this many frames")
      ->capture_default_str();
  auto* rep = app.add_option("--replay", replay,
                             "a folder of .pcd frames (and *depth*.png/.tif images "
                             "with --camera), or such files");
  app.add_option("--fps", fps, "replay rate (frames per second, > 0)")
      ->capture_default_str();
  app.add_flag("--loop", loop, "replay in a loop");
  app.add_option("--gripper", gripper_path,
                 "gripper profile: a shipped name (robotiq_2f85, ...) or a YAML file "
                 "(default: Baxter 2–7 cm)");
  app.add_option("--camera", camera_path,
                 "camera profile: a shipped name (kinect_v1, ...) or a YAML file "
                 "(default: recovered per frame)");
  std::string sensor_name;
  app.add_option("--sensor", sensor_name, sensorOptionHelp());
  std::string extrinsics_path;
  app.add_option("--extrinsics", extrinsics_path,
                 "camera pose in the robot base frame (YAML, optional workspace box): "
                 "every TCP pose in the base frame too");
  app.add_option("-o,--output", output,
                 "file receiving the chosen grasp (default: stdout)");
  app.add_flag("--headless", headless, "no window: one JSON line per processed frame");
  app.add_option("--lines", lines_path,
                 "headless: write the JSON lines here (default: stdout)");
  app.add_option("--select-rank", select_rank, "headless: the rank chosen (1 = best)")
      ->check(positiveNumber())
      ->capture_default_str();
  app.add_option("--top", top, "candidates shown and selectable (1–9)")
      ->check(CLI::Range(1, 9))
      ->capture_default_str();
  app.add_option("--stall-timeout", stall_s,
                 "seconds without a frame before reporting a stall")
      ->check(positiveNumber())
      ->capture_default_str();
  app.add_flag("--exit-on-stall", exit_on_stall,
               "exit (code 4) when the source stalls");
  app.add_option("--duration", duration_s,
                 "stop after this many seconds (0 = until done)");
  // A test hook, kept out of --help (an empty group hides it).
  app.add_option("--slow-ms", slow_ms, "sleep this long in every planning call")
      ->transform(nonNegative())
      ->group("");
  dev->excludes(rep);
  k2->excludes(dev)->excludes(rep)->excludes(live_flag)->excludes(mirror_flag);
  mirror_flag->excludes(rep);
  int threads = 1;
  addThreadsOption(app, threads);
  bool no_open_gaps = false;
  addOpenGapsOption(app, no_open_gaps);
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  const bool use_kinect2 = k2->count() > 0;
  const bool use_device = live || !dev->empty();
  if (!(fps > 0.0f) || !std::isfinite(fps) || fps > 1000.0f)
    return usageError(app, "--fps: expected a number > 0 and <= 1000");
  if (replay.empty() && !use_device && !use_kinect2)
    return usageError(
        app, "give a source: --replay DIR|FILES, --device ID / --live, or --kinect2");
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  g_interrupted = false;
  try {
    io::Kinect2Grabber::Pipeline pipeline = io::Kinect2Grabber::Pipeline::Cpu;
    if (!io::Kinect2Grabber::parsePipeline(kinect2_pipeline, pipeline))
      throw io::InputError("--kinect2-pipeline: expected cpu, opengl or opencl, got '" +
                           kinect2_pipeline + "'");
    if (use_kinect2 && !io::Kinect2Grabber::available())
      throw io::InputError(
          "--kinect2: built without Kinect One support (libfreenect2 "
          "was not found when edgegrasp was configured; README, Kinect "
          "One)");
    if (use_kinect2 &&
        (", " + io::Kinect2Grabber::pipelinesAvailable() + ",")
                .find(", " + kinect2_pipeline + ",") == std::string::npos)
      throw io::InputError("--kinect2-pipeline " + kinect2_pipeline +
                           ": libfreenect2 was built without it; available: " +
                           io::Kinect2Grabber::pipelinesAvailable());
    if (!headless && !std::getenv("DISPLAY"))
      throw io::InputError("no display available (DISPLAY is not set): use --headless");
    if (output == "-")
      output.clear(); // standard output, where the chosen grasp goes without -o
    if (!output.empty())
      io::checkOutputFile(output, "-o"); // now, not after the session
    const GripperProfile gripper = gripperOrDefault(gripper_path);
    if (use_kinect2 && !camera_path.empty())
      throw io::InputError("--kinect2 takes its intrinsics and lens model from the "
                           "device; --camera is for OpenNI2 devices and replays");
    // A folder that edgegrasp_live recorded replays with the camera it was recorded
    // with; an explicit --sensor still wins over that profile's sensor block.
    bool recorded_camera = false;
    if (camera_path.empty() && replay.size() == 1 && isRecording(replay[0])) {
      camera_path = (std::filesystem::path(replay[0]) / "camera.yaml").string();
      recorded_camera = true;
      std::cerr << "[live] camera: " << camera_path << " (the recording's)\n";
    }
    auto camera = cameraOrNone(camera_path);
    PlannerParams params;
    params.sensor = sensorOption(sensor_name, recorded_camera ? nullptr : camera.get());
    params.threads = threads;
    params.edges.open_gaps_are_dd = !no_open_gaps;
    if (recorded_camera && !sensor_name.empty())
      camera->sensor = params.sensor;
    std::unique_ptr<Extrinsics> extrinsics;
    if (!extrinsics_path.empty()) {
      extrinsics = std::make_unique<Extrinsics>(io::loadExtrinsics(extrinsics_path));
      params.scene.robot = *extrinsics; // its workspace box, when it has one
    }
    std::unique_ptr<FrameRecorder> recorder;
    if (!record_dir.empty())
      recorder = std::make_unique<FrameRecorder>(
          FrameRecorder::Options{record_dir, record_fps, record_max});
    GraspPlanner planner(params, gripper);
    if (slow_ms > 0)
      planner.setPlanHook([slow_ms] {
        std::this_thread::sleep_for(std::chrono::milliseconds(slow_ms));
      });

    // Sources.
    std::vector<std::string> files;
    for (const std::string& r : replay) {
      if (std::filesystem::is_directory(r)) {
        std::vector<std::string> found = findPcdFiles(r);
        if (camera) { // depth images too, which need the profile
          const std::vector<std::string> images = findDepthImageFiles(r);
          found.insert(found.end(), images.begin(), images.end());
          std::sort(found.begin(), found.end());
        }
        for (const std::string& f : found)
          files.push_back((std::filesystem::path(r) / f).string());
      }
      else {
        // Only a name that is not there at all stops the run here; a dangling link, a
        // FIFO or a bad file is reported and skipped when its turn comes.
        std::error_code ec;
        if (!std::filesystem::exists(std::filesystem::symlink_status(r, ec)))
          throw io::InputError(r + ": no such file");
        files.push_back(r);
      }
    }
    if (!replay.empty() && files.empty())
      throw io::InputError(camera
                               ? "--replay: no .pcd files or *depth*.png/.tif images "
                                 "found"
                               : "--replay: no .pcd files found (depth images need "
                                 "--camera)");
    LatestFrame slot;
    if (recorder)
      slot.setTap([&recorder](const CloudXYZ::ConstPtr& c) { recorder->offer(c); });
    std::unique_ptr<pcl::Grabber> grabber;
    io::Kinect2Grabber* kinect2 = nullptr;
    std::unique_ptr<ReplaySource> replayer;
    std::function<void(const CloudXYZ::ConstPtr&)> cb =
        [&slot](const CloudXYZ::ConstPtr& c) {
          slot.push(c);
        };
    if (use_kinect2) {
      try {
        io::Kinect2Grabber::Options o;
        o.serial = kinect2_serial;
        o.pipeline = pipeline;
        auto g = std::make_unique<io::Kinect2Grabber>(o);
        g->registerCallback(cb);
        kinect2 = g.get();
        grabber = std::move(g);
      } catch (const io::Kinect2Error& e) {
        std::cerr << "edgegrasp_live: " << e.what() << "\n";
        return kExitNoDevice;
      }
    }
    else if (use_device) {
      try {
        auto g = std::make_unique<pcl::io::OpenNI2Grabber>(device);
        if (camera) // else PCL assumes a Kinect v1 field of view
          g->setDepthCameraIntrinsics(
              camera->fx, camera->fy,
              mirrored ? (camera->width - 1) - camera->cx : camera->cx, camera->cy);
        if (mirrored)
          cb = [&slot](const CloudXYZ::ConstPtr& c) {
            slot.push(unmirrored(*c));
          };
        g->registerCallback(cb);
        grabber = std::move(g);
      } catch (const std::exception& e) {
        // PCL's exceptions carry "function in file @ line : message": the message only.
        std::string what = e.what();
        const std::size_t at = what.rfind(" : ");
        if (at != std::string::npos)
          what = what.substr(at + 3);
        std::cerr << "edgegrasp_live: no device"
                  << (device.empty() ? "" : " '" + device + "'") << ": " << what
                  << "\n";
        return kExitNoDevice;
      }
    }
    else
      replayer = std::make_unique<ReplaySource>(files, fps, loop, slot, camera.get());

    std::ofstream lines_file;
    if (!lines_path.empty()) {
      io::checkOutputFile(lines_path, "--lines"); // no FIFO (it would block), no link
      lines_file.open(lines_path, std::ios::trunc);
      if (!lines_file)
        throw io::InputError(lines_path + ": cannot write file");
    }
    std::ostream& lines = lines_path.empty() ? std::cout : lines_file;
    const std::string window = "edgegrasp_live";
    Click click;
    if (!headless) {
      // No toolbar or status bar (Debian's OpenCV draws with Qt): the window is the
      // picture, pixel for pixel, so that a click lands where the grasp is drawn.
      cv::namedWindow(window, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
      cv::setMouseCallback(window, onMouse, &click);
    }

    if (kinect2) {
      try {
        kinect2->start();
      } catch (const io::Kinect2Error& e) {
        std::cerr << "edgegrasp_live: " << e.what() << "\n";
        return kExitNoDevice;
      }
      camera = std::make_unique<CameraIntrinsics>(kinect2->intrinsics());
      if (params.sensor.kind != SensorModel::Kind::Unspecified)
        camera->sensor = params.sensor; // --sensor overrides the device's model
      const io::DepthLens lens = kinect2->lens();
      std::cerr << "[live] Kinect One " << kinect2->serial() << ": fx " << camera->fx
                << ", fy " << camera->fy << ", cx " << camera->cx << ", cy "
                << camera->cy << " (factory; lens k1 " << lens.k1 << ", k2 " << lens.k2
                << ", k3 " << lens.k3 << " undistorted)\n";
    }
    else if (grabber)
      grabber->start();
    else
      replayer->start();
    if (recorder && camera)
      recorder->setCamera(*camera, kinect2 ? "Kinect One " + kinect2->serial() +
                                                 " factory intrinsics"
                                           : camera_path);
    const auto t0 = Clock::now();
    auto last_frame = t0, last_report = t0;
    std::size_t processed = 0;
    Latency latency, window_latency;
    std::size_t window_captured = 0, window_processed = 0;
    nlohmann::json chosen; // the full document of the chosen grasp
    int highlighted = 0, rc = 0;
    bool confirmed = false, stalled_reported = false;
    // The frame shown and its plan; a new frame replaces them only once it is planned.
    filters::OrganizedXYZ xyz, incoming;
    PlanResult result, fresh;
    // The window: the last planned frame, redrawn and its keys and clicks read every
    // turn of the loop (a new frame or not), so that it answers between frames and
    // after a replay has ended. True when the session ends (q, Esc, or Enter).
    bool have_shown = false, replay_over_said = false;
    std::size_t shown_seq = 0;
    std::string shown_source;
    const auto windowStep = [&]() -> bool {
      // The status lives in the strip under the frame: it covers no grasp.
      std::ostringstream hud;
      hud << "frame " << shown_seq << "  grasps " << result.grasps.size()
          << "  selected " << highlighted + 1 << "  (1-" << top
          << " or click; Enter confirms; q quits)";
      io::OverlayStyle style;
      style.top = top;
      style.highlighted = highlighted;
      style.status = hud.str();
      io::OverlayLayout layout;
      const cv::Mat img = io::renderOverlay(xyz, result, style, &layout);
      cv::imshow(window, img);
      const int key = cv::waitKey(1);
      const int before = highlighted;
      if (click.fresh) {
        click.fresh = false;
        const int k = nearestCandidate(result, top, click.x, click.y, layout.labels);
        if (k >= 0)
          highlighted = k;
      }
      const int shown = std::min<int>(top, static_cast<int>(result.grasps.size()));
      if (key >= '1' && key <= '9' && key - '1' < shown)
        highlighted = key - '1';
      else if (key == 'q' || key == 27)
        return true;
      else if ((key == 13 || key == 10) &&
               highlighted < static_cast<int>(result.grasps.size())) {
        PlanResult one = result;
        one.grasps = {result.grasps[highlighted]};
        chosen = io::planToJson(one, gripper, shown_source, 0, extrinsics.get());
        chosen["grasps"][0]["rank"] = highlighted + 1;
        chosen["frame"] = shown_seq;
        confirmed = true;
        return true;
      }
      if (highlighted != before && !common.quiet)
        std::cerr << "[live] selected rank " << highlighted + 1 << "\n";
      return false;
    };
    while (!g_interrupted && !confirmed) {
      const auto now = Clock::now();
      if (duration_s > 0 &&
          std::chrono::duration<double>(now - t0).count() >= duration_s)
        break;
      if (std::chrono::duration<double>(now - last_report).count() >= 1.0) {
        const double dt = std::chrono::duration<double>(now - last_report).count();
        const std::size_t cap = slot.captured();
        if (!common.quiet)
          std::cerr << std::fixed << std::setprecision(1) << "[live] capture "
                    << (cap - window_captured) / dt << " fps, processed "
                    << (processed - window_processed) / dt << " fps, dropped "
                    << slot.dropped() << " of " << cap << ", " << window_latency.text()
                    << "\n";
        window_captured = cap;
        window_processed = processed;
        window_latency = Latency{};
        last_report = now;
      }
      std::size_t seq = 0, source_k = 0;
      if (!slot.take(incoming, seq, source_k, std::chrono::milliseconds(50))) {
        const bool replay_over = replayer && replayer->done() && !slot.pending();
        if (replay_over && (headless || !have_shown))
          break; // the replay is over and every frame was processed or dropped
        if (replay_over && !replay_over_said) {
          // The window stays on the last frame until a choice or q.
          if (!common.quiet)
            std::cerr << "[live] the replay is over; the last frame stays: 1-" << top
                      << " or a click selects, Enter confirms, q quits\n";
          replay_over_said = true;
        }
        const double idle =
            std::chrono::duration<double>(Clock::now() - last_frame).count();
        if (!replay_over && idle > stall_s && !stalled_reported) {
          std::cerr << "edgegrasp_live: no frame for " << std::setprecision(1) << idle
                    << " s: the source stalled"
                    << (exit_on_stall ? ", exiting" : ", waiting") << "\n";
          stalled_reported = true;
          if (exit_on_stall) {
            rc = kExitStalled;
            break;
          }
        }
        if (!headless && have_shown && windowStep())
          break;
        if (!headless && !have_shown)
          cv::waitKey(1);
        continue;
      }
      last_frame = Clock::now();
      stalled_reported = false;
      std::string error;
      const bool planned = planner.plan(incoming, camera.get(), fresh, error);
      // Keys and clicks that came while this frame was planned were meant for the frame
      // on screen: they are read against it before the new one replaces it.
      if (!headless && have_shown && windowStep())
        break;
      if (!planned) {
        std::cerr << "edgegrasp_live: frame " << seq << " skipped: " << error << "\n";
        continue;
      }
      std::swap(xyz, incoming);
      std::swap(result, fresh);
      // A selection beyond the new frame's candidates falls back to its best.
      if (highlighted >= std::min<int>(top, static_cast<int>(result.grasps.size())))
        highlighted = 0;
      ++processed;
      // Only a real fit: an empty first frame gets stand-in defaults.
      if (recorder && !camera && result.camera_source == "estimated")
        recorder->setCamera(result.camera,
                            "intrinsics recovered from frame " + std::to_string(seq));
      latency.add(result.timing);
      window_latency.add(result.timing);
      const std::string source = !files.empty() ? files[source_k]
                                 : kinect2      ? "kinect2:" + kinect2->serial()
                                                : "device";
      if (headless) {
        // The document of edgegrasp_pcd (edgegrasp.grasps/1, every grasp; its "input"
        // is the source), plus the stream's own keys.
        nlohmann::json line =
            io::planToJson(result, gripper, source, 0, extrinsics.get());
        line["frame"] = seq;
        line["source"] = source;
        line["grasps_found"] = result.grasps.size();
        line["dropped_so_far"] = slot.dropped();
        if (static_cast<int>(result.grasps.size()) >= select_rank) {
          line["selected"] =
              io::graspToJson(result.grasps[select_rank - 1], select_rank);
          line["selected"]["robot"] = io::robotToJson(
              result.grasps[select_rank - 1], result, gripper, extrinsics.get());
          PlanResult one = result;
          one.grasps = {result.grasps[select_rank - 1]};
          chosen = io::planToJson(one, gripper, source, 0, extrinsics.get());
          chosen["grasps"][0]["rank"] = select_rank;
          chosen["frame"] = seq;
        }
        else
          line["selected"] = nullptr;
        lines << jsonLine(line) << "\n";
        lines.flush();
      }
      else {
        shown_seq = seq;
        shown_source = source;
        have_shown = true;
        if (windowStep())
          break;
      }
    }
    if (grabber)
      grabber->stop();
    else
      replayer->stop();
    if (recorder) {
      recorder->stop();
      std::cerr << "[live] recorded " << recorder->written() << " frames into "
                << recorder->dir() << " (" << recorder->dropped()
                << " dropped while writing, " << recorder->failed() << " failed)\n";
    }
    if (!headless)
      cv::destroyAllWindows();

    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::size_t captured = slot.captured(), dropped = slot.dropped();
    nlohmann::json summary = {
        {"captured", captured},
        {"processed", processed},
        {"dropped", dropped},
        {"drop_rate", captured ? static_cast<double>(dropped) / captured : 0.0},
        {"capture_fps", elapsed > 0 ? captured / elapsed : 0.0},
        {"processed_fps", elapsed > 0 ? processed / elapsed : 0.0},
        {"elapsed_s", elapsed},
        {"mean_latency_ms", latency.json()},
        {"peak_rss_mb", peakRssKb() / 1024.0},
        {"interrupted", g_interrupted.load()},
        {"unreadable_frames", replayer ? replayer->skipped() : 0}};
    if (recorder)
      summary["recorded"] = {{"dir", recorder->dir()},
                             {"frames", recorder->written()},
                             {"dropped", recorder->dropped()},
                             {"failed", recorder->failed()}};
    // Ctrl-C first: it says why the run ended; the summary still counts what was
    // skipped or failed.
    if (g_interrupted && rc == 0)
      rc = kExitInterrupted; // stopped by Ctrl-C: the outputs are complete all the same
    if (recorder && recorder->failed() > 0 && rc == 0)
      rc = 1; // the run finished, but the recording is incomplete
    if (replayer && replayer->skipped() > 0 && rc == 0)
      rc = 1; // frames were skipped: the run finished, but not with every frame
    if (!chosen.is_null())
      chosen["live_summary"] = summary;
    // Without -o and --lines the JSON-lines stream is stdout: the chosen grasp goes
    // into it as one more line, not as a pretty-printed document.
    const bool chosen_in_stream = headless && lines_path.empty() && output.empty();
    if (chosen_in_stream && !chosen.is_null())
      lines << jsonLine({{"chosen", chosen}}) << "\n";
    if (headless)
      lines << jsonLine({{"summary", summary}}) << "\n";
    if (!common.quiet)
      std::cerr << std::fixed << std::setprecision(2) << "[live] done: captured "
                << captured << ", processed " << processed << ", dropped " << dropped
                << " (" << (captured ? 100.0 * dropped / captured : 0.0) << " %), "
                << summary["processed_fps"].get<double>() << " processed fps, "
                << latency.text() << ", peak RSS "
                << summary["peak_rss_mb"].get<double>() << " MB\n";
    if (!chosen.is_null() && !chosen_in_stream) {
      const std::string text = io::dumpJson(chosen);
      if (output.empty())
        std::cout << text;
      else
        io::writeFileAtomic(output, text);
    }
    else if (!output.empty()) {
      std::cerr << "edgegrasp_live: no grasp was chosen; " << output
                << " not written\n";
      if (rc == 0 || rc == kExitInterrupted)
        rc = kExitNothingChosen;
    }
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_live: " << e.what() << "\n";
    return 1;
  }
}

} // namespace cli
} // namespace edgegrasp
