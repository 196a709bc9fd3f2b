// Three-finger hands: the force-focus and force-closure tests on analytic contacts, the
// planner on synthetic cylinders and spheres (contacts on the true surface), its
// output, determinism, and every bad three-finger profile value.
#include "test_util.h"

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/shipped_profiles.h>
#include <edgegrasp/planner_stages.h>
#include <edgegrasp/robot.h>
#include <edgegrasp/synth/benchmark_set.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

using namespace edgegrasp;

namespace {

using P3 = std::array<Eigen::Vector2d, 3>;

constexpr double kPhi = 30.96; // atan(0.6), the shipped hands' cone (deg)

// Contacts on a circle of radius r at the given angles (deg), normals toward its centre
// turned by `tilt` (deg).
void
onCircle(double r, const std::array<double, 3>& deg, P3& p, P3& n,
         const std::array<double, 3>& tilt = {0, 0, 0})
{
  for (int k = 0; k < 3; ++k) {
    const double a = deg[k] * M_PI / 180.0;
    p[k] = r * Eigen::Vector2d(std::cos(a), std::sin(a));
    const double t = a + M_PI + tilt[k] * M_PI / 180.0;
    n[k] = Eigen::Vector2d(std::cos(t), std::sin(t));
  }
}

GripperProfile
shipped(const std::string& name)
{
  return io::gripperByNameOrPath(name);
}

// The world position of a camera-frame point of `scene`.
Eigen::Vector3d
world(const synth::Scene& scene, const Eigen::Vector3d& pc)
{
  return synth::cameraRotation(scene) * pc + scene.camera_position;
}

synth::Scene
uprightCylinderFromAbove(double radius)
{
  synth::Scene s;
  s.camera_position = Eigen::Vector3d(0.0, -0.02, 0.75);
  s.look_at = Eigen::Vector3d::Zero();
  synth::Primitive c;
  c.type = synth::Primitive::Type::Cylinder;
  c.size = Eigen::Vector3d(radius, 0, 0.10);
  c.center = Eigen::Vector3d(0, 0, 0.05);
  s.objects.push_back(c);
  return s;
}

} // namespace

TEST(ForceFocus, ThreeContactsAt120DegreesFocusOnTheCentre)
{
  P3 p, n;
  onCircle(0.03, {90, 210, 330}, p, n);
  Eigen::Vector2d f;
  double margin = 0;
  ASSERT_TRUE(stages::forceFocus(p, n, kPhi, f, margin));
  EXPECT_LT(f.norm(), 1e-4);
  // Every contact's line to the centre is its normal: the whole cone is margin.
  EXPECT_GT(margin, kPhi - 0.1);
  double closure = 0;
  ASSERT_TRUE(stages::forceClosure(p, n, kPhi, closure));
  EXPECT_GT(closure, 0.0);
}

TEST(ForceFocus, NormalsThatDoNotPositivelySpanThePlaneAreRejected)
{
  // Three contacts whose normals all point up (+y) within 20°: no combination of their
  // forces pushes down.
  P3 p = {Eigen::Vector2d(-0.03, 0), Eigen::Vector2d(0.0, -0.01),
          Eigen::Vector2d(0.03, 0)};
  P3 n;
  for (int k = 0; k < 3; ++k) {
    const double a = (90.0 + (k - 1) * 20.0) * M_PI / 180.0;
    n[k] = Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  Eigen::Vector2d f;
  double m = 0;
  EXPECT_FALSE(stages::forceFocus(p, n, kPhi, f, m));
  EXPECT_FALSE(stages::forceClosure(p, n, kPhi, m));
}

TEST(ForceFocus, OneConePointingAwayFailsTheAngleTest)
{
  P3 p, n;
  onCircle(0.03, {90, 210, 330}, p, n);
  n[2] = -n[2]; // outward: that finger would pull
  Eigen::Vector2d f;
  double m = 0;
  EXPECT_FALSE(stages::forceFocus(p, n, kPhi, f, m));
  EXPECT_FALSE(stages::forceClosure(p, n, kPhi, m));
  // From a corner of this triangle its inside spans ±30° about the line to the centre:
  // a normal turned 70° (cone 39°–101° off that line) sees none of it, no focus point;
  // turned 20° it still does.
  onCircle(0.03, {90, 210, 330}, p, n, {0, 0, 70});
  EXPECT_FALSE(stages::forceFocus(p, n, kPhi, f, m));
  onCircle(0.03, {90, 210, 330}, p, n, {0, 0, 20});
  EXPECT_TRUE(stages::forceFocus(p, n, kPhi, f, m));
  EXPECT_LT(m, kPhi - 5.0); // the turned contact used part of its cone
}

TEST(ForceFocus, FrictionlessLikeConesLoseTheFocusButFrictionKeepsIt)
{
  // Two contacts side by side on one face (normals -y) against a thumb (normal +y):
  // narrow part (2 cm), fingers 3 cm apart. Their cones meet 2.5 cm deep — outside
  // the part — so there is no focus point, yet the contacts are in force closure (the
  // exact test: torque from the two normal forces, sideways force from friction).
  const P3 p = {Eigen::Vector2d(0, 0), Eigen::Vector2d(-0.015, 0.02),
                Eigen::Vector2d(0.015, 0.02)};
  const P3 n = {Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1), Eigen::Vector2d(0, -1)};
  Eigen::Vector2d f;
  double m = 0;
  EXPECT_FALSE(stages::forceFocus(p, n, kPhi, f, m));
  EXPECT_TRUE(stages::forceClosure(p, n, kPhi, m));
  EXPECT_GT(m, 0.0);
  // Any friction at all closes it (1° cones), not three contacts on one side.
  EXPECT_TRUE(stages::forceClosure(p, n, 1.0, m));
  const P3 same_side = {Eigen::Vector2d(0, 0.02), Eigen::Vector2d(-0.015, 0.02),
                        Eigen::Vector2d(0.015, 0.021)};
  EXPECT_FALSE(stages::forceClosure(same_side, n, kPhi, m));
}

TEST(ThreeFinger, CylinderFromAboveGetsATripleWithItsFocusInsideTheSection)
{
  for (const char* name : {"three_jaw_centric", "three_finger_opposed"}) {
    const GripperProfile hand = shipped(name);
    const double radius = 0.03;
    const synth::Scene scene = uprightCylinderFromAbove(radius);
    synth::Rendering r;
    std::string error;
    ASSERT_TRUE(synth::render(scene, r, error)) << error;
    const GraspPlanner planner(PlannerParams{}, hand);
    PlanResult res;
    ASSERT_TRUE(planner.plan(r.xyz, &scene.camera, res, error)) << error;
    ASSERT_FALSE(res.grasps.empty()) << name << ": " << res.stats.reason();
    EXPECT_TRUE(res.stats.triples);
    const eval::SceneScore score =
        eval::scoreScene(r.labels, r.xyz.width, r.xyz.height, res.grasps, hand);
    for (std::size_t k = 0; k < res.grasps.size(); ++k) {
      const Grasp& g = res.grasps[k];
      SCOPED_TRACE(std::string(name) + " grasp " + std::to_string(k + 1));
      ASSERT_EQ(g.contacts.size(), 3u);
      ASSERT_EQ(g.fingers.size(), 3u);
      EXPECT_TRUE(score.verdicts[k].valid) << score.verdicts[k].why;
      for (int f = 0; f < 3; ++f) {
        // A clean render: each contact is a point the camera saw (the pad's stroke
        // goes a pixel further, to the silhouette).
        const Eigen::Vector3d w = world(scene, g.contacts[f].point);
        EXPECT_LT(synth::surfaceDistance(scene.objects[0], w), 0.0005);
        EXPECT_GE(g.fingers[f].stroke_m, hand.three.min_stroke_m);
        EXPECT_LE(g.fingers[f].stroke_m, hand.three.max_stroke_m);
        EXPECT_NEAR(g.fingers[f].closing.norm(), 1.0, 1e-9);
        EXPECT_NEAR(g.fingers[f].closing.dot(g.approach), 0.0, 1e-9);
        EXPECT_GE(g.fingers[f].pregrasp_stroke_m,
                  g.fingers[f].stroke_m + hand.clearance_m - 1e-9);
      }
      // Finger 0 closes along the grasp's closing axis; the frame is right-handed.
      EXPECT_GT(g.fingers[0].closing.dot(g.closing), 1 - 1e-9);
      EXPECT_NEAR(g.third.dot(g.closing.cross(g.approach)), 1.0, 1e-9);
      // From above, the approach runs down the cylinder's axis.
      EXPECT_GT(-(synth::cameraRotation(scene) * g.approach).z(), 0.95);
      if (hand.three.linked) {
        EXPECT_NEAR(g.fingers[1].stroke_m, g.fingers[0].stroke_m, 1e-9);
        EXPECT_NEAR(g.fingers[2].stroke_m, g.fingers[0].stroke_m, 1e-9);
      }
      if (g.has_focus) {
        const Eigen::Vector3d fw = world(scene, g.focus);
        EXPECT_LT(fw.head<2>().norm(), radius) << "focus outside the section";
      }
    }
    // Three radial jaws on a round rim: the best one has its focus on the axis.
    if (hand.three.kind == ThreeFingerLayout::Kind::Centric) {
      ASSERT_TRUE(res.grasps[0].has_focus);
      EXPECT_LT(world(scene, res.grasps[0].focus).head<2>().norm(), 0.4 * radius);
      EXPECT_LT(world(scene, res.grasps[0].position).head<2>().norm(), 0.005);
    }
  }
}

TEST(ThreeFinger, SpheresUpToTheFullReachGetATripleAcrossTheLimbSeenAtAnAngle)
{
  // A sphere on the table, seen 35° off the vertical from 0.7 m as in the benchmark
  // scenes. The approach plane passes through the limb the fingers touch (not the cap
  // inside it: its least-squares plane tilted 81° off the view ray), the two fingers
  // side by side share one short arc, and a sphere near the full reach gets strokes
  // balanced between the thumb and the fingers.
  const GripperProfile hand = shipped("three_finger_opposed");
  const GraspPlanner planner(PlannerParams{}, hand);
  // Without the balancing, 4.25, 4.35 and 4.4 cm got no triple ("no triple fits the
  // fingers' strokes"); before the plane came from the regions alone and a shared edge
  // needed only one overlap, 2.2 cm got none.
  for (const double radius : {0.022, 0.030, 0.034, 0.0425, 0.044}) {
    SCOPED_TRACE("radius " + std::to_string(radius));
    synth::Scene scene;
    scene.camera_position = Eigen::Vector3d(0.0, -0.40, 0.57);
    scene.look_at = Eigen::Vector3d(0, 0, radius);
    synth::Primitive b;
    b.type = synth::Primitive::Type::Sphere;
    b.size = Eigen::Vector3d(radius, 0, 0);
    b.center = Eigen::Vector3d(0, 0, radius);
    scene.objects.push_back(b);
    synth::Rendering r;
    std::string error;
    ASSERT_TRUE(synth::render(scene, r, error)) << error;
    PlanResult res;
    ASSERT_TRUE(planner.plan(r.xyz, &scene.camera, res, error)) << error;
    ASSERT_FALSE(res.grasps.empty()) << res.stats.reason();
    const eval::SceneScore score =
        eval::scoreScene(r.labels, r.xyz.width, r.xyz.height, res.grasps, hand);
    const Eigen::Vector3d centre =
        synth::cameraRotation(scene).transpose() * (b.center - scene.camera_position);
    for (std::size_t k = 0; k < res.grasps.size(); ++k) {
      const Grasp& g = res.grasps[k];
      SCOPED_TRACE("grasp " + std::to_string(k + 1));
      EXPECT_TRUE(score.verdicts[k].valid) << score.verdicts[k].why;
      for (int f = 0; f < 3; ++f) {
        EXPECT_LT(synth::surfaceDistance(b, world(scene, g.contacts[f].point)), 0.0005);
        EXPECT_GE(g.fingers[f].stroke_m, hand.three.min_stroke_m);
        EXPECT_LE(g.fingers[f].stroke_m, hand.three.max_stroke_m);
      }
      // Across the limb: the best within 10° of the line of sight through the centre,
      // every one within 35° (a plane through three arcs of one circle).
      const double deg =
          std::acos(std::clamp(g.approach.dot(centre.normalized()), -1.0, 1.0)) *
          180.0 / M_PI;
      EXPECT_LT(deg, k == 0 ? 10.0 : 35.0);
    }
  }
}

TEST(ThreeFinger, PlanningIsDeterministicAndTheDocumentHasThreeContacts)
{
  const GripperProfile hand = shipped("three_finger_opposed");
  const std::vector<synth::NamedScene> set = synth::benchmarkSet();
  const synth::NamedScene& ns = set[10];
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(ns.scene, r, error)) << error;
  const GraspPlanner planner(PlannerParams{}, hand);
  PlanResult a, b;
  ASSERT_TRUE(planner.plan(r.xyz, &ns.scene.camera, a, error)) << error;
  ASSERT_TRUE(planner.plan(r.xyz, &ns.scene.camera, b, error)) << error;
  ASSERT_FALSE(a.grasps.empty()) << ns.name << ": " << a.stats.reason();
  const nlohmann::json ja = io::planToJson(a, hand, "x", 0, nullptr);
  const nlohmann::json jb = io::planToJson(b, hand, "x", 0, nullptr);
  ja.at("timing_ms");
  nlohmann::json ca = ja, cb = jb;
  ca.erase("timing_ms");
  cb.erase("timing_ms");
  EXPECT_EQ(ca.dump(), cb.dump());
  EXPECT_EQ(ja.at("gripper").at("kind"), "three_finger");
  EXPECT_EQ(ja.at("gripper").at("layout"), "opposed");
  EXPECT_EQ(ja.at("gripper").at("friction_margin_deg"), 0.0);
  for (const auto& g : ja.at("grasps")) {
    EXPECT_EQ(g.at("contacts").size(), 3u);
    EXPECT_EQ(g.at("fingers").size(), 3u);
    EXPECT_EQ(g.at("segment_length_m").size(), 3u);
    EXPECT_TRUE(g.contains("focus_point"));
  }
  // A parallel gripper's document keeps two contacts and no fingers.
  const GraspPlanner jaws(PlannerParams{}, shipped("robotiq_2f85"));
  PlanResult c;
  ASSERT_TRUE(jaws.plan(r.xyz, &ns.scene.camera, c, error)) << error;
  const nlohmann::json jc = io::planToJson(c, shipped("robotiq_2f85"), "x", 0, nullptr);
  EXPECT_EQ(jc.at("gripper").at("kind"), "parallel");
  for (const auto& g : jc.at("grasps")) {
    EXPECT_EQ(g.at("contacts").size(), 2u);
    EXPECT_FALSE(g.contains("fingers"));
  }
}

TEST(ThreeFinger, LinkedJawsKeepTheirFrictionMarginOnABox)
{
  // Centric jaws at 120° on a square box seen from above: at best two of them push
  // 30° off their faces' normals, inside the 31° cone (μ = 0.6) but not inside the
  // shipped profile's 3° margin. Round parts keep their grasps (the cylinder test
  // above uses the same profile).
  GripperProfile hand = shipped("three_jaw_centric");
  ASSERT_DOUBLE_EQ(hand.three.friction_margin_deg, 3.0);
  synth::Scene scene = uprightCylinderFromAbove(0.03);
  scene.objects[0].type = synth::Primitive::Type::Box;
  scene.objects[0].size = Eigen::Vector3d(0.05, 0.05, 0.10);
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(scene, r, error)) << error;
  PlanResult res;
  ASSERT_TRUE(
      GraspPlanner(PlannerParams{}, hand).plan(r.xyz, &scene.camera, res, error))
      << error;
  EXPECT_TRUE(res.grasps.empty()) << res.grasps.size() << " grasps";
  hand.three.friction_margin_deg = 0.0;
  ASSERT_TRUE(
      GraspPlanner(PlannerParams{}, hand).plan(r.xyz, &scene.camera, res, error))
      << error;
  ASSERT_FALSE(res.grasps.empty()) << res.stats.reason();
  const eval::SceneScore score =
      eval::scoreScene(r.labels, r.xyz.width, r.xyz.height, res.grasps, hand);
  EXPECT_TRUE(score.verdicts[0].valid) << score.verdicts[0].why;
  EXPECT_GT(res.grasps[0].friction_angle_deg, 28.0);
}

TEST(ThreeFinger, AHandThatCollidesIsTriedAgainWithItsPadsElsewhere)
{
  // threeFingerGrasp on the triples of a cylinder seen from above, with a `later` stage
  // that reports a collision for every placement: each triple is tried in at most 1 +
  // three_finger_retries placements, the best first; every later one has a pad that
  // lies away from every pad of each placement tried before it (farther than a 5° turn
  // moves it), on the same three contacts, every stroke in range. When the second
  // placement is kept, it is the grasp returned.
  for (const char* name : {"three_finger_opposed", "three_jaw_centric"}) {
    SCOPED_TRACE(name);
    const GripperProfile hand = shipped(name);
    const synth::Scene scene = uprightCylinderFromAbove(0.03);
    synth::Rendering r;
    std::string error;
    ASSERT_TRUE(synth::render(scene, r, error)) << error;
    const PlannerParams P;
    PlanResult res;
    ASSERT_TRUE(GraspPlanner(P, hand).plan(r.xyz, &scene.camera, res, error)) << error;
    ASSERT_FALSE(res.grasps.empty()) << res.stats.reason();
    const filters::EdgeParams edges =
        applySensor(scene.camera.sensor, P.edges, res.camera.fx);
    PlanStats st;
    const std::vector<stages::TripleCandidate> triples = stages::findTriples(
        res.segments, stages::longSegments(res.segments, P.segments),
        stages::segmentDepths(r.xyz, res.segments), res.camera, hand, P.pairs, st);
    ASSERT_FALSE(triples.empty());
    const double chord = 2.0 * std::sin(2.5 * M_PI / 180.0);
    int placed = 0, retried = 0;
    std::size_t most = 0;
    for (const stages::TripleCandidate& t : triples) {
      std::vector<Grasp> tried;
      const auto collides = [&](Grasp& g) {
        tried.push_back(g);
        return CandidateStage::Collision;
      };
      Grasp g;
      CandidateStage stage = CandidateStage::Kept;
      if (!stages::threeFingerGrasp(r.xyz, res.edge_labels, res.segments, t, res.camera,
                                    hand, P, edges, st, g, &stage, collides))
        continue;
      ++placed;
      EXPECT_EQ(stage, CandidateStage::Collision);
      ASSERT_GE(tried.size(), 1u);
      EXPECT_LE(tried.size(), 1u + P.collision.three_finger_retries);
      EXPECT_TRUE(g.position.isApprox(tried[0].position)) << "not the best placement";
      retried += tried.size() > 1;
      most = std::max(most, tried.size());
      for (std::size_t k = 1; k < tried.size(); ++k) {
        for (int f = 0; f < 3; ++f) {
          EXPECT_EQ(tried[k].contacts[f].segment_id >= 0, true);
          EXPECT_GE(tried[k].fingers[f].stroke_m, hand.three.min_stroke_m - 1e-12);
          EXPECT_LE(tried[k].fingers[f].stroke_m, hand.three.max_stroke_m + 1e-12);
        }
        std::vector<int> ids_k, ids_0;
        for (int f = 0; f < 3; ++f) {
          ids_k.push_back(tried[k].contacts[f].segment_id);
          ids_0.push_back(tried[0].contacts[f].segment_id);
        }
        std::sort(ids_k.begin(), ids_k.end());
        std::sort(ids_0.begin(), ids_0.end());
        EXPECT_EQ(ids_k, ids_0) << "other contacts";
        for (std::size_t j = 0; j < k; ++j) {
          bool apart = false;
          for (int f = 0; f < 3; ++f) {
            double nearest = 1e9;
            for (int h = 0; h < 3; ++h)
              nearest = std::min(
                  nearest, (tried[k].fingers[f].tip - tried[j].fingers[h].tip).norm());
            apart |= nearest >= chord * tried[k].fingers[f].stroke_m - 1e-9;
          }
          EXPECT_TRUE(apart) << "placement " << k << " repeats placement " << j;
        }
      }
      // Kept on the second call: that placement is returned.
      if (tried.size() > 1) {
        int calls = 0;
        const auto second = [&](Grasp&) {
          return ++calls == 2 ? CandidateStage::Kept : CandidateStage::Collision;
        };
        Grasp kept;
        ASSERT_TRUE(stages::threeFingerGrasp(r.xyz, res.edge_labels, res.segments, t,
                                             res.camera, hand, P, edges, st, kept,
                                             &stage, second));
        EXPECT_EQ(stage, CandidateStage::Kept);
        EXPECT_TRUE(kept.position.isApprox(tried[1].position));
        EXPECT_TRUE(kept.closing.isApprox(tried[1].closing));
      }
      // No retries: one call; one retry: at most two.
      for (int n : {0, 1}) {
        PlannerParams fewer = P;
        fewer.collision.three_finger_retries = n;
        tried.clear();
        ASSERT_TRUE(stages::threeFingerGrasp(r.xyz, res.edge_labels, res.segments, t,
                                             res.camera, hand, fewer, edges, st, g,
                                             &stage, collides));
        EXPECT_LE(tried.size(), 1u + n);
      }
    }
    EXPECT_GT(placed, 0);
    EXPECT_GT(retried, 0) << "no triple had a second placement";
    EXPECT_GT(most, 2u) << "no triple was tried more than twice";
  }
}

TEST(ThreeFinger, RetriesFindTheClearPlacementOfACylinderAmongTouchingParts)
{
  // The benchmark's noisy touching scene of 16 parts: a cylinder (object 4) whose best
  // placements meet its neighbours gets a valid grasp only from a placement tried
  // again; the counts before the collision stage are the same either way.
  const std::vector<synth::NamedScene> set = synth::benchmarkSet();
  const auto it = std::find_if(set.begin(), set.end(), [](const synth::NamedScene& ns) {
    return ns.name == "bench_47_touching_16_noisy_kinect_one";
  });
  ASSERT_NE(it, set.end());
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(it->scene, r, error)) << error;
  const GripperProfile hand = shipped("three_finger_opposed");
  std::array<PlanStats, 2> st;
  std::array<int, 2> on_target = {0, 0};
  for (int retries : {0, 1}) {
    PlannerParams P;
    P.collision.three_finger_retries = retries == 0 ? 0 : 6;
    PlanResult res;
    ASSERT_TRUE(GraspPlanner(P, hand).plan(r.xyz, &it->scene.camera, res, error))
        << error;
    const eval::SceneScore s =
        eval::scoreScene(r.labels, r.xyz.width, r.xyz.height, res.grasps, hand);
    for (std::size_t g = 0; g < res.grasps.size(); ++g)
      on_target[retries] += s.verdicts[g].valid && s.verdicts[g].object[0] == 4;
    st[retries] = res.stats;
  }
  EXPECT_EQ(on_target[0], 0);
  EXPECT_GT(on_target[1], 0);
  EXPECT_EQ(st[1].pass_support, st[0].pass_support);
  EXPECT_EQ(st[1].pass_workspace, st[0].pass_workspace);
  EXPECT_GT(st[1].pass_collision, st[0].pass_collision);
}

TEST(ThreeFinger, HandBoxesFollowTheLayout)
{
  const GripperProfile hand = shipped("three_jaw_centric");
  const std::vector<HandBox> boxes = handBoxes(hand, 0.06, 0.01);
  ASSERT_EQ(boxes.size(), 4u); // three jaws and the palm
  for (int f = 0; f < 3; ++f) {
    // Each jaw stands on the far side of the axis from its closing direction, 3 cm +
    // half its thickness out.
    const double a = hand.three.angleDeg(f) * M_PI / 180.0;
    const Eigen::Vector2d closing(std::sin(a), std::cos(a));
    const Eigen::Vector2d c = boxes[f].centre.head<2>();
    EXPECT_NEAR(c.norm(), 0.03 + 0.5 * hand.finger_thickness_m, 1e-9);
    EXPECT_LT((c.normalized() + closing).norm(), 1e-9);
    // Its thickness runs along the closing direction.
    const Eigen::Vector3d thick = boxes[f].rotation * Eigen::Vector3d::UnitY();
    EXPECT_NEAR(std::fabs(thick.head<2>().dot(closing)), 1.0, 1e-9);
  }
}

TEST(ThreeFinger, SyntheticCylindersAndSpheresGetValidTriplesOnTheirSurface)
{
  // Every visible cylinder and sphere of the benchmark set (at least 200 labelled
  // pixels): found when a valid grasp has all three contacts on it, each within 3 mm
  // of the true surface.
#ifdef EDGEGRASP_SANITIZED
  constexpr std::size_t kEvery = 8;
#else
  constexpr std::size_t kEvery = 1;
#endif
  const std::vector<synth::NamedScene> set = synth::benchmarkSet();
  std::map<std::string, std::pair<int, int>> found; // hand → (found, visible)
  std::map<std::string, int> valid;                 // hand → with any valid triple
  for (const char* name : {"three_jaw_centric", "three_finger_opposed"}) {
    const GripperProfile hand = shipped(name);
    const GraspPlanner planner(PlannerParams{}, hand);
    for (std::size_t k = 0; k < set.size(); k += kEvery) {
      const synth::NamedScene& ns = set[k];
      synth::Rendering r;
      std::string error;
      ASSERT_TRUE(synth::render(ns.scene, r, error)) << error;
      PlanResult res;
      ASSERT_TRUE(planner.plan(r.xyz, &ns.scene.camera, res, error)) << error;
      const eval::SceneScore s =
          eval::scoreScene(r.labels, r.xyz.width, r.xyz.height, res.grasps, hand);
      std::map<int, std::size_t> pixels;
      for (std::uint32_t l : r.labels)
        ++pixels[eval::objectId(l)];
      for (std::size_t o = 0; o < ns.scene.objects.size(); ++o) {
        const synth::Primitive& p = ns.scene.objects[o];
        const int id = static_cast<int>(o) + 2;
        if (p.type == synth::Primitive::Type::Box || pixels[id] < 200)
          continue;
        ++found[name].second;
        bool any = false;
        for (std::size_t g = 0; g < res.grasps.size(); ++g) {
          if (!s.verdicts[g].valid || s.verdicts[g].object[0] != id)
            continue;
          if (!any) {
            any = true;
            ++valid[name];
          }
          bool on = true;
          for (const Contact& c : res.grasps[g].contacts)
            on &= synth::surfaceDistance(p, world(ns.scene, c.point)) <= 0.003;
          if (on) {
            ++found[name].first;
            break;
          }
        }
      }
    }
  }
  for (const auto& kv : found) {
    const double rate = static_cast<double>(kv.second.first) / kv.second.second;
    std::printf(
        "[ metric   ] %s: %d of %d visible cylinders and spheres (%.1f %%) have a "
        "valid triple within 3 mm of their surface, %d (%.1f %%) a valid one\n",
        kv.first.c_str(), kv.second.first, kv.second.second, 100 * rate,
        valid[kv.first], 100.0 * valid[kv.first] / kv.second.second);
    ASSERT_GT(kv.second.second, 0);
    // Measured 2026-12-23: 90.1 % (opposed), 62.1 % (centric, with its 3° friction
    // margin); 91.1 % and 62.1 % have a valid one. With the beneath check
    // (CollisionParams, 2026-12-24) the centric hand has 61.6 %, one object fewer: its
    // only valid triples had a pad under the object, where it is hidden. With open gaps
    // off (the far edges of objects at the table's edge, seen against nothing, then
    // have no depth edge) 89.7 % and 58.1 %; without the placements tried again after a
    // collision 89.2 % and 57.6 %; with the contacts at the silhouette a pixel beyond
    // the observed points, opposed 85.2 %. Of the opposed hand's 20 misses, 11 are in
    // the touching scenes.
    if (kEvery == 1) {
      EXPECT_GE(rate, kv.first == "three_jaw_centric" ? 0.61 : 0.90) << kv.first;
    }
  }
}

TEST(ThreeFinger, RetriesOutOfRangeAreNamed)
{
  PlannerParams p;
  p.collision.three_finger_retries = -1;
  EXPECT_NE(p.validate().find("PlannerParams.collision.three_finger_retries"),
            std::string::npos)
      << p.validate();
  p.collision.three_finger_retries = 0;
  EXPECT_EQ(p.validate(), "");
  p.collision.retry_apart_deg = 0.0;
  EXPECT_NE(p.validate().find("PlannerParams.collision.retry_apart_deg"),
            std::string::npos)
      << p.validate();
  p.collision.retry_apart_deg = std::nan("");
  EXPECT_NE(p.validate().find("retry_apart_deg"), std::string::npos);
}

TEST(ThreeFingerProfile, EveryBadValueNamesItsKey)
{
  const std::string base = "name: h\nkind: three_finger\nfinger_width_m: 0.02\n"
                           "finger_thickness_m: 0.01\nfinger_length_m: 0.06\n"
                           "finger_insertion_m: 0.01\n";
  auto expect = [&](const std::string& text, const std::string& key,
                    const std::string& what) {
    try {
      io::parseGripperProfile("h.yaml", base + text);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const io::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("h.yaml"), std::string::npos) << m;
      EXPECT_NE(m.find(key), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  const std::string ok = "layout: opposed\nspread_deg: 0\nfinger_spacing_m: 0.03\n"
                         "min_stroke_m: 0\nmax_stroke_m: 0.045\n";
  EXPECT_NO_THROW(io::parseGripperProfile("h.yaml", base + ok));
  expect("layout: opposed\nmin_stroke_m: 0\nmax_stroke_m: 0.045\nmin_opening_m: 0\n",
         "min_opening_m", "no opening");
  expect("layout: triangle\nmin_stroke_m: 0\nmax_stroke_m: 0.045\n", "layout",
         "opposed or centric");
  expect("min_stroke_m: 0\nmax_stroke_m: 0.045\n", "layout", "missing");
  expect("layout: opposed\nmax_stroke_m: 0.045\n", "min_stroke_m", "missing");
  expect("layout: opposed\nmin_stroke_m: 0.05\nmax_stroke_m: 0.045\n", "max_stroke_m",
         "exceed min_stroke_m");
  expect("layout: opposed\nspread_deg: 170\nmin_stroke_m: 0\nmax_stroke_m: 0.045\n",
         "spread_deg", "");
  expect("layout: opposed\nspread_deg: 0\nfinger_spacing_m: 0.01\nmin_stroke_m: 0\n"
         "max_stroke_m: 0.045\n",
         "finger_spacing_m", "overlap");
  expect(
      "layout: opposed\nfinger_spacing_m: 0.2\nmin_stroke_m: 0\nmax_stroke_m: 0.045\n",
      "finger_spacing_m", "");
  expect("layout: centric\nspread_deg: 10\nmin_stroke_m: 0\nmax_stroke_m: 0.045\n",
         "spread_deg", "120");
  expect("layout: centric\nlinked: false\nmin_stroke_m: 0\nmax_stroke_m: 0.045\n",
         "linked", "together");
  expect("layout: centric\nlinked: maybe\nmin_stroke_m: 0\nmax_stroke_m: 0.045\n",
         "linked", "");
  // The margin lies inside the cone: atan(0.5) = 26.6°.
  expect("layout: centric\nfriction_margin_deg: 27\nfriction_coefficient: 0.5\n"
         "min_stroke_m: 0\nmax_stroke_m: 0.045\n",
         "friction_margin_deg", "friction cone");
  expect("layout: centric\nfriction_margin_deg: -1\nmin_stroke_m: 0\n"
         "max_stroke_m: 0.045\n",
         "friction_margin_deg", "");
  try {
    io::parseGripperProfile("h.yaml", "name: h\nkind: four_finger\n");
    ADD_FAILURE() << "kind four_finger accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kind"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("parallel or three_finger"),
              std::string::npos);
  }
  // Parallel-only keys stay parallel: a three-finger key on a parallel gripper.
  try {
    io::parseGripperProfile("h.yaml",
                            "name: h\nmax_opening_m: 0.08\nlayout: opposed\n");
    ADD_FAILURE() << "layout on a parallel gripper accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("layout"), std::string::npos) << e.what();
  }
}
