// The grasp simulator: its frames agree with the synthetic renderer, good grasps lift
// their objects, broken ones do not, runs are reproducible, and bad input gets one
// line.
#include "process_fixture.h"
#include "test_util.h"

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/io/shipped_profiles.h>
#include <edgegrasp/sim/report.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace {

using namespace edgegrasp;
using edgegrasp::test::app;

std::string
sampleFile(const std::string& rel)
{
  return edgegrasp::test::sourceDir() + "/samples/" + rel;
}

synth::Scene
oneObject(const synth::Primitive& p)
{
  synth::Scene s;
  s.camera_position = Eigen::Vector3d(0.0, -0.55, 0.75);
  s.look_at = Eigen::Vector3d(0.0, 0.0, 0.0);
  s.objects = {p};
  return s;
}

synth::Primitive
box(double sx, double sy, double sz, double yaw_deg)
{
  synth::Primitive p;
  p.type = synth::Primitive::Type::Box;
  p.size = Eigen::Vector3d(sx, sy, sz);
  p.center = Eigen::Vector3d(0, 0, 0.5 * sz);
  p.yaw_rad = yaw_deg * M_PI / 180.0;
  return p;
}

struct PlannedWorld {
  sim::WorldState state;
  synth::Rendering frame;
  PlanResult plan;
};

PlannedWorld
planOn(const synth::Scene& scene, const GripperProfile& gripper,
       const sim::PhysicsProfile& ph)
{
  PlannedWorld w;
  std::string error;
  w.state = sim::initialState(scene, ph);
  EXPECT_TRUE(sim::settle(w.state, ph, error)) << error;
  EXPECT_TRUE(sim::renderState(w.state, ph, w.frame, error)) << error;
  EXPECT_TRUE(GraspPlanner(PlannerParams{}, gripper)
                  .plan(w.frame.xyz, &scene.camera, w.plan, error))
      << error;
  return w;
}

sim::TrialResult
execute(const PlannedWorld& w, const sim::HandGoal& goal, const GripperProfile& gripper,
        const sim::PhysicsProfile& ph, int target = 2)
{
  sim::TrialResult r;
  std::string error;
  EXPECT_TRUE(sim::runTrial(w.state, target, goal, gripper, ph, r, error)) << error;
  return r;
}

GripperProfile
robotiq()
{
  return io::loadGripperProfile(sampleFile("grippers/robotiq_2f85.yaml"));
}

TEST(SimRender, RayCastFrameAgreesWithSyntheticRenderer)
{
  // Unsettled world at the scene's poses, no noise: mj_ray and the project's own ray
  // caster must see the same surfaces.
  synth::Scene scene = io::loadScene(sampleFile("scenes/table_mixed.yaml"));
  scene.noise.enabled = false;
  const sim::PhysicsProfile ph;
  const sim::WorldState st = sim::initialState(scene, ph);
  synth::Rendering a, b;
  std::string error;
  ASSERT_TRUE(sim::renderState(st, ph, a, error)) << error;
  ASSERT_TRUE(synth::render(scene, b, error)) << error;
  std::size_t both = 0, one = 0, far = 0, label_diff = 0;
  for (std::size_t i = 0; i < a.labels.size(); ++i) {
    const bool va = std::isfinite(a.xyz.z[i]), vb = std::isfinite(b.xyz.z[i]);
    if (va != vb) {
      ++one;
      continue;
    }
    if (!va)
      continue;
    ++both;
    const Eigen::Vector3d pa(a.xyz.x[i], a.xyz.y[i], a.xyz.z[i]);
    const Eigen::Vector3d pb(b.xyz.x[i], b.xyz.y[i], b.xyz.z[i]);
    far += (pa - pb).norm() > 0.001;
    label_diff += a.labels[i] != b.labels[i];
  }
  EXPECT_GT(both, 200000u);
  // Silhouette pixels may fall either way where a ray grazes an edge.
  EXPECT_LT(one, 50u);
  EXPECT_EQ(far, 0u);
  EXPECT_LT(label_diff, 50u);
}

TEST(SimRender, SettledObjectsRestOnTheTable)
{
  // A box dropped from 5 cm and a sphere placed 1 cm into the table come to rest on it.
  synth::Scene scene = oneObject(box(0.05, 0.08, 0.10, 10));
  scene.objects[0].center.z() += 0.05;
  synth::Primitive ball;
  ball.type = synth::Primitive::Type::Sphere;
  ball.size.x() = 0.03;
  ball.center = Eigen::Vector3d(0.2, 0.1, 0.02);
  scene.objects.push_back(ball);
  const sim::PhysicsProfile ph;
  sim::WorldState st = sim::initialState(scene, ph);
  std::string error;
  ASSERT_TRUE(sim::settle(st, ph, error)) << error;
  ASSERT_EQ(st.bodies.size(), 2u);
  EXPECT_NEAR(st.bodies[0].position.z(), 0.05, 0.002);
  EXPECT_NEAR(st.bodies[1].position.z(), 0.03, 0.002);
}

class SimBox : public ::testing::Test {
protected:
  void
  SetUp() override
  {
    gripper_ = robotiq();
    // 5 x 10 x 8 cm: the 5 cm faces fit the 8.5 cm jaws, the 10 cm ones do not.
    world_ = planOn(oneObject(box(0.05, 0.10, 0.08, 30)), gripper_, ph_);
    ASSERT_FALSE(world_.plan.grasps.empty()) << world_.plan.stats.reason();
    best_ = world_.plan.grasps[0];
    ASSERT_EQ(eval::judge(world_.frame.labels, world_.frame.xyz.width,
                          world_.frame.xyz.height, best_, gripper_)
                  .object[0],
              2);
  }
  sim::HandGoal
  goal(const Eigen::Vector3d& shift_cam, double turn_deg) const
  {
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(turn_deg * M_PI / 180.0, best_.approach).toRotationMatrix();
    return sim::handGoalFromGrasp(world_.state.view, best_.position + shift_cam,
                                  turn * best_.orientation.toRotationMatrix(),
                                  best_.pregrasp_opening_m,
                                  gripper_.pregrasp_backoff_m);
  }
  GripperProfile gripper_;
  sim::PhysicsProfile ph_;
  PlannedWorld world_;
  Grasp best_;
};

TEST_F(SimBox, RankOneGraspLiftsTheBox)
{
  const sim::TrialResult r =
      execute(world_, goal(Eigen::Vector3d::Zero(), 0), gripper_, ph_);
  EXPECT_TRUE(r.success) << sim::outcomeName(r.outcome);
  EXPECT_EQ(r.lifted_object, 2);
  EXPECT_GT(r.lift_m, ph_.success_height_m);
  // The jaws stop where the plan said the object is.
  EXPECT_NEAR(r.closed_width_m, best_.width_m, 0.006);
}

TEST_F(SimBox, SameGraspShiftedOffTheBoxFails)
{
  // 3 cm beyond the box along the edges: the jaws close on air beside it.
  const double half_along = 0.5 * 0.10 + 0.5 * gripper_.finger_width_m;
  const sim::TrialResult r =
      execute(world_, goal((half_along + 0.03) * best_.third, 0), gripper_, ph_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.lifted_object, 0);
  EXPECT_EQ(r.outcome, sim::Outcome::MissedClosing) << sim::outcomeName(r.outcome);
}

TEST_F(SimBox, SameGraspTurnedNinetyDegreesFails)
{
  // The jaws now meet the 10 cm faces, wider than the 8.5 cm opening.
  const sim::TrialResult r =
      execute(world_, goal(Eigen::Vector3d::Zero(), 90), gripper_, ph_);
  EXPECT_FALSE(r.success) << sim::outcomeName(r.outcome);
  EXPECT_EQ(r.lifted_object, 0);
}

// Nominal top-down grasps with the Baxter gripper (2–7 cm, 8 cm fingers).
sim::TrialResult
nominalTopDown(const synth::Primitive& p, double grasp_height)
{
  const GripperProfile g;
  const sim::PhysicsProfile ph;
  PlannedWorld w;
  w.state = sim::initialState(oneObject(p), ph);
  std::string error;
  EXPECT_TRUE(sim::settle(w.state, ph, error)) << error;
  sim::HandGoal goal;
  goal.position = Eigen::Vector3d(w.state.bodies[0].position.x(),
                                  w.state.bodies[0].position.y(), grasp_height);
  // Approach straight down, close along world x.
  goal.rotation.col(0) = Eigen::Vector3d(0, 1, 0);
  goal.rotation.col(1) = Eigen::Vector3d(1, 0, 0);
  goal.rotation.col(2) = Eigen::Vector3d(0, 0, -1);
  goal.pregrasp_opening_m = g.max_opening_m;
  goal.backoff_m = g.pregrasp_backoff_m;
  return execute(w, goal, g, ph);
}

TEST(SimNominal, CylinderAcrossItsDiameterIsLifted)
{
  synth::Primitive c;
  c.type = synth::Primitive::Type::Cylinder;
  c.size = Eigen::Vector3d(0.025, 0, 0.12);
  c.center = Eigen::Vector3d(0.05, 0.02, 0.06);
  const sim::TrialResult r = nominalTopDown(c, 0.12 - 0.02);
  EXPECT_TRUE(r.success) << sim::outcomeName(r.outcome);
  EXPECT_NEAR(r.closed_width_m, 0.05, 0.004);
}

TEST(SimNominal, SphereAtItsEquatorIsLifted)
{
  synth::Primitive s;
  s.type = synth::Primitive::Type::Sphere;
  s.size = Eigen::Vector3d(0.03, 0, 0);
  s.center = Eigen::Vector3d(-0.05, 0.0, 0.03);
  const sim::TrialResult r = nominalTopDown(s, 0.03);
  EXPECT_TRUE(r.success) << sim::outcomeName(r.outcome);
  EXPECT_NEAR(r.closed_width_m, 0.06, 0.004);
}

TEST(SimNominal, TooHeavyForTheGripIsDropped)
{
  // The same sphere at 3 kg: 2 pads x 0.5 x 20 N = 20 N of friction against 29 N.
  synth::Primitive s;
  s.type = synth::Primitive::Type::Sphere;
  s.size = Eigen::Vector3d(0.03, 0, 0);
  s.center = Eigen::Vector3d(-0.05, 0.0, 0.03);
  s.mass_kg = 3.0;
  const sim::TrialResult r = nominalTopDown(s, 0.03);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.outcome == sim::Outcome::DroppedLift ||
              r.outcome == sim::Outcome::DroppedHold)
      << sim::outcomeName(r.outcome);
}

// Three-finger hands, planned and executed: each finger its own slide (independent) or
// all coupled (linked), every pad must touch the lifted object.
sim::TrialResult
plannedThreeFinger(const synth::Scene& scene, const char* hand, double turn_deg,
                   Grasp& best)
{
  const GripperProfile g = io::gripperByNameOrPath(hand);
  const sim::PhysicsProfile ph;
  const PlannedWorld w = planOn(scene, g, ph);
  EXPECT_FALSE(w.plan.grasps.empty()) << hand << ": " << w.plan.stats.reason();
  if (w.plan.grasps.empty())
    return {};
  best = w.plan.grasps[0];
  EXPECT_EQ(best.fingers.size(), 3u);
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(turn_deg * M_PI / 180, best.approach).toRotationMatrix();
  const sim::HandGoal goal = sim::handGoalFromGrasp(
      w.state.view, best.position, turn * best.orientation.toRotationMatrix(),
      best.pregrasp_opening_m, g.pregrasp_backoff_m);
  return execute(w, goal, g, ph);
}

TEST(SimThreeFinger, CentricJawsLiftAnUprightCylinderFromAbove)
{
  // Measured: at 3.5 cm radius all three linked jaws touch and lift it. At 2.5 and 3 cm
  // the planned hand axis lies 0.4 mm off the cylinder's and one jaw stops 0.1 mm short
  // of the part (the simulator's jaw coupling is stiff but not rigid and does not push
  // the part onto the axis): those trials end as missed closings (README).
  synth::Primitive c;
  c.type = synth::Primitive::Type::Cylinder;
  c.size = Eigen::Vector3d(0.035, 0, 0.10);
  c.center = Eigen::Vector3d(0, 0, 0.05);
  synth::Scene s = oneObject(c);
  s.camera_position = Eigen::Vector3d(0.0, -0.05, 0.75);
  Grasp best;
  const sim::TrialResult r = plannedThreeFinger(s, "three_jaw_centric", 0, best);
  EXPECT_TRUE(r.success) << sim::outcomeName(r.outcome);
  EXPECT_EQ(r.lifted_object, 2);
  // The jaws close on the rim: twice the radius, give or take the pads' contact.
  EXPECT_NEAR(r.closed_width_m, 0.07, 0.004);
}

TEST(SimThreeFinger, OpposedFingersLiftABoxAndMissItTurnedAside)
{
  Grasp best;
  const synth::Scene s = oneObject(box(0.05, 0.09, 0.10, 20));
  const sim::TrialResult r = plannedThreeFinger(s, "three_finger_opposed", 0, best);
  EXPECT_TRUE(r.success) << sim::outcomeName(r.outcome);
  EXPECT_EQ(r.lifted_object, 2);
  // Turned 90° about the approach, thumb and fingers meet faces 9–10 cm apart, beyond
  // the 9 cm the strokes reach: nothing is lifted.
  const sim::TrialResult turned =
      plannedThreeFinger(s, "three_finger_opposed", 90, best);
  EXPECT_FALSE(turned.success) << sim::outcomeName(turned.outcome);
  EXPECT_EQ(turned.lifted_object, 0);
}

TEST(SimExperiment, ShortRunIsReproducibleWhateverTheThreadCount)
{
  std::vector<sim::SceneInput> scenes;
  for (const char* name : {"box_oblique", "table_mixed"}) {
    sim::SceneInput in;
    in.name = name;
    in.kind = sim::sceneKindFromName(name);
    in.scene = io::loadScene(sampleFile(std::string("scenes/") + name + ".yaml"));
    scenes.push_back(in);
  }
  sim::ExperimentOptions opt;
  opt.poses = 1;
  opt.top_k = 1;
  opt.perturbations = 2;
  // One worker, then two: results are filled by index, so they must not differ.
  std::vector<std::string> runs[2];
  for (int k = 0; k < 2; ++k) {
    std::vector<std::string>& lines = runs[k];
    opt.threads = k + 1;
    sim::ExperimentResult r;
    std::string error;
    ASSERT_TRUE(sim::runExperiment(scenes, robotiq(), sim::PhysicsProfile{},
                                   PlannerParams{}, opt, r, error))
        << error;
    ASSERT_GT(r.trials.size(), 10u);
    for (const auto& t : r.trials) {
      nlohmann::json j = sim::trialToJson(t);
      j.erase("wall_s");
      lines.push_back(j.dump());
    }
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(SimReport, WilsonIntervalMatchesHandComputedValues)
{
  // 9 of 10: 59.6 % – 98.2 %; 0 of 5: 0 – 43.4 %.
  auto a = sim::wilson95(9, 10);
  EXPECT_NEAR(a.first, 0.596, 0.001);
  EXPECT_NEAR(a.second, 0.982, 0.001);
  auto b = sim::wilson95(0, 5);
  EXPECT_NEAR(b.first, 0.0, 1e-9);
  EXPECT_NEAR(b.second, 0.434, 0.001);
}

class SimCli : public edgegrasp::test::ProcessTest {
protected:
  std::string
  write(const std::string& name, const std::string& text)
  {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  void
  expectOneLineError(int rc, const std::string& needle)
  {
    EXPECT_NE(rc, 0);
    EXPECT_TRUE(out_.empty()) << out_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_NE(err_.find(needle), std::string::npos) << err_;
    EXPECT_FALSE(std::filesystem::exists(path("out/summary.json")));
  }
  const std::string scene_head_ = "camera: {preset: kinect_v1}\n"
                                  "camera_pose: {position: [0, -0.55, 0.75], "
                                  "look_at: [0, 0, 0]}\nobjects:\n";
};

TEST_F(SimCli, RunsTheShippedSceneAndWritesTheReport)
{
  const int rc =
      run(app("edgegrasp_sim") + " " + sampleFile("scenes/box_oblique.yaml") + " -o " +
          path("out") + " --gripper " + sampleFile("grippers/robotiq_2f85.yaml") +
          " --physics " + sampleFile("physics/default.yaml") + " --poses 1 --top 2 " +
          "--perturbations 2");
  ASSERT_EQ(rc, 0) << err_;
  for (const char* f :
       {"trials.jsonl", "summary.json", "report.md", "success_vs_score.png",
        "overlays/box_oblique_single_object1_pose0.png"})
    EXPECT_TRUE(std::filesystem::exists(path(std::string("out/") + f))) << f;
  const nlohmann::json s =
      nlohmann::json::parse(edgegrasp::test::slurp(path("out/summary.json")));
  EXPECT_EQ(s["schema"], "edgegrasp.sim_summary/1");
  EXPECT_GE(s["single"]["rank1"]["trials"].get<int>(), 1);
  std::ifstream lines(path("out/trials.jsonl"));
  std::size_t n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const nlohmann::json t = nlohmann::json::parse(line);
    for (const char* key : {"scene", "object", "kind", "rank", "score", "perturbation",
                            "outcome", "failure_class", "planned_width_m",
                            "closed_width_m", "simulated_s", "wall_s"})
      EXPECT_TRUE(t.contains(key)) << key;
  }
  EXPECT_EQ(n, s["timing"]["trials"].get<std::size_t>());
  EXPECT_NE(out_.find("report in"), std::string::npos);
}

TEST_F(SimCli, SavedFramesAreScoredByTheEvaluator)
{
  ASSERT_EQ(run(app("edgegrasp_sim") + " " + sampleFile("scenes/box_oblique.yaml") +
                " -o " + path("out") + " --modes single --poses 1 --top 1 --frames " +
                "--no-overlays --gripper " + sampleFile("grippers/robotiq_2f85.yaml")),
            0)
      << err_;
  const std::string frame = path("out/frames/box_oblique_single_object1_pose0.pcd");
  ASSERT_TRUE(std::filesystem::exists(frame));
  ASSERT_EQ(
      run(app("edgegrasp_eval") + " " + path("out/frames") + " -o " + path("eval")), 0)
      << err_;
  const nlohmann::json r =
      nlohmann::json::parse(edgegrasp::test::slurp(path("eval/report.json")));
  // The labelled box, scored like any labelled frame.
  ASSERT_EQ(r.at("scenes").size(), 1u);
  EXPECT_EQ(r.at("scenes")[0].at("objects").get<int>(), 1);
  EXPECT_EQ(r.at("scenes")[0].at("objects_detected").get<int>(), 1);
}

TEST_F(SimCli, UnknownObjectKindIsOneLine)
{
  const std::string f =
      write("cone.yaml", scene_head_ + "  - {type: cone, center: [0, 0, 0.05]}\n");
  expectOneLineError(run(app("edgegrasp_sim") + " " + f + " -o " + path("out")),
                     "expected box, cylinder or sphere, got 'cone'");
}

TEST_F(SimCli, MissingKeyIsOneLine)
{
  const std::string f =
      write("nopose.yaml", "camera: {preset: kinect_v1}\nobjects: []\n");
  expectOneLineError(run(app("edgegrasp_sim") + " " + f + " -o " + path("out")),
                     "camera_pose");
}

TEST_F(SimCli, NegativeMassIsOneLine)
{
  const std::string f = write(
      "mass.yaml",
      scene_head_ +
          "  - {type: sphere, center: [0, 0, 0.03], radius: 0.03, mass_kg: -1}\n");
  expectOneLineError(run(app("edgegrasp_sim") + " " + f + " -o " + path("out")),
                     "mass_kg");
}

TEST_F(SimCli, GripperTheSimulatorCannotBuildIsOneLine)
{
  const std::string g = write("thin.yaml", "name: thin\nfinger_thickness_m: 0.001\n");
  expectOneLineError(run(app("edgegrasp_sim") + " " +
                         sampleFile("scenes/box_top.yaml") + " -o " + path("out") +
                         " --gripper " + g),
                     "2 mm minimum");
}

TEST_F(SimCli, BadPhysicsProfileIsOneLine)
{
  const std::string p = write("phys.yaml", "name: p\nintegrator: implicitfast\n");
  expectOneLineError(run(app("edgegrasp_sim") + " " +
                         sampleFile("scenes/box_top.yaml") + " -o " + path("out") +
                         " --physics " + p),
                     "integrator");
}

TEST_F(SimCli, UnwritableOutputFolderIsOneLine)
{
  const std::string file = write("plain_file", "x");
  expectOneLineError(run(app("edgegrasp_sim") + " " +
                         sampleFile("scenes/box_top.yaml") + " -o " + file + "/report"),
                     "cannot create the output folder");
}

} // namespace
