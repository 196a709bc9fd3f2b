// edgegrasp_bench: our edge labelling and planner next to PCL's organized edge
// detectors, on real mOSD frames (when ../shared/data is present) and generated scenes,
// in one run so that ratios compare like with like. Speed lives here, never in test
// asserts.
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/depth_frame.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/io/shipped_profiles.h>
#include <edgegrasp/synth/benchmark_set.h>
#include <edgegrasp/synth/scene.h>

#include <benchmark/benchmark.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/organized_edge_detection.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

using namespace edgegrasp;

namespace {

std::string
dataDir()
{
  const char* env = std::getenv("EDGEGRASP_DATA");
  return env ? env : EDGEGRASP_SHARED_DATA;
}

// The benchmark frames: five mOSD scenes spanning the categories (boxes, stacked,
// occluded, cylindric, complex), or generated scenes when the shared data is absent.
const std::vector<std::string>&
frameNames()
{
  static const std::vector<std::string> names = {
      "learn/learn5", "learn/learn20", "learn/learn28", "learn/learn38", "test/test57"};
  return names;
}

struct Frame {
  filters::OrganizedXYZ xyz;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
};

const Frame&
frame(int k)
{
  static std::map<int, Frame> cache;
  auto it = cache.find(k);
  if (it != cache.end())
    return it->second;
  Frame f;
  const std::string path = dataDir() + "/mosd/" + frameNames()[k] + ".pcd";
  if (std::filesystem::exists(path))
    f.xyz = io::loadFrame(path).xyz;
  else {
    const synth::Scene s = io::loadScene(std::string(EDGEGRASP_SOURCE_DIR) +
                                         "/samples/scenes/table_mixed.yaml");
    synth::Rendering r;
    std::string e;
    synth::render(s, r, e);
    f.xyz = r.xyz;
  }
  f.cloud.reset(new pcl::PointCloud<pcl::PointXYZ>(f.xyz.width, f.xyz.height));
  for (std::size_t i = 0; i < f.xyz.size(); ++i)
    (*f.cloud)[i] = pcl::PointXYZ(f.xyz.x[i], f.xyz.y[i], f.xyz.z[i]);
  f.cloud->is_dense = false;
  return cache.emplace(k, std::move(f)).first->second;
}

void
frameArgs(benchmark::internal::Benchmark* b)
{
  for (int k = 0; k < static_cast<int>(frameNames().size()); ++k)
    b->Arg(k);
}

// Reading a frame from disk: edgegrasp's strict reader against PCL's, same file (mOSD
// binary_compressed; skipped without the shared data).
std::string
pcdPath(int k)
{
  return dataDir() + "/mosd/" + frameNames()[k] + ".pcd";
}

void
BM_ReadPcdOurs(benchmark::State& state)
{
  const std::string path = pcdPath(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data absent");
    return;
  }
  for (auto _ : state) {
    const io::Frame f = io::loadFrame(path);
    benchmark::DoNotOptimize(f.xyz.z.data());
  }
}
BENCHMARK(BM_ReadPcdOurs)->Apply(frameArgs)->Unit(benchmark::kMillisecond);

void
BM_ReadPcdPcl(benchmark::State& state)
{
  const std::string path = pcdPath(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data absent");
    return;
  }
  for (auto _ : state) {
    pcl::PCLPointCloud2 blob;
    pcl::io::loadPCDFile(path, blob);
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    benchmark::DoNotOptimize(xyz.data());
  }
}
BENCHMARK(BM_ReadPcdPcl)->Apply(frameArgs)->Unit(benchmark::kMillisecond);

// Ours: DD with object side + CD with convex/concave, one call.
void
BM_EdgesOurs(benchmark::State& state)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  std::vector<std::uint32_t> labels;
  std::string error;
  for (auto _ : state) {
    filters::labelEdges(f.xyz, filters::EdgeParams{}, labels, error);
    benchmark::DoNotOptimize(labels.data());
  }
}
BENCHMARK(BM_EdgesOurs)->Apply(frameArgs)->Unit(benchmark::kMillisecond);

// The same with open gaps off (EdgeParams::open_gaps_are_dd): what telling the gaps
// open to the frame's edge costs.
void
BM_EdgesOursOpenGapsOff(benchmark::State& state)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  filters::EdgeParams p;
  p.open_gaps_are_dd = false;
  std::vector<std::uint32_t> labels;
  std::string error;
  for (auto _ : state) {
    filters::labelEdges(f.xyz, p, labels, error);
    benchmark::DoNotOptimize(labels.data());
  }
}
BENCHMARK(BM_EdgesOursOpenGapsOff)->Apply(frameArgs)->Unit(benchmark::kMillisecond);

// The same call on 1 and 2 threads (EdgeParams::threads, labels identical): the ratio
// BM_EdgesThreads/k/1 over /k/2 in one run is what the second core buys.
void
BM_EdgesThreads(benchmark::State& state)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  filters::EdgeParams p;
  p.threads = static_cast<int>(state.range(1));
  std::vector<std::uint32_t> labels;
  std::string error;
  for (auto _ : state) {
    filters::labelEdges(f.xyz, p, labels, error);
    benchmark::DoNotOptimize(labels.data());
  }
}
BENCHMARK(BM_EdgesThreads)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// PCL: depth discontinuities only (occluding/occluded/NaN boundary).
void
BM_EdgesPclOrganizedEdgeBase(benchmark::State& state)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  pcl::OrganizedEdgeBase<pcl::PointXYZ, pcl::Label> oed;
  oed.setDepthDisconThreshold(0.02f);
  oed.setMaxSearchNeighbors(50);
  oed.setEdgeType(oed.EDGELABEL_NAN_BOUNDARY | oed.EDGELABEL_OCCLUDING |
                  oed.EDGELABEL_OCCLUDED);
  oed.setInputCloud(f.cloud);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  for (auto _ : state) {
    labels.clear();
    indices.clear();
    oed.compute(labels, indices);
    benchmark::DoNotOptimize(labels.data());
  }
}
BENCHMARK(BM_EdgesPclOrganizedEdgeBase)
    ->Apply(frameArgs)
    ->Unit(benchmark::kMillisecond);

// PCL: integral-image normals + depth and high-curvature edges (its CD counterpart).
void
BM_EdgesPclOrganizedEdgeFromNormals(benchmark::State& state)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  ne.setNormalSmoothingSize(10.0f);
  ne.setBorderPolicy(ne.BORDER_POLICY_MIRROR);
  pcl::OrganizedEdgeFromNormals<pcl::PointXYZ, pcl::Normal, pcl::Label> oed;
  oed.setDepthDisconThreshold(0.02f);
  oed.setMaxSearchNeighbors(50);
  oed.setEdgeType(oed.EDGELABEL_NAN_BOUNDARY | oed.EDGELABEL_OCCLUDING |
                  oed.EDGELABEL_OCCLUDED | oed.EDGELABEL_HIGH_CURVATURE);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  for (auto _ : state) {
    ne.setInputCloud(f.cloud);
    ne.compute(*normals);
    oed.setInputNormals(normals);
    oed.setInputCloud(f.cloud);
    labels.clear();
    indices.clear();
    oed.compute(labels, indices);
    benchmark::DoNotOptimize(labels.data());
  }
}
BENCHMARK(BM_EdgesPclOrganizedEdgeFromNormals)
    ->Apply(frameArgs)
    ->Unit(benchmark::kMillisecond);

// The whole planner per frame (edges → grasps), default Baxter gripper, known
// intrinsics.
void
pipeline(benchmark::State& state, const PlannerParams& params,
         const GripperProfile& gripper = GripperProfile{}, bool known_camera = true)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  const GraspPlanner planner(params, gripper);
  const CameraIntrinsics k = CameraIntrinsics::kinectV1();
  PlanResult r;
  std::string error;
  double edges = 0, segments = 0, pairs = 0, geometry = 0, ranking = 0;
  for (auto _ : state) {
    if (!planner.plan(f.xyz, known_camera ? &k : nullptr, r, error)) {
      state.SkipWithError(error.c_str()); // an early exit is no frame's time
      return;
    }
    edges += r.timing.edges_ms;
    segments += r.timing.segments_ms;
    pairs += r.timing.pairs_ms;
    geometry += r.timing.geometry_ms;
    ranking += r.timing.ranking_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["edges_ms"] = edges / n;
  state.counters["segments_ms"] = segments / n;
  state.counters["pairs_ms"] = pairs / n;
  state.counters["geometry_ms"] = geometry / n;
  state.counters["ranking_ms"] = ranking / n;
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
}

void
BM_PipelineOurs(benchmark::State& state)
{
  pipeline(state, PlannerParams{});
}
BENCHMARK(BM_PipelineOurs)->Apply(frameArgs)->Unit(benchmark::kMillisecond);

// Baseline: the same without rim pinches (RimParams::enabled).
void
BM_PipelineOursNoRims(benchmark::State& state)
{
  PlannerParams p;
  p.rims.enabled = false;
  pipeline(state, p);
}
BENCHMARK(BM_PipelineOursNoRims)->Apply(frameArgs)->Unit(benchmark::kMillisecond);

// The same without a camera profile: the intrinsics recovered from the cloud first
// (estimateIntrinsics), as edgegrasp_pcd and edgegrasp_eval do without --camera.
void
BM_PipelineOursRecoveredIntrinsics(benchmark::State& state)
{
  pipeline(state, PlannerParams{}, GripperProfile{}, false);
}
BENCHMARK(BM_PipelineOursRecoveredIntrinsics)
    ->Apply(frameArgs)
    ->Unit(benchmark::kMillisecond);

// Frame to ranked grasps on 1 and 2 threads (PlannerParams::threads: edges and the
// pairs' geometry; the grasps are identical). Real time: the second thread's work is
// not on the calling thread's clock.
void
BM_PipelineThreads(benchmark::State& state)
{
  PlannerParams p;
  p.threads = static_cast<int>(state.range(1));
  pipeline(state, p);
}
BENCHMARK(BM_PipelineThreads)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Hands side by side on the same frames: the parallel Robotiq 2F-85 profile (pairs) and
// the shipped three-finger hands (triples). The ratio three-finger / parallel is the
// cost of triples.
void
BM_PipelineHand(benchmark::State& state)
{
  static const char* const names[] = {"robotiq_2f85", "three_finger_opposed",
                                      "three_jaw_centric"};
  const char* name = names[state.range(1)];
  state.SetLabel(name);
  pipeline(state, PlannerParams{}, io::gripperByNameOrPath(name));
}
BENCHMARK(BM_PipelineHand)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

// The same pipeline with a sensor model: thresholds from its noise and, for time of
// flight and stereo, its pre-filter (a copy of the frame and one pass over it). Compare
// with BM_PipelineOurs on the same frame.
void
BM_PipelineOursSensor(benchmark::State& state)
{
  static const char* const names[] = {"kinect_v1", "kinect_one", "realsense_d435"};
  const char* name = names[state.range(1)];
  PlannerParams p;
  SensorModel::preset(name, p.sensor);
  state.SetLabel(name);
  pipeline(state, p);
}
BENCHMARK(BM_PipelineOursSensor)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

// A real active-stereo frame to ranked grasps: the shared RealSense D4xx depth PNGs
// with the D435 camera profile that ships in samples/ (its sensor model: thresholds
// from the noise, the speckle and ramp filters), the Robotiq 2F-85, as `edgegrasp_pcd`
// runs them. Skipped without the shared data.
void
realSenseFrame(benchmark::State& state, bool ramps, bool rims = true)
{
  static const char* const names[] = {"000000", "000001", "000002",
                                      "000003", "000005", "000007"};
  const std::string path =
      dataDir() + "/ucn_realsense_demo/" + names[state.range(0)] + "-depth.png";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(
        "no shared RealSense frames (../shared/data/ucn_realsense_demo)");
    return;
  }
  static std::map<int, filters::OrganizedXYZ> cache;
  CameraIntrinsics camera =
      io::loadCameraProfile(std::string(EDGEGRASP_SOURCE_DIR) +
                            "/samples/cameras/realsense_d435_640x480.yaml");
  if (!ramps)
    camera.sensor.correlation_px = 0.0; // the pre-filter without its ramp pass
  if (!cache.count(static_cast<int>(state.range(0))))
    cache[static_cast<int>(state.range(0))] = io::loadDepthImage(path, camera).xyz;
  const filters::OrganizedXYZ& xyz = cache[static_cast<int>(state.range(0))];
  PlannerParams params;
  params.rims.enabled = rims;
  const GraspPlanner planner(params, io::gripperByNameOrPath("robotiq_2f85"));
  PlanResult r;
  std::string error;
  double edges = 0;
  for (auto _ : state) {
    if (!planner.plan(xyz, &camera, r, error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    edges += r.timing.edges_ms;
  }
  state.SetLabel(names[state.range(0)]);
  state.counters["edges_ms"] = edges / static_cast<double>(state.iterations());
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
}

void
BM_PipelineRealSense(benchmark::State& state)
{
  realSenseFrame(state, true);
}
BENCHMARK(BM_PipelineRealSense)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// Baseline: the same without the stereo ramp filter.
void
BM_PipelineRealSenseNoRamps(benchmark::State& state)
{
  realSenseFrame(state, false);
}
BENCHMARK(BM_PipelineRealSenseNoRamps)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// Baseline: the same without rim pinches (RimParams::enabled).
void
BM_PipelineRealSenseNoRims(benchmark::State& state)
{
  realSenseFrame(state, true, false);
}
BENCHMARK(BM_PipelineRealSenseNoRims)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// The pre-filter alone (a copy of the frame, then flying pixels for time of flight,
// speckles and ramps for stereo; sensor 2: stereo without the ramp pass, the baseline).
void
BM_SensorPrefilter(benchmark::State& state)
{
  const Frame& f = frame(static_cast<int>(state.range(0)));
  SensorModel s =
      state.range(1) == 0 ? SensorModel::kinectOne() : SensorModel::realsenseD435();
  if (state.range(1) == 2)
    s.correlation_px = 0.0;
  state.SetLabel(state.range(1) == 2 ? s.name + " without ramps" : s.name);
  const filters::EdgeParams e = applySensor(s, filters::EdgeParams{}, 525.0);
  std::size_t removed = 0;
  for (auto _ : state) {
    filters::OrganizedXYZ xyz = f.xyz;
    const PrefilterCounts c = prefilterDepth(s, e, xyz, 525.0);
    removed = c.flying + c.speckle + c.ramp;
    benchmark::DoNotOptimize(xyz.z.data());
  }
  state.counters["removed_px"] = static_cast<double>(removed);
}
BENCHMARK(BM_SensorPrefilter)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

// Baseline for the searches the simulator asked for: insertion fixed to the profile's,
// pre-grasp opening not searched (one step from max straight to the tight opening).
void
BM_PipelineOursNoOpeningInsertionSearch(benchmark::State& state)
{
  PlannerParams p;
  p.collision.insertion_step_m = 0;
  p.collision.pregrasp_opening_step_m = 0.1;
  pipeline(state, p);
}
BENCHMARK(BM_PipelineOursNoOpeningInsertionSearch)
    ->Apply(frameArgs)
    ->Unit(benchmark::kMillisecond);

// --- Scaling on generated scenes
// -------------------------------------------------------

// The README sample scene seen by a camera of `width` x 3/4·width pixels (same field of
// view).
const filters::OrganizedXYZ&
sizedScene(int width)
{
  static std::map<int, filters::OrganizedXYZ> cache;
  auto it = cache.find(width);
  if (it != cache.end())
    return it->second;
  synth::Scene s = io::loadScene(std::string(EDGEGRASP_SOURCE_DIR) +
                                 "/samples/scenes/table_mixed.yaml");
  const double k = width / 640.0;
  s.camera.width = width;
  s.camera.height = width * 3 / 4;
  s.camera.fx = s.camera.fy = 525.0 * k;
  s.camera.cx = (width - 1) / 2.0;
  s.camera.cy = (width * 3 / 4 - 1) / 2.0;
  synth::Rendering r;
  std::string e;
  synth::render(s, r, e);
  return cache.emplace(width, r.xyz).first->second;
}

void
runPipeline(benchmark::State& state, const filters::OrganizedXYZ& xyz)
{
  const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult r;
  std::string error;
  double edges = 0, rest = 0;
  for (auto _ : state) {
    planner.plan(xyz, nullptr, r, error);
    edges += r.timing.edges_ms;
    rest += r.timing.total_ms - r.timing.edges_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["edges_ms"] = edges / n;
  state.counters["after_edges_ms"] = rest / n;
  state.counters["pixels"] = static_cast<double>(xyz.size());
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
}

void
BM_PipelineOursImageSize(benchmark::State& state)
{
  runPipeline(state, sizedScene(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_PipelineOursImageSize)
    ->Arg(320)
    ->Arg(640)
    ->Arg(960)
    ->Arg(1280)
    ->Unit(benchmark::kMillisecond);

// Mixed boxes, cylinders and spheres from the synthetic benchmark set (clean, Kinect
// v1).
void
BM_PipelineOursObjectCount(benchmark::State& state)
{
  static std::map<int, filters::OrganizedXYZ> cache;
  const int count = static_cast<int>(state.range(0));
  if (!cache.count(count))
    for (const auto& ns : synth::benchmarkSet())
      if (ns.name.find("_mixed_") != std::string::npos &&
          ns.name.find("clean") != std::string::npos &&
          static_cast<int>(ns.scene.objects.size()) == count) {
        synth::Rendering r;
        std::string e;
        synth::render(ns.scene, r, e);
        cache[count] = r.xyz;
      }
  if (!cache.count(count)) {
    state.SkipWithError("no such scene in the benchmark set");
    return;
  }
  runPipeline(state, cache[count]);
}
BENCHMARK(BM_PipelineOursObjectCount)
    ->Arg(2)
    ->Arg(5)
    ->Arg(9)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

// --- Kinect One (512x424)
// -------------------------------------------------------------

// The README sample scene seen by a Kinect One (its intrinsics and time-of-flight
// noise), delivered as the device does: millimetres, mirrored left-right.
struct KinectOneFrame {
  io::DepthLens lens;
  std::vector<float> raw_mm;
};

const KinectOneFrame&
kinectOneFrame()
{
  static KinectOneFrame f = [] {
    synth::Scene s = io::loadScene(std::string(EDGEGRASP_SOURCE_DIR) +
                                   "/samples/scenes/table_mixed.yaml");
    s.camera = CameraIntrinsics::kinectOne();
    SensorModel::preset("kinect_one", s.camera.sensor);
    synth::Rendering r;
    std::string e;
    if (!synth::render(s, r, e) || r.xyz.width != 512 || r.xyz.height != 424) {
      std::fprintf(stderr, "edgegrasp_bench: Kinect One frame not rendered: %s\n",
                   e.c_str());
      std::exit(1);
    }
    KinectOneFrame out;
    out.lens.mirrored = true;
    out.lens.cx = (s.camera.width - 1) - s.camera.cx; // the device's mirrored image
    out.lens.cy = s.camera.cy;
    out.lens.fx = s.camera.fx;
    out.lens.fy = s.camera.fy;
    out.raw_mm.assign(r.xyz.size(), 0.0f);
    for (int v = 0; v < r.xyz.height; ++v)
      for (int u = 0; u < r.xyz.width; ++u) {
        const float z = r.xyz.z[static_cast<std::size_t>(v) * r.xyz.width + u];
        out.raw_mm[static_cast<std::size_t>(v) * r.xyz.width + (r.xyz.width - 1 - u)] =
            std::isfinite(z) ? 1000.0f * z : 0.0f;
      }
    return out;
  }();
  return f;
}

// A device frame to an organized pcl::PointXYZ cloud, as Kinect2Grabber does per frame
// (arg 1: with the factory lens undistortion of a typical device; 0: without).
void
BM_Kinect2Convert(benchmark::State& state)
{
  const KinectOneFrame& f = kinectOneFrame();
  io::DepthLens lens = f.lens;
  if (state.range(0)) {
    lens.k1 = 0.0905;
    lens.k2 = -0.268;
    lens.k3 = 0.0951;
  }
  const io::DepthFrameConverter conv(lens, 0.5, 4.5, state.range(0) != 0);
  pcl::PointCloud<pcl::PointXYZ> cloud(512, 424);
  for (auto _ : state) {
    conv.convertInterleaved(f.raw_mm.data(), 512, 424, &cloud[0].x, 4);
    benchmark::DoNotOptimize(cloud[0].x);
  }
}
BENCHMARK(BM_Kinect2Convert)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The planner on the Kinect One frame (its intrinsics and sensor model, the default
// Baxter gripper): what --kinect2 spends per frame after the conversion; the camera
// delivers one every 33.3 ms. For scale: BM_PipelineOursImageSize/640 is the same scene
// at 640x480 (intrinsics recovered per frame, no sensor model).
void
BM_PipelineKinectOne512x424(benchmark::State& state)
{
  const KinectOneFrame& f = kinectOneFrame();
  const io::DepthFrameConverter conv(f.lens, 0.5, 4.5, false);
  filters::OrganizedXYZ xyz;
  conv.convert(f.raw_mm.data(), 512, 424, xyz);
  CameraIntrinsics k = conv.intrinsics();
  SensorModel::preset("kinect_one", k.sensor);
  const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult r;
  std::string error;
  double edges = 0, total = 0;
  for (auto _ : state) {
    planner.plan(xyz, &k, r, error);
    edges += r.timing.edges_ms;
    total += r.timing.total_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["edges_ms"] = edges / n;
  state.counters["total_ms"] = total / n;
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
}
BENCHMARK(BM_PipelineKinectOne512x424)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
