// edgegrasp_ros end to end: a master of its own on a free loopback port, the node as a
// child process, a stored cloud published as a driver would; the poses must carry the
// cloud's frame and stamp and equal edgegrasp_pcd's on the same file. Every process
// started here is stopped by its PID.
#include "ros_harness.h"

#include <edgegrasp/io/cloud_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdio>

using namespace edgegrasp;
namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(EDGEGRASP_BINARY_DIR) + "/apps/";
const std::string kSrc = EDGEGRASP_SOURCE_DIR;
const std::string kFrame = "camera_depth_optical_frame";
const ros::Time kStamp(1765000000, 123456789);

std::string
run(const std::string& cmd)
{
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw std::runtime_error(cmd + ": exit " + std::to_string(rc));
  return cmd;
}

nlohmann::json
readJson(const std::string& path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class RosNode : public ::testing::Test {
protected:
  static void
  SetUpTestSuite()
  {
    const std::string dir =
        std::string(EDGEGRASP_BINARY_DIR) + "/ros_test/" + std::to_string(::getpid());
    world_ = new test::RosWorld(dir);
    scene_ = dir + "/table_mixed.pcd";
    run(kBin + "edgegrasp_synth " + kSrc + "/samples/scenes/table_mixed.yaml -o " +
        scene_ + " >/dev/null");
  }
  static void
  TearDownTestSuite()
  {
    delete world_;
    world_ = nullptr;
  }

  // Sets the node's private parameters under /NS/edgegrasp and starts it in /NS.
  std::unique_ptr<test::Child>
  startNode(const std::string& ns,
            const std::map<std::string, XmlRpc::XmlRpcValue>& params)
  {
    for (const auto& kv : params)
      ros::param::set("/" + ns + "/edgegrasp/" + kv.first, kv.second);
    auto node = std::make_unique<test::Child>(
        std::vector<std::string>{kBin + "edgegrasp_ros", "__ns:=/" + ns},
        world_->dir() + "/" + ns + ".log");
    return node;
  }

  // Waits until the node subscribes to `pub`'s topic (false: it exited or took 30 s).
  static bool
  connected(test::Child& node, const ros::Publisher& pub)
  {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (pub.getNumSubscribers() == 0) {
      if (!node.running() || std::chrono::steady_clock::now() > end)
        return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

  sensor_msgs::PointCloud2
  sceneCloud() const
  {
    return test::cloudMessage(io::loadFrame(scene_).xyz, kFrame, kStamp);
  }

  static void
  expectPose(const geometry_msgs::Pose& p, const nlohmann::json& j,
             const std::string& what)
  {
    const auto pos = j.at("position"), q = j.at("orientation_xyzw");
    EXPECT_NEAR(p.position.x, pos[0].get<double>(), 1e-9) << what;
    EXPECT_NEAR(p.position.y, pos[1].get<double>(), 1e-9) << what;
    EXPECT_NEAR(p.position.z, pos[2].get<double>(), 1e-9) << what;
    EXPECT_NEAR(p.orientation.x, q[0].get<double>(), 1e-9) << what;
    EXPECT_NEAR(p.orientation.y, q[1].get<double>(), 1e-9) << what;
    EXPECT_NEAR(p.orientation.z, q[2].get<double>(), 1e-9) << what;
    EXPECT_NEAR(p.orientation.w, q[3].get<double>(), 1e-9) << what;
  }

  static test::RosWorld* world_;
  static std::string scene_;
  ros::NodeHandle nh_;
};

test::RosWorld* RosNode::world_ = nullptr;
std::string RosNode::scene_;

} // namespace

TEST_F(RosNode, PosesCarryTheCloudsFrameAndStampAndEqualThePcdPrograms)
{
  const std::string gripper = kSrc + "/samples/grippers/robotiq_2f85.yaml";
  const std::string json = world_->dir() + "/pcd_camera.json";
  run(kBin + "edgegrasp_pcd " + scene_ + " -o " + json + " --gripper " + gripper +
      " >/dev/null");
  const nlohmann::json expected = readJson(json);
  ASSERT_GE(expected["grasps"].size(), 2u) << "the sample scene should give grasps";

  auto node = startNode("cam", {{"gripper", XmlRpc::XmlRpcValue("robotiq_2f85")},
                                {"max_grasps", XmlRpc::XmlRpcValue(0)}});
  ros::Publisher pub = nh_.advertise<sensor_msgs::PointCloud2>("/cam/points", 1);
  test::Latest<geometry_msgs::PoseArray> poses(nh_, "/cam/grasps");
  test::Latest<visualization_msgs::MarkerArray> markers(nh_, "/cam/grasp_markers");
  test::Latest<std_msgs::String> doc(nh_, "/cam/grasps_json");
  ASSERT_TRUE(connected(*node, pub)) << node->output();
  ASSERT_TRUE(poses.connected(30.0) && markers.connected(30.0) && doc.connected(30.0));

  const sensor_msgs::PointCloud2 cloud = sceneCloud();
  poses.clear();
  const auto sent = std::chrono::steady_clock::now();
  pub.publish(cloud);
  const auto p = poses.take(60.0);
  ASSERT_TRUE(p) << "no poses within 60 s\n" << node->output();
  const double latency_ms =
      std::chrono::duration<double, std::milli>(poses.arrived() - sent).count();
  EXPECT_EQ(p->header.frame_id, kFrame);
  EXPECT_EQ(p->header.stamp, kStamp);
  ASSERT_EQ(p->poses.size(), expected["grasps"].size());
  for (std::size_t k = 0; k < p->poses.size(); ++k)
    expectPose(p->poses[k], expected["grasps"][k]["robot"]["camera"]["grasp"],
               "grasp " + std::to_string(k + 1));

  const auto m = markers.take(10.0);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->markers.size(), 1 + 4 * p->poses.size());
  const auto d = doc.take(10.0);
  ASSERT_TRUE(d);
  const nlohmann::json got = nlohmann::json::parse(d->data);
  EXPECT_EQ(got["schema"], expected["schema"]);
  EXPECT_EQ(got["grasps"].size(), expected["grasps"].size());
  EXPECT_EQ(got["ros"]["frame_id"], kFrame);
  // One schema: the pcd document's keys plus the "ros" block, nothing else.
  for (const auto& kv : got.items())
    EXPECT_TRUE(kv.key() == "ros" || expected.contains(kv.key())) << kv.key();
  for (const auto& kv : expected.items())
    EXPECT_TRUE(got.contains(kv.key())) << kv.key();
  EXPECT_EQ(got["ros"]["stamp"]["nsecs"], kStamp.nsec);
  const double planner_ms = got["timing_ms"]["total"].get<double>();
  std::printf("cloud in -> poses out %.1f ms, planner %.1f ms (one frame, %dx%d)\n",
              latency_ms, planner_ms, cloud.width, cloud.height);
  RecordProperty("latency_ms", std::to_string(latency_ms));
  RecordProperty("planner_ms", std::to_string(planner_ms));
  node->stop(); // SIGINT: a clean shutdown, exit 0
  EXPECT_EQ(node->exitCode(), 0) << node->output();
}

TEST_F(RosNode, TargetFrameThroughTfEqualsThePcdProgramsExtrinsics)
{
  // The camera 1 m above the base, looking down, 0.4 m forward.
  const std::string yaml = world_->dir() + "/extrinsics.yaml";
  {
    std::ofstream out(yaml);
    out << "parent_frame: base_link\nchild_frame: " << kFrame
        << "\ntranslation_m: [0.4, 0.0, 1.0]\nrotation_xyzw: [1.0, 0.0, 0.0, 0.0]\n";
  }
  const std::string json = world_->dir() + "/pcd_base.json";
  run(kBin + "edgegrasp_pcd " + scene_ + " -o " + json + " --extrinsics " + yaml +
      " >/dev/null");
  const nlohmann::json expected = readJson(json);
  ASSERT_FALSE(expected["grasps"].empty());

  tf2_ros::StaticTransformBroadcaster tf;
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "base_link";
  t.header.stamp = kStamp;
  t.child_frame_id = kFrame;
  t.transform.translation.x = 0.4;
  t.transform.translation.z = 1.0;
  t.transform.rotation.x = 1.0;
  tf.sendTransform(t);

  auto node = startNode("base", {{"target_frame", XmlRpc::XmlRpcValue("base_link")},
                                 {"tf_timeout", XmlRpc::XmlRpcValue(2.0)},
                                 {"max_grasps", XmlRpc::XmlRpcValue(3)}});
  ros::Publisher pub = nh_.advertise<sensor_msgs::PointCloud2>("/base/points", 1);
  test::Latest<geometry_msgs::PoseArray> poses(nh_, "/base/grasps");
  ASSERT_TRUE(connected(*node, pub)) << node->output();
  ASSERT_TRUE(poses.connected(30.0)) << node->output();
  pub.publish(sceneCloud());
  const auto p = poses.take(60.0);
  ASSERT_TRUE(p) << node->output();
  EXPECT_EQ(p->header.frame_id, "base_link");
  EXPECT_EQ(p->header.stamp, kStamp);
  ASSERT_EQ(p->poses.size(), std::min<std::size_t>(3, expected["grasps"].size()));
  for (std::size_t k = 0; k < p->poses.size(); ++k)
    expectPose(p->poses[k], expected["grasps"][k]["robot"]["base"]["grasp"],
               "grasp " + std::to_string(k + 1));
}

TEST_F(RosNode, UnorganizedCloudIsALoggedErrorAndTheNodeGoesOn)
{
  auto node = startNode("flat", {});
  ros::Publisher pub = nh_.advertise<sensor_msgs::PointCloud2>("/flat/points", 1);
  test::Latest<geometry_msgs::PoseArray> poses(nh_, "/flat/grasps");
  ASSERT_TRUE(connected(*node, pub)) << node->output();
  ASSERT_TRUE(poses.connected(30.0)) << node->output();
  sensor_msgs::PointCloud2 flat = sceneCloud();
  flat.width *= flat.height;
  flat.height = 1;
  flat.row_step = flat.width * flat.point_step;
  pub.publish(flat);
  EXPECT_FALSE(poses.next(2.0)) << "an unorganized cloud gave poses";
  ASSERT_TRUE(node->running()) << node->output();
  EXPECT_NE(node->output().find("is not organized"), std::string::npos)
      << node->output();
  pub.publish(sceneCloud());
  EXPECT_TRUE(poses.next(60.0)) << node->output();
  // A frame name that is not UTF-8 reaches the JSON document too.
  sensor_msgs::PointCloud2 odd = sceneCloud();
  odd.header.frame_id = "cam\xff\xfe";
  pub.publish(odd);
  EXPECT_TRUE(poses.next(60.0)) << node->output();
  std::this_thread::sleep_for(
      std::chrono::milliseconds(500)); // the JSON after the poses
  EXPECT_TRUE(node->running()) << node->output();
}

TEST_F(RosNode, TriggerPlansOnlyTheNextFrame)
{
  auto node = startNode("trig", {{"continuous", XmlRpc::XmlRpcValue(false)}});
  ros::Publisher pub = nh_.advertise<sensor_msgs::PointCloud2>("/trig/points", 1);
  test::Latest<geometry_msgs::PoseArray> poses(nh_, "/trig/grasps");
  ASSERT_TRUE(connected(*node, pub)) << node->output();
  ASSERT_TRUE(poses.connected(30.0)) << node->output();
  const sensor_msgs::PointCloud2 cloud = sceneCloud();
  pub.publish(cloud);
  EXPECT_FALSE(poses.next(2.0)) << "planned without a trigger";
  ASSERT_TRUE(ros::service::waitForService("/trig/edgegrasp/plan_next", 10000));
  std_srvs::Trigger call;
  ASSERT_TRUE(ros::service::call("/trig/edgegrasp/plan_next", call));
  EXPECT_TRUE(call.response.success);
  EXPECT_NE(call.response.message.find("next frame"), std::string::npos);
  pub.publish(cloud);
  EXPECT_TRUE(poses.next(60.0)) << node->output();
  pub.publish(cloud);
  EXPECT_FALSE(poses.next(2.0)) << "one trigger planned two frames";
}

// ~open_gaps false is the programs' --no-open-gaps: the sample scene's DD pixels as
// edgegrasp_pcd counts them with it (fewer than with open gaps).
TEST_F(RosNode, OpenGapsOffIsThePcdProgramsNoOpenGaps)
{
  const std::string json = world_->dir() + "/pcd_no_open_gaps.json";
  run(kBin + "edgegrasp_pcd " + scene_ + " -o " + json + " --no-open-gaps >/dev/null");
  const nlohmann::json expected = readJson(json);
  const std::string json_on = world_->dir() + "/pcd_open_gaps.json";
  run(kBin + "edgegrasp_pcd " + scene_ + " -o " + json_on + " >/dev/null");
  ASSERT_LT(expected["stats"]["dd_pixels"].get<int>(),
            readJson(json_on)["stats"]["dd_pixels"].get<int>())
      << "the sample scene should have open gaps";

  auto node = startNode("gaps", {{"open_gaps", XmlRpc::XmlRpcValue(false)}});
  ros::Publisher pub = nh_.advertise<sensor_msgs::PointCloud2>("/gaps/points", 1);
  test::Latest<std_msgs::String> doc(nh_, "/gaps/grasps_json");
  ASSERT_TRUE(connected(*node, pub)) << node->output();
  ASSERT_TRUE(doc.connected(30.0));
  pub.publish(sceneCloud());
  const auto d = doc.take(60.0);
  ASSERT_TRUE(d) << "no document within 60 s\n" << node->output();
  const nlohmann::json got = nlohmann::json::parse(d->data);
  EXPECT_EQ(got["stats"]["dd_pixels"], expected["stats"]["dd_pixels"]);
  EXPECT_EQ(got["grasps"].size(), expected["grasps"].size());
  node->stop();
  EXPECT_EQ(node->exitCode(), 0) << node->output();
}

TEST_F(RosNode, BadOrUnknownParameterStopsTheNodeNamingIt)
{
  {
    auto node = startNode("bad1", {{"max_grasps", XmlRpc::XmlRpcValue("ten")}});
    ASSERT_TRUE(node->waitExit(30.0));
    EXPECT_EQ(node->exitCode(), 1);
    EXPECT_NE(node->output().find("/bad1/edgegrasp/max_grasps: expected an integer"),
              std::string::npos)
        << node->output();
  }
  {
    auto node = startNode("bad2", {{"max_grasp", XmlRpc::XmlRpcValue(3)}});
    ASSERT_TRUE(node->waitExit(30.0));
    EXPECT_EQ(node->exitCode(), 1);
    EXPECT_NE(node->output().find("max_grasp is unknown"), std::string::npos)
        << node->output();
  }
  {
    auto node =
        startNode("bad3", {{"gripper", XmlRpc::XmlRpcValue("no_such_gripper")}});
    ASSERT_TRUE(node->waitExit(30.0));
    EXPECT_EQ(node->exitCode(), 1);
    EXPECT_NE(node->output().find("robotiq_2f85"), std::string::npos) << node->output();
  }
}
