// The Kinect One grabber on libfreenect2 (depth only). Without libfreenect2 the class
// keeps its interface and refuses to construct.
#include <edgegrasp/io/kinect2_grabber.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>

#ifdef EDGEGRASP_HAVE_FREENECT2
#include <libfreenect2/logger.h>
#include <libfreenect2/packet_pipeline.h>

#include <libfreenect2/frame_listener.hpp>
#include <libfreenect2/libfreenect2.hpp>
#endif

namespace edgegrasp {
namespace io {

bool
Kinect2Grabber::parsePipeline(const std::string& name, Pipeline& out)
{
  if (name == "cpu")
    out = Pipeline::Cpu;
  else if (name == "opengl")
    out = Pipeline::OpenGL;
  else if (name == "opencl")
    out = Pipeline::OpenCL;
  else
    return false;
  return true;
}

#ifndef EDGEGRASP_HAVE_FREENECT2

struct Kinect2Grabber::Impl {};

Kinect2Grabber::Kinect2Grabber(const Options&)
{
  throw Kinect2Error(
      "built without Kinect One support: libfreenect2 was not found when "
      "edgegrasp was configured (README, Kinect One)");
}
Kinect2Grabber::~Kinect2Grabber() noexcept = default;
void
Kinect2Grabber::start()
{}
void
Kinect2Grabber::stop()
{}
bool
Kinect2Grabber::isRunning() const
{
  return false;
}
std::string
Kinect2Grabber::serial() const
{
  return {};
}
DepthLens
Kinect2Grabber::lens() const
{
  return {};
}
CameraIntrinsics
Kinect2Grabber::intrinsics() const
{
  return {};
}
bool
Kinect2Grabber::available()
{
  return false;
}
std::string
Kinect2Grabber::pipelinesAvailable()
{
  return "none (built without libfreenect2)";
}

#else

namespace {

// libfreenect2 prints to stdout by default, which would land in the JSON lines.
class StderrLogger : public libfreenect2::Logger {
public:
  explicit StderrLogger(Level level)
  {
    level_ = level;
  }
  void
  log(Level level, const std::string& message) override
  {
    if (level > level_)
      return; // libfreenect2 hands every message to the logger
    // One write per line: messages come from libfreenect2's several threads.
    std::cerr << ("[kinect2] " + level2str(level) + ": " + message + "\n");
  }
};

void
routeLogging()
{
  static std::once_flag once;
  std::call_once(once, [] {
    const bool asked = std::getenv("LIBFREENECT2_LOGGER_LEVEL") != nullptr;
    libfreenect2::setGlobalLogger(
        new StderrLogger(asked ? libfreenect2::Logger::getDefaultLevel()
                               : libfreenect2::Logger::Warning));
  });
}

libfreenect2::PacketPipeline*
makePipeline(Kinect2Grabber::Pipeline p)
{
  switch (p) {
  case Kinect2Grabber::Pipeline::Cpu: return new libfreenect2::CpuPacketPipeline();
  case Kinect2Grabber::Pipeline::OpenGL:
#ifdef LIBFREENECT2_WITH_OPENGL_SUPPORT
    return new libfreenect2::OpenGLPacketPipeline();
#else
    throw Kinect2Error(
        "libfreenect2 was built without the OpenGL pipeline; available: " +
        Kinect2Grabber::pipelinesAvailable());
#endif
  case Kinect2Grabber::Pipeline::OpenCL:
#ifdef LIBFREENECT2_WITH_OPENCL_SUPPORT
    return new libfreenect2::OpenCLPacketPipeline();
#else
    throw Kinect2Error(
        "libfreenect2 was built without the OpenCL pipeline; available: " +
        Kinect2Grabber::pipelinesAvailable());
#endif
  }
  throw Kinect2Error("unknown libfreenect2 pipeline");
}

} // namespace

struct Kinect2Grabber::Impl : public libfreenect2::FrameListener {
  Options options;
  std::unique_ptr<libfreenect2::Freenect2> context;
  libfreenect2::Freenect2Device* device = nullptr; // owned; closed and deleted last
  std::string serial;
  std::atomic<bool> running{false};
  boost::signals2::signal<Callback>* signal = nullptr;

  mutable std::mutex mutex; // guards converter (set by start(), read per frame)
  std::shared_ptr<const DepthFrameConverter> converter;
  std::once_flag bad_frame_reported, error_reported;

  bool
  onNewFrame(libfreenect2::Frame::Type type, libfreenect2::Frame* frame) override
  {
    // Runs on libfreenect2's decoding thread: nothing may escape it (std::terminate).
    try {
      deliver(type, frame);
    } catch (const std::exception& e) {
      std::call_once(error_reported, [&] {
        std::cerr << ("[kinect2] error: a depth frame was dropped: " +
                      std::string(e.what()) + "\n");
      });
    }
    return false; // libfreenect2 keeps (and reuses) its buffer
  }

  void
  deliver(libfreenect2::Frame::Type type, libfreenect2::Frame* frame)
  {
    if (type != libfreenect2::Frame::Depth || !frame)
      return; // IR frames are not used
    std::shared_ptr<const DepthFrameConverter> conv;
    {
      std::lock_guard<std::mutex> lock(mutex);
      conv = converter;
    }
    if (!conv || !signal || signal->num_slots() == 0)
      return;
    const DepthLens& lens = conv->lens();
    if (frame->bytes_per_pixel != 4 || frame->width != std::size_t(lens.width) ||
        frame->height != std::size_t(lens.height)) {
      std::call_once(bad_frame_reported, [&] {
        std::cerr << "[kinect2] warning: depth frames of " << frame->width << "x"
                  << frame->height << "x" << frame->bytes_per_pixel
                  << " bytes are dropped (expected " << lens.width << "x" << lens.height
                  << "x4)\n";
      });
      return;
    }
    auto cloud = std::make_shared<Cloud>();
    cloud->width = static_cast<std::uint32_t>(lens.width);
    cloud->height = static_cast<std::uint32_t>(lens.height);
    cloud->is_dense = false;
    cloud->resize(static_cast<std::size_t>(lens.width) * lens.height);
    conv->convertInterleaved(reinterpret_cast<const float*>(frame->data), frame->width,
                             frame->height, &(*cloud)[0].x,
                             sizeof(pcl::PointXYZ) / sizeof(float));
    cloud->header.stamp = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(
            std::chrono::system_clock::now().time_since_epoch())
            .count());
    cloud->header.seq = frame->sequence;
    cloud->header.frame_id = "kinect2_" + serial + "_depth_optical_frame";
    (*signal)(cloud);
  }
};

Kinect2Grabber::Kinect2Grabber(const Options& options) : impl_(std::make_unique<Impl>())
{
  impl_->options = options;
  if (!(options.min_depth_m >= 0 && options.max_depth_m > options.min_depth_m &&
        options.max_depth_m <= 12.0))
    throw Kinect2Error(
        "Kinect One depth range [" + std::to_string(options.min_depth_m) + ", " +
        std::to_string(options.max_depth_m) + "] m: expected 0 <= min < max <= 12");
  routeLogging();
  // A pipeline this build lacks is reported before looking for devices.
  std::unique_ptr<libfreenect2::PacketPipeline> pipe(makePipeline(options.pipeline));
  impl_->context = std::make_unique<libfreenect2::Freenect2>();
  const int n = impl_->context->enumerateDevices();
  if (n <= 0)
    throw Kinect2Error(
        "no Kinect One found (libfreenect2 sees no device: check that it "
        "is powered, on a USB 3 port, and that the udev rule is installed)");
  std::string serials;
  int index = options.serial.empty() ? 0 : -1;
  for (int k = 0; k < n; ++k) {
    const std::string s = impl_->context->getDeviceSerialNumber(k);
    serials += (k ? ", " : "") + s;
    if (!options.serial.empty() && s == options.serial)
      index = k;
  }
  if (index < 0)
    throw Kinect2Error("no Kinect One with serial '" + options.serial +
                       "'; connected: " + serials);
  // openDevice takes the pipeline, on failure too.
  impl_->device = impl_->context->openDevice(index, pipe.release());
  if (!impl_->device)
    throw Kinect2Error("the Kinect One " +
                       impl_->context->getDeviceSerialNumber(index) +
                       " does not open (another program may hold it)");
  impl_->serial = impl_->device->getSerialNumber();
  libfreenect2::Freenect2Device::Config config;
  config.MinDepth = static_cast<float>(options.min_depth_m);
  config.MaxDepth = static_cast<float>(options.max_depth_m);
  impl_->device->setConfiguration(config);
  impl_->signal = createSignal<Callback>();
  impl_->device->setIrAndDepthFrameListener(impl_.get());
}

Kinect2Grabber::~Kinect2Grabber() noexcept
{
  try {
    stop();
    disconnect_all_slots<Callback>();
  } catch (...) {
  }
  if (impl_ && impl_->device) {
    impl_->device->close();
    delete impl_->device;
  }
}

void
Kinect2Grabber::start()
{
  if (impl_->running)
    return;
  if (!impl_->device->startStreams(false, true))
    throw Kinect2Error("the Kinect One " + impl_->serial + " does not start streaming");
  const auto p = impl_->device->getIrCameraParams(); // valid once started
  DepthLens lens;
  lens.fx = p.fx;
  lens.fy = p.fy;
  lens.cx = p.cx;
  lens.cy = p.cy;
  lens.k1 = p.k1;
  lens.k2 = p.k2;
  lens.k3 = p.k3;
  lens.p1 = p.p1;
  lens.p2 = p.p2;
  lens.mirrored = true; // libfreenect2 delivers the image as seen in a mirror
  try {
    auto conv = std::make_shared<const DepthFrameConverter>(
        lens, impl_->options.min_depth_m, impl_->options.max_depth_m,
        impl_->options.undistort);
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->converter = std::move(conv);
  } catch (const std::invalid_argument& e) {
    impl_->device->stop();
    throw Kinect2Error("the Kinect One " + impl_->serial +
                       " reports unusable intrinsics: " + e.what());
  }
  impl_->running = true;
}

void
Kinect2Grabber::stop()
{
  if (!impl_ || !impl_->running)
    return;
  impl_->device->stop();
  impl_->running = false;
}

bool
Kinect2Grabber::isRunning() const
{
  return impl_->running;
}

std::string
Kinect2Grabber::serial() const
{
  return impl_->serial;
}

DepthLens
Kinect2Grabber::lens() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->converter ? impl_->converter->lens() : DepthLens{};
}

CameraIntrinsics
Kinect2Grabber::intrinsics() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex);
  CameraIntrinsics k =
      impl_->converter ? impl_->converter->intrinsics() : CameraIntrinsics::kinectOne();
  SensorModel::preset("kinect_one", k.sensor);
  return k;
}

bool
Kinect2Grabber::available()
{
  return true;
}

std::string
Kinect2Grabber::pipelinesAvailable()
{
  std::string s = "cpu";
#ifdef LIBFREENECT2_WITH_OPENGL_SUPPORT
  s += ", opengl";
#endif
#ifdef LIBFREENECT2_WITH_OPENCL_SUPPORT
  s += ", opencl";
#endif
  return s;
}

#endif

} // namespace io
} // namespace edgegrasp
