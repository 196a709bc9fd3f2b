// Robot-facing poses (robot.h): the tool centre point, pre-grasp and lift poses, the
// camera-to-base transform of the extrinsics file, the workspace box, and the JSON and
// edgegrasp_pcd --extrinsics that carry them.
#include "process_fixture.h"
#include "test_util.h"

#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/robot.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace edgegrasp;
using nlohmann::json;

namespace {

// A camera 0.8 m above the base origin's (0.5, 0) looking straight down, image x along
// the base's −y and image y along its −x: columns of the camera-to-base rotation.
Eigen::Matrix3d
downwardCamera()
{
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(-1, 0, 0);
  r.col(2) = Eigen::Vector3d(0, 0, -1);
  return r;
}

const char* kDownwardYaml =
    "parent_frame: base_link\n"
    "child_frame: kinect_depth_optical_frame\n"
    "translation_m: [0.5, 0.0, 0.8]\n"
    // downwardCamera() as x, y, z, w: 180° about (1, -1, 0)/√2
    "rotation_xyzw: [0.7071067811865476, -0.7071067811865476, 0, 0]\n";

// A grasp 0.7 m in front of the camera, approaching along the view, closing along x.
Grasp
knownGrasp()
{
  Grasp g;
  g.position = Eigen::Vector3d(0.1, 0.05, 0.7);
  g.approach = Eigen::Vector3d(0, 0, 1);
  g.closing = Eigen::Vector3d(1, 0, 0);
  g.third = g.closing.cross(g.approach);
  Eigen::Matrix3d m;
  m.col(0) = g.third;
  m.col(1) = g.closing;
  m.col(2) = g.approach;
  g.orientation = Eigen::Quaterniond(m);
  g.insertion_m = 0.012;
  g.width_m = 0.04;
  g.pregrasp_opening_m = 0.07;
  g.contacts[0].point = Eigen::Vector3d(0.08, 0.05, 0.7);
  g.contacts[1].point = Eigen::Vector3d(0.12, 0.05, 0.7);
  return g;
}

void
expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const char* what)
{
  EXPECT_LT((a - b).norm(), 1e-9)
      << what << ": " << a.transpose() << " vs " << b.transpose();
}

} // namespace

TEST(Robot, TcpPregraspAndLiftFollowTheProfile)
{
  GripperProfile gripper;
  gripper.tcp_from_tip_m = 0.004;
  gripper.pregrasp_backoff_m = 0.1;
  gripper.lift_m = 0.15;
  const Grasp g = knownGrasp();
  const Eigen::Vector3d up(0, -1, 0);
  const RobotPoses p = robotPoses(g, gripper, up);
  // The tips reach 12 mm past the contacts; the TCP sits 4 mm behind them.
  expectNear(p.grasp.position, Eigen::Vector3d(0.1, 0.05, 0.708), "grasp TCP");
  expectNear(p.pregrasp.position, Eigen::Vector3d(0.1, 0.05, 0.608), "pre-grasp TCP");
  expectNear(p.lift.position, Eigen::Vector3d(0.1, -0.1, 0.708), "lift TCP");
  EXPECT_LT(p.grasp.orientation.angularDistance(g.orientation), 1e-12);
  EXPECT_LT(p.lift.orientation.angularDistance(g.orientation), 1e-12);

  // A robot whose TCP x axis is the approach: −90° about the grasp frame's y axis puts
  // x on the approach (z) and keeps y on the closing direction.
  gripper.tcp_rotation_xyzw = {0.0, -std::sqrt(0.5), 0.0, std::sqrt(0.5)};
  const RobotPoses turned = robotPoses(g, gripper, up);
  expectNear(turned.grasp.orientation * Eigen::Vector3d::UnitX(), g.approach,
             "turned TCP x");
  expectNear(turned.grasp.orientation * Eigen::Vector3d::UnitY(), g.closing,
             "turned TCP y");
}

TEST(Robot, LiftGoesUpInTheBaseElseAwayFromTheTableElseBack)
{
  const Grasp g = knownGrasp();
  SupportInfo none;
  expectNear(liftDirection(g, none, nullptr), -g.approach, "no support");
  SupportInfo table;
  table.found = true;
  table.normal = Eigen::Vector3d(0, -0.6, -0.8);
  expectNear(liftDirection(g, table, nullptr), table.normal, "support normal");
  const Extrinsics x = io::parseExtrinsics("cam.yaml", kDownwardYaml);
  // Base +z seen from a downward camera is its −z.
  expectNear(liftDirection(g, table, &x), Eigen::Vector3d(0, 0, -1), "base up");
}

TEST(Robot, KnownCameraPoseMapsAKnownGraspToTheExpectedBasePose)
{
  const Extrinsics x = io::parseExtrinsics("cam.yaml", kDownwardYaml);
  EXPECT_EQ(x.parent_frame, "base_link");
  EXPECT_EQ(x.child_frame, "kinect_depth_optical_frame");
  EXPECT_LT((x.rotation.toRotationMatrix() - downwardCamera()).norm(), 1e-12);
  GripperProfile gripper;
  gripper.tcp_from_tip_m = 0.004;
  const Grasp g = knownGrasp();
  PlanResult r;
  r.grasps = {g};
  const json j = io::planToJson(r, gripper, "in.pcd", 0, &x);
  const json& base = j.at("grasps")[0].at("robot").at("base");
  EXPECT_EQ(base.at("frame"), "base_link");
  // By hand: R·p + t with p = (0.1, 0.05, 0.708).
  const auto vec = [](const json& a) {
    return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  };
  expectNear(vec(base.at("grasp").at("position")), Eigen::Vector3d(0.45, -0.1, 0.092),
             "base grasp TCP");
  expectNear(vec(base.at("pregrasp").at("position")),
             Eigen::Vector3d(0.45, -0.1, 0.092 + gripper.pregrasp_backoff_m),
             "base pre-grasp TCP: straight above");
  expectNear(vec(base.at("lift").at("position")),
             Eigen::Vector3d(0.45, -0.1, 0.092 + gripper.lift_m), "base lift TCP");
  expectNear(vec(base.at("approach")), Eigen::Vector3d(0, 0, -1), "approach: down");
  expectNear(vec(base.at("closing")), Eigen::Vector3d(0, -1, 0), "closing");
  expectNear(vec(base.at("contacts")[0]), Eigen::Vector3d(0.45, -0.08, 0.1),
             "contact 0");
  const json& q = base.at("grasp").at("orientation_xyzw");
  const Eigen::Quaterniond bq(q[3].get<double>(), q[0].get<double>(),
                              q[1].get<double>(), q[2].get<double>());
  expectNear(bq * Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, -1), "TCP z in base");
  expectNear(bq * Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, -1, 0), "TCP y in base");
  // The document names the transform and the whole gripper profile.
  EXPECT_EQ(j.at("extrinsics").at("translation_m")[2], 0.8);
  EXPECT_EQ(j.at("gripper").at("tcp_from_tip_m"), 0.004);
  EXPECT_EQ(j.at("gripper").at("finger_length_m"), gripper.finger_length_m);
  EXPECT_EQ(j.at("gripper").at("lift_m"), gripper.lift_m);
  // Without extrinsics: camera-frame poses only.
  const json c = io::planToJson(r, gripper, "in.pcd", 0);
  EXPECT_TRUE(c.at("extrinsics").is_null());
  EXPECT_TRUE(c.at("grasps")[0].at("robot").at("base").is_null());
  expectNear(vec(c.at("grasps")[0].at("robot").at("camera").at("grasp").at("position")),
             Eigen::Vector3d(0.1, 0.05, 0.708), "camera grasp TCP");
}

TEST(Robot, ExtrinsicsFileIsStrict)
{
  const auto refuse = [](const std::string& text, const std::string& what) {
    try {
      io::parseExtrinsics("cell.yaml", text);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cell.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string t = "translation_m: [0.5, 0, 0.8]\n";
  refuse(t + "rotation_xyzw: [0, 0, 0, 2]\n", "rotation_xyzw");
  refuse(t + "rotation_xyzw: [0, 0, 1]\n", "rotation_xyzw");
  refuse("rotation_xyzw: [0, 0, 0, 1]\n", "translation_m");
  refuse(t + "rotation_xyzw: [0, 0, 0, 1]\nrotation_rpy: [0, 0, 0]\n", "rotation_rpy");
  refuse(
      t + "rotation_xyzw: [0, 0, 0, 1]\nworkspace: {min: [0, 0, 0], max: [1, 1, 0]}\n",
      "workspace");
  refuse(t + "rotation_xyzw: [0, 0, 0, 1]\nworkspace: {min: [0, 0, 0]}\n", "max");
  refuse("translation_m: [500, 0, 0]\nrotation_xyzw: [0, 0, 0, 1]\n", "translation_m");
  // A quaternion off by rounding is normalized.
  const Extrinsics x = io::parseExtrinsics(
      "cell.yaml", t + "rotation_xyzw: [0, 0, 0.7071, 0.7071]\n"
                       "workspace: {min: [0.2, -0.4, -0.05], max: [0.9, 0.4, 0.5]}\n");
  EXPECT_NEAR(x.rotation.norm(), 1.0, 1e-15);
  EXPECT_TRUE(x.has_workspace);
  EXPECT_EQ(x.parent_frame, "base_link");
}

TEST(Robot, GripperTcpKeysAreRead)
{
  const GripperProfile g = io::parseGripperProfile(
      "g.yaml", "name: g\ntcp_from_tip_m: 0.01\nlift_m: 0.2\n"
                "tcp_rotation_xyzw: [0, -0.7071068, 0, 0.7071068]\n");
  EXPECT_EQ(g.tcp_from_tip_m, 0.01);
  EXPECT_EQ(g.lift_m, 0.2);
  EXPECT_NEAR(g.tcp_rotation_xyzw[1], -std::sqrt(0.5), 1e-7);
  EXPECT_THROW(
      io::parseGripperProfile("g.yaml", "name: g\ntcp_rotation_xyzw: [0, 0, 0, 3]\n"),
      io::InputError);
  EXPECT_THROW(io::parseGripperProfile("g.yaml", "name: g\nlift_m: 2\n"),
               io::InputError);
}

// The workspace box drops grasps outside it (base frame); one that holds the scene
// keeps every grasp.
TEST(Robot, WorkspaceBoxFiltersGraspsInTheBaseFrame)
{
  synth::Scene s = test::boxScene(false, 0.05, 20.0);
  synth::Rendering rend;
  std::string error;
  ASSERT_TRUE(synth::render(s, rend, error)) << error;
  const CameraIntrinsics k = s.camera;
  PlannerParams p;
  PlanResult all, kept, none;
  ASSERT_TRUE(GraspPlanner(p, GripperProfile{}).plan(rend.xyz, &k, all, error))
      << error;
  ASSERT_FALSE(all.grasps.empty());
  Extrinsics x = io::parseExtrinsics("cam.yaml", kDownwardYaml);
  x.has_workspace = true;
  x.workspace_min = Eigen::Vector3d(-10, -10, -10);
  x.workspace_max = Eigen::Vector3d(10, 10, 10);
  p.scene.robot = x;
  ASSERT_TRUE(GraspPlanner(p, GripperProfile{}).plan(rend.xyz, &k, kept, error))
      << error;
  EXPECT_EQ(kept.grasps.size(), all.grasps.size());
  // A box beside the scene: nothing is in it, and the reason says so.
  x.workspace_min = Eigen::Vector3d(5, 5, 5);
  x.workspace_max = Eigen::Vector3d(6, 6, 6);
  p.scene.robot = x;
  ASSERT_TRUE(GraspPlanner(p, GripperProfile{}).plan(rend.xyz, &k, none, error))
      << error;
  EXPECT_TRUE(none.grasps.empty());
  EXPECT_EQ(none.stats.reason(), "every candidate lies outside the workspace");
}

class RobotApp : public test::ProcessTest {};

TEST_F(RobotApp, PcdWritesBasePosesAndRefusesABadExtrinsicsFile)
{
  const std::string pcd = sample();
  std::ofstream(path("cam.yaml")) << kDownwardYaml;
  ASSERT_EQ(run(test::app("edgegrasp_pcd") + " " + pcd + " -o " + path("g.json") +
                " --extrinsics " + path("cam.yaml")),
            0)
      << err_;
  const json j = json::parse(test::slurp(path("g.json")));
  ASSERT_FALSE(j.at("grasps").empty());
  const json& g = j.at("grasps")[0];
  // Base = R·camera + t, for the TCP the camera block holds.
  const json& c = g.at("robot").at("camera").at("grasp").at("position");
  const Eigen::Vector3d cam(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  const Eigen::Vector3d expect = downwardCamera() * cam + Eigen::Vector3d(0.5, 0, 0.8);
  const json& b = g.at("robot").at("base").at("grasp").at("position");
  EXPECT_LT(
      (Eigen::Vector3d(b[0].get<double>(), b[1].get<double>(), b[2].get<double>()) -
       expect)
          .norm(),
      1e-9);
  std::ofstream(path("bad.yaml"))
      << "translation_m: [0.5, 0, 0.8]\nrotation_xyzw: [1, 1, 0, 0]\n";
  EXPECT_EQ(run(test::app("edgegrasp_pcd") + " " + pcd + " -o " + path("h.json") +
                " --extrinsics " + path("bad.yaml")),
            1);
  expectOneLineError(path("bad.yaml") +
                     ": line 2, key 'rotation_xyzw': expected a unit quaternion");
  EXPECT_FALSE(std::filesystem::exists(path("h.json")));
}
