// edgegrasp_bench_ros: the ROS 1 node's latency, cloud message in → poses out, next to
// the planner alone on the same frame in the same run (the goal: node ≤ planner
// + 15 ms at 640×480). A master of its own on a free loopback port and the node as a
// child process (tests/ros_harness.h), both stopped by PID at the end.
#include "../ros_harness.h"

#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/scene.h>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <geometry_msgs/PoseArray.h>
#include <std_msgs/String.h>

#include <cstdlib>
#include <memory>

using namespace edgegrasp;

namespace {

// mOSD learn5 (640×480, Kinect) when the shared data is present, else the generated
// sample scene (640×480).
const filters::OrganizedXYZ&
benchFrame()
{
  static const filters::OrganizedXYZ xyz = [] {
    const char* env = std::getenv("EDGEGRASP_DATA");
    const std::string path =
        std::string(env ? env : EDGEGRASP_SHARED_DATA) + "/mosd/learn/learn5.pcd";
    if (std::filesystem::exists(path))
      return io::loadFrame(path).xyz;
    synth::Rendering r;
    std::string e;
    synth::render(io::loadScene(std::string(EDGEGRASP_SOURCE_DIR) +
                                "/samples/scenes/table_mixed.yaml"),
                  r, e);
    return r.xyz;
  }();
  return xyz;
}

struct NodeUnderTest {
  std::unique_ptr<test::RosWorld> world;
  std::unique_ptr<test::Child> node;
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Publisher pub;
  std::unique_ptr<test::Latest<geometry_msgs::PoseArray>> poses;
  std::unique_ptr<test::Latest<std_msgs::String>> json;
};

bool started = false;

NodeUnderTest&
nodeUnderTest()
{
  static NodeUnderTest n = [] {
    started = true;
    NodeUnderTest t;
    t.world = std::make_unique<test::RosWorld>(
        std::string(EDGEGRASP_BINARY_DIR) + "/ros_bench/" + std::to_string(::getpid()));
    ros::param::set("/bench/edgegrasp/max_grasps", 0);
    t.node = std::make_unique<test::Child>(
        std::vector<std::string>{
            std::string(EDGEGRASP_BINARY_DIR) + "/apps/edgegrasp_ros", "__ns:=/bench"},
        t.world->dir() + "/node.log");
    t.nh = std::make_unique<ros::NodeHandle>();
    t.pub = t.nh->advertise<sensor_msgs::PointCloud2>("/bench/points", 1);
    t.poses = std::make_unique<test::Latest<geometry_msgs::PoseArray>>(*t.nh,
                                                                       "/bench/grasps");
    t.json =
        std::make_unique<test::Latest<std_msgs::String>>(*t.nh, "/bench/grasps_json");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (t.pub.getNumSubscribers() == 0 && t.node->running() &&
           std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    t.poses->connected(30.0);
    t.json->connected(30.0);
    return t;
  }();
  return n;
}

// The planner alone, as the node runs it: default gripper, intrinsics recovered from
// the cloud.
void
BM_RosBaselinePlannerAlone(benchmark::State& state)
{
  const filters::OrganizedXYZ& xyz = benchFrame();
  const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult r;
  std::string error;
  for (auto _ : state)
    if (!planner.plan(xyz, nullptr, r, error))
      state.SkipWithError(error.c_str());
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
}
BENCHMARK(BM_RosBaselinePlannerAlone)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// Publish the frame, wait for its poses (matched by stamp): the time a controller
// waits. Counters: the planner's own time inside the node, and the node's callback up
// to the poses' publication; the rest is transport and (de)serialization both ways.
void
BM_RosNodeCloudInToPosesOut(benchmark::State& state)
{
  NodeUnderTest& n = nodeUnderTest();
  if (!n.node->running()) {
    state.SkipWithError(("edgegrasp_ros exited: " + n.node->output()).c_str());
    return;
  }
  sensor_msgs::PointCloud2 cloud =
      test::cloudMessage(benchFrame(), "camera_depth_optical_frame", ros::Time(1, 0));
  double planner_ms = 0, callback_ms = 0;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    cloud.header.stamp = ros::Time(1000, ++seq);
    n.poses->clear();
    n.json->clear();
    const auto sent = std::chrono::steady_clock::now();
    n.pub.publish(cloud);
    std::optional<geometry_msgs::PoseArray> p;
    while ((p = n.poses->take(30.0)) && p->header.stamp != cloud.header.stamp)
      n.poses->clear();
    if (!p) {
      state.SkipWithError("no poses within 30 s");
      return;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(n.poses->arrived() - sent).count();
    state.SetIterationTime(ms / 1000.0);
    const auto j = n.json->take(30.0);
    if (j) {
      const nlohmann::json d = nlohmann::json::parse(j->data);
      planner_ms += d["timing_ms"]["total"].get<double>();
      callback_ms += d["ros"]["callback_to_poses_ms"].get<double>();
    }
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["planner_ms"] = planner_ms / k;
  state.counters["node_callback_ms"] = callback_ms / k;
}
BENCHMARK(BM_RosNodeCloudInToPosesOut)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(3.0);

} // namespace

int
main(int argc, char** argv)
{
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  if (started)
    nodeUnderTest().node->stop(); // the master stops with the world, at exit
  benchmark::Shutdown();
  return 0;
}
