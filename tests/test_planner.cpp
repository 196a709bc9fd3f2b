// The grasp planner on scenes with analytic answers.
#include "test_util.h"

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/synth/benchmark_set.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <sstream>

using namespace edgegrasp;

namespace {

struct World {
  Eigen::Matrix3d R; // camera -> world rotation
  Eigen::Vector3d t; // camera position
  Eigen::Vector3d
  point(const Eigen::Vector3d& pc) const
  {
    return R * pc + t;
  }
  Eigen::Vector3d
  dir(const Eigen::Vector3d& dc) const
  {
    return R * dc;
  }
};

class Planner : public ::testing::Test {
protected:
  void
  plan(const synth::Scene& scene, const GripperProfile& gripper = GripperProfile{})
  {
    std::string error;
    ASSERT_TRUE(synth::render(scene, rendering_, error)) << error;
    world_ = World{synth::cameraRotation(scene), scene.camera_position};
    const GraspPlanner planner(params_, gripper);
    ASSERT_TRUE(planner.plan(rendering_.xyz, &scene.camera, result_, error)) << error;
  }
  void
  expectFrame(const Grasp& g)
  {
    EXPECT_NEAR(g.approach.norm(), 1.0, 1e-9);
    EXPECT_NEAR(g.closing.norm(), 1.0, 1e-9);
    EXPECT_NEAR(g.third.norm(), 1.0, 1e-9);
    EXPECT_NEAR(g.approach.dot(g.closing), 0.0, 1e-9);
    EXPECT_NEAR(g.third.dot(g.closing.cross(g.approach)), 1.0, 1e-9); // right-handed
    const Eigen::Matrix3d R = g.orientation.toRotationMatrix();
    EXPECT_LT((R.col(2) - g.approach).norm(), 1e-6);
    EXPECT_LT((R.col(1) - g.closing).norm(), 1e-6);
    EXPECT_GT(g.approach.dot(g.position), 0.0); // away from the camera
    EXPECT_LT((g.pregrasp_position - (g.position - 0.10 * g.approach)).norm(), 1e-9);
  }
  PlannerParams params_;
  synth::Rendering rendering_;
  PlanResult result_;
  World world_;
};

synth::Scene
boxFromAbove(double noise_seed = -1)
{
  synth::Scene s = test::boxScene(false, 0.05, 0.0); // 5 cm x 10 cm x 12 cm box
  if (noise_seed >= 0) {
    s.noise.enabled = true;
    s.noise.seed = static_cast<std::uint32_t>(noise_seed);
  }
  return s;
}

// Contacts on the faces x = ±2.5 cm of the box, at its top (z = 12 cm).
void
checkBoxGrasps(const std::vector<Grasp>& grasps, const World& world, double tol)
{
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& g : grasps) {
    for (const Contact& c : g.contacts) {
      const Eigen::Vector3d p = world.point(c.point);
      EXPECT_NEAR(std::fabs(p.x()), 0.025, tol) << "contact off the box's side faces";
      EXPECT_NEAR(p.z(), 0.12, tol) << "contact not on the top rim";
    }
    EXPECT_NEAR(g.width_m, 0.05, tol);
    // Closing across the narrow axis; approach straight down onto the top face.
    EXPECT_GT(std::fabs(world.dir(g.closing).x()), std::cos(10 * M_PI / 180));
    EXPECT_GT(-world.dir(g.approach).z(), std::cos(10 * M_PI / 180));
  }
}

} // namespace

TEST_F(Planner, NarrowBoxGetsGraspsOnOpposingFacesWithTrueWidth)
{
  plan(boxFromAbove());
  std::printf("[ metric   ] box from above: %zu grasps, reason '%s'\n",
              result_.grasps.size(), result_.stats.reason().c_str());
  checkBoxGrasps(result_.grasps, world_, 0.005);
  for (const Grasp& g : result_.grasps)
    expectFrame(g);
}

TEST_F(Planner, NoisyNarrowBoxStaysWithinLooserBounds)
{
  plan(boxFromAbove(5));
  checkBoxGrasps(result_.grasps, world_, 0.010);
}

TEST_F(Planner, BoxWiderThanTheGripperGetsNoGraspAcrossItsLongAxis)
{
  plan(boxFromAbove()); // 10 cm long axis, Baxter jaws take at most 6 cm
  for (const Grasp& g : result_.grasps)
    EXPECT_LT(std::fabs(world_.dir(g.closing).y()), std::cos(30 * M_PI / 180));
  // With a gripper that opens 30 cm both axes are graspable.
  GripperProfile wide;
  wide.max_opening_m = 0.3;
  plan(boxFromAbove(), wide);
  bool long_axis = false;
  for (const Grasp& g : result_.grasps)
    long_axis |= std::fabs(world_.dir(g.closing).y()) > std::cos(10 * M_PI / 180) &&
                 std::fabs(g.width_m - 0.10) < 0.005;
  EXPECT_TRUE(long_axis);
}

TEST_F(Planner, CylinderIsGraspedAcrossItsDiameter)
{
  plan(test::cylinderScene(0.03));
  ASSERT_FALSE(result_.grasps.empty()) << result_.stats.reason();
  // The best grasp spans the diameter within 6 mm. Contacts come from straight chords
  // of the rim, so a pair of chords overlapping off the centre spans a shorter chord:
  // within 1 cm.
  EXPECT_NEAR(result_.grasps.front().width_m, 0.06, 0.006);
  for (const Grasp& g : result_.grasps) {
    EXPECT_NEAR(g.width_m, 0.06, 0.010);
    EXPECT_LT(std::fabs(world_.dir(g.closing).z()), 0.2); // horizontal closing
    for (const Contact& c : g.contacts) {
      const Eigen::Vector3d p = world_.point(c.point);
      EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.03, 0.008)
          << "contact off the cylinder wall";
    }
    expectFrame(g);
  }
}

TEST_F(Planner, ConcaveJunctionsAndTheTableAreNeverContacts)
{
  // Oblique: front face and box-table junction visible; 4.5 cm wide to fit the Baxter
  // jaws.
  synth::Scene s = test::boxScene(true, 0.045);
  plan(s);
  ASSERT_FALSE(result_.grasps.empty()) << result_.stats.reason();
  const int w = rendering_.xyz.width;
  for (const Grasp& g : result_.grasps)
    for (const Contact& c : g.contacts) {
      EXPECT_TRUE(c.edge_type == filters::EDGE_DD ||
                  c.edge_type == filters::EDGE_CD_CONVEX);
      const int u = static_cast<int>(std::lround(c.pixel.x()));
      const int v = static_cast<int>(std::lround(c.pixel.y()));
      EXPECT_FALSE(result_.edge_labels[static_cast<std::size_t>(v) * w + u] &
                   filters::EDGE_CD_CONCAVE);
      EXPECT_GT(world_.point(c.point).z(), 0.01) << "contact on the table";
    }
}

TEST_F(Planner, TwoNearbyBoxesGetNoGraspSpanningBoth)
{
  synth::Scene s = boxFromAbove();
  synth::Primitive b = s.objects[0];
  b.center.x() = 0.025 + 0.02 + 0.02; // a 4 cm wide box 2 cm to the right
  b.size.x() = 0.04;
  s.objects.push_back(b);
  GripperProfile wide;
  wide.max_opening_m = 0.3;
  plan(s, wide);
  ASSERT_FALSE(result_.grasps.empty()) << result_.stats.reason();
  const eval::SceneScore score =
      eval::scoreScene(rendering_.labels, rendering_.xyz.width, rendering_.xyz.height,
                       result_.grasps, wide);
  for (const eval::Verdict& v : score.verdicts)
    EXPECT_EQ(v.object[0], v.object[1]) << v.why;
  EXPECT_EQ(score.detected.size(), 2u);
}

// A flat trapezoid over a far background: its legs lean ±15° from vertical, so the line
// joining the contact centres leaves both edge normals by more than atan(0.2) = 11.3°
// and by less than atan(0.5) = 26.6°.
TEST(PlannerFriction, HigherFrictionAdmitsTheTrapezoidPair)
{
  const int w = 160, h = 120;
  filters::OrganizedXYZ xyz;
  xyz.resize(w, h);
  const double f = 525, cx = 79.5, cy = 59.5, lean = std::tan(15 * M_PI / 180);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool in_rows = v >= 30 && v < 90;
      const double half = 22.0 - (v - 30) * lean; // 44 px wide at the top
      const bool inside = in_rows && std::fabs(u - cx) <= half;
      const double z = inside ? 0.7 : 1.0;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      xyz.x[i] = static_cast<float>((u - cx) * z / f);
      xyz.y[i] = static_cast<float>((v - cy) * z / f);
      xyz.z[i] = static_cast<float>(z);
    }
  CameraIntrinsics k;
  k.width = w;
  k.height = h;
  k.fx = k.fy = f;
  k.cx = cx;
  k.cy = cy;
  PlannerParams params;
  params.edges.border_px = 2;
  std::string error;
  auto count = [&](double mu) {
    GripperProfile g;
    g.friction_coefficient = mu;
    PlanResult r;
    EXPECT_TRUE(GraspPlanner(params, g).plan(xyz, &k, r, error)) << error;
    std::size_t legs = 0;
    std::printf(
        "[ metric   ] trapezoid mu %.1f: %zu segments, %zu grasps, %zu pass friction, "
        "reason '%s'\n",
        mu, r.stats.long_segments, r.grasps.size(), r.stats.pass_friction,
        r.stats.reason().c_str());
    for (const Grasp& gr : r.grasps) {
      std::printf("[ metric   ]   grasp friction angle %.2f deg, width %.4f m\n",
                  gr.friction_angle_deg, gr.width_m);
      legs += gr.friction_angle_deg > 11.31 && gr.friction_angle_deg <= 26.57;
    }
    return legs;
  };
  EXPECT_EQ(count(0.2), 0u); // cone half-angle 11.3°
  EXPECT_GE(count(0.5), 1u); // cone half-angle 26.6°
}

TEST_F(Planner, SameInputGivesByteIdenticalJson)
{
  plan(test::boxScene(true));
  const std::string a = io::dumpJson(io::planToJson(result_, GripperProfile{}, "x", 0));
  PlanResult again;
  std::string error;
  ASSERT_TRUE(GraspPlanner(params_, GripperProfile{})
                  .plan(rendering_.xyz, nullptr, again, error));
  PlanResult third;
  ASSERT_TRUE(GraspPlanner(params_, GripperProfile{})
                  .plan(rendering_.xyz, nullptr, third, error));
  // Timings differ run to run; everything else must not.
  auto strip = [](PlanResult r) {
    r.timing = PlanTiming{};
    return io::dumpJson(io::planToJson(r, GripperProfile{}, "x", 0));
  };
  EXPECT_EQ(strip(again), strip(third));
  EXPECT_FALSE(a.empty());
}

TEST_F(Planner, ZeroGraspsComeWithAReason)
{
  synth::Scene s = boxFromAbove();
  s.objects.clear(); // an empty table
  plan(s);
  EXPECT_TRUE(result_.grasps.empty());
  EXPECT_FALSE(result_.stats.reason().empty());
}

TEST(PlannerInputs, RejectsCameraProfileOfAnotherSize)
{
  filters::OrganizedXYZ xyz;
  xyz.resize(64, 48);
  const CameraIntrinsics k = CameraIntrinsics::kinectV1();
  PlanResult r;
  std::string error;
  EXPECT_FALSE(GraspPlanner(PlannerParams{}, GripperProfile{}).plan(xyz, &k, r, error));
  EXPECT_NE(error.find("640 x 480"), std::string::npos) << error;
}

// Hostile-input row 16: the camera block says where the intrinsics came from, and an
// estimate or a profile that does not fit the cloud is refused.
TEST(PlannerInputs, CameraSourceIsHonest)
{
  const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult r;
  std::string error;
  filters::OrganizedXYZ few;
  few.resize(64, 48);
  for (int i = 0; i < 10; ++i) {
    few.x[i * 7] = 0.01f * i;
    few.y[i * 7] = 0.0f;
    few.z[i * 7] = 1.0f;
  }
  ASSERT_TRUE(planner.plan(few, nullptr, r, error)) << error;
  EXPECT_EQ(r.camera_source, "default");
  EXPECT_TRUE(std::isnan(r.camera_rms_px));
  EXPECT_TRUE(r.grasps.empty());

  filters::OrganizedXYZ noise;
  noise.resize(64, 48);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
  for (std::size_t i = 0; i < noise.size(); ++i) {
    noise.x[i] = uni(rng);
    noise.y[i] = uni(rng);
    noise.z[i] = 1.5f + uni(rng);
  }
  EXPECT_FALSE(planner.plan(noise, nullptr, r, error));
  EXPECT_NE(error.find("do not follow one pinhole camera"), std::string::npos) << error;

  synth::Scene s = test::boxScene(true);
  synth::Rendering ren;
  ASSERT_TRUE(synth::render(s, ren, error)) << error;
  CameraIntrinsics k = CameraIntrinsics::kinectV1();
  ASSERT_TRUE(planner.plan(ren.xyz, &k, r, error)) << error;
  EXPECT_EQ(r.camera_source, "profile");
  k.fx = k.fy = 600.0; // another lens
  EXPECT_FALSE(planner.plan(ren.xyz, &k, r, error));
  EXPECT_NE(error.find("camera profile does not describe this cloud"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("fx 525"), std::string::npos) << error;
}

TEST(PlannerInputs, RejectsBadGripperAndParameters)
{
  filters::OrganizedXYZ xyz;
  xyz.resize(64, 48);
  GripperProfile g;
  g.max_opening_m = 0.01;
  PlanResult r;
  std::string error;
  EXPECT_FALSE(GraspPlanner(PlannerParams{}, g).plan(xyz, nullptr, r, error));
  EXPECT_NE(error.find("max_opening_m"), std::string::npos) << error;
  PlannerParams p;
  p.plane.min_inlier_ratio = 1.5;
  EXPECT_FALSE(GraspPlanner(p, GripperProfile{}).plan(xyz, nullptr, r, error));
  EXPECT_NE(error.find("plane.min_inlier_ratio"), std::string::npos) << error;
}

TEST(Intrinsics, RecoveredFromRenderedKinectOneFrame)
{
  synth::Scene s = test::boxScene(true);
  s.camera = CameraIntrinsics::kinectOne();
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(s, r, error)) << error;
  IntrinsicsFit fit;
  ASSERT_TRUE(estimateIntrinsics(r.xyz, fit, error)) << error;
  EXPECT_NEAR(fit.intrinsics.fx, 365.5, 1e-3);
  EXPECT_NEAR(fit.intrinsics.fy, 365.5, 1e-3);
  EXPECT_NEAR(fit.intrinsics.cx, 255.5, 1e-3);
  EXPECT_NEAR(fit.intrinsics.cy, 211.5, 1e-3);
  EXPECT_LT(fit.rms_px, 1e-3);
  // Planning with the recovered model gives the same grasps as with the profile.
  const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult a, b;
  ASSERT_TRUE(planner.plan(r.xyz, &s.camera, a, error)) << error;
  ASSERT_TRUE(planner.plan(r.xyz, nullptr, b, error)) << error;
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t k = 0; k < a.grasps.size(); ++k)
    EXPECT_LT((a.grasps[k].position - b.grasps[k].position).norm(), 1e-9);
}

namespace {

// estimateIntrinsics as the two plain pixel loops it was written as: the reference its
// row kernels and integer sums must equal to the last bit.
bool
intrinsicsByPixelLoops(const filters::OrganizedXYZ& xyz, CameraIntrinsics& k,
                       double& rms_px)
{
  double n = 0, sxx = 0, sx = 0, su = 0, sxu = 0, syy = 0, sy = 0, sv = 0, syv = 0;
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i) || !(xyz.z[i] > 0.0f))
        continue;
      const double rx = xyz.x[i] / xyz.z[i], ry = xyz.y[i] / xyz.z[i];
      n += 1;
      sxx += rx * rx;
      sx += rx;
      su += u;
      sxu += rx * u;
      syy += ry * ry;
      sy += ry;
      sv += v;
      syv += ry * v;
    }
  const double det_x = n * sxx - sx * sx, det_y = n * syy - sy * sy;
  if (n < 16 || !(std::fabs(det_x) > 1e-12 * n * n) ||
      !(std::fabs(det_y) > 1e-12 * n * n))
    return false;
  k.fx = (n * sxu - sx * su) / det_x;
  k.cx = (su - k.fx * sx) / n;
  k.fy = (n * syv - sy * sv) / det_y;
  k.cy = (sv - k.fy * sy) / n;
  double ss = 0;
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i) || !(xyz.z[i] > 0.0f))
        continue;
      const double du = k.fx * xyz.x[i] / xyz.z[i] + k.cx - u;
      const double dv = k.fy * xyz.y[i] / xyz.z[i] + k.cy - v;
      ss += du * du + dv * dv;
    }
  rms_px = std::sqrt(ss / n);
  return true;
}

} // namespace

TEST(Intrinsics, RowKernelsGiveThePixelLoopsBits)
{
  synth::Scene s = test::boxScene(true);
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(s, r, error)) << error;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-1.0f, 1.0f);
  const float kNan = std::numeric_limits<float>::quiet_NaN();
  const float kInf = std::numeric_limits<float>::infinity();
  for (int variant = 0; variant < 5; ++variant) {
    filters::OrganizedXYZ xyz = r.xyz;
    // 1: noise off the pinhole (an rms of about 0.15 px); 2: also missing depth, NaN
    // x, infinite y, zero and negative depth, which the fit must skip; 3: that frame
    // cut to a width no vector length divides; 4: noise beyond the accepted rms.
    const float amplitude = variant == 0 ? 0.0f : variant == 4 ? 0.004f : 0.0005f;
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      xyz.x[i] += amplitude * jitter(rng) * xyz.z[i];
      if (variant == 2 || variant == 3)
        switch (rng() % 16) {
        case 0: xyz.z[i] = kNan; break;
        case 1: xyz.x[i] = kNan; break;
        case 2: xyz.y[i] = kInf; break;
        case 3: xyz.z[i] = 0.0f; break;
        case 4: xyz.z[i] = -xyz.z[i]; break;
        default: break;
        }
    }
    if (variant == 3) {
      filters::OrganizedXYZ cut;
      cut.resize(xyz.width - 3, xyz.height - 1);
      for (int v = 0; v < cut.height; ++v)
        for (int u = 0; u < cut.width; ++u) {
          const std::size_t from = static_cast<std::size_t>(v) * xyz.width + u;
          const std::size_t to = static_cast<std::size_t>(v) * cut.width + u;
          cut.x[to] = xyz.x[from];
          cut.y[to] = xyz.y[from];
          cut.z[to] = xyz.z[from];
        }
      xyz = cut;
    }
    SCOPED_TRACE(variant);
    CameraIntrinsics want;
    double want_rms = 0;
    ASSERT_TRUE(intrinsicsByPixelLoops(xyz, want, want_rms));
    IntrinsicsFit fit;
    // Variant 4 lies off one pinhole by more than estimateIntrinsics accepts: its fit
    // is still made and reported in the error.
    const bool accepted = estimateIntrinsics(xyz, fit, error);
    EXPECT_EQ(accepted, variant != 4) << error;
    EXPECT_EQ(accepted, want_rms <= kMaxIntrinsicsRmsPx) << error;
    if (!accepted) {
      std::ostringstream rms;
      rms << "rms " << want_rms << " px";
      EXPECT_NE(error.find(rms.str()), std::string::npos) << error;
      continue;
    }
    EXPECT_EQ(std::memcmp(&fit.intrinsics.fx, &want.fx, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&fit.intrinsics.fy, &want.fy, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&fit.intrinsics.cx, &want.cx, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&fit.intrinsics.cy, &want.cy, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&fit.rms_px, &want_rms, sizeof(double)), 0);
  }
}

namespace {

// A 2F-85's jaws: 0–8.5 cm, 22 × 9 mm fingers 45 mm long, 12 mm insertion, a 3 cm palm.
GripperProfile
robotiqLike()
{
  GripperProfile robotiq;
  robotiq.name = "robotiq_like";
  robotiq.min_opening_m = 0.0;
  robotiq.max_opening_m = 0.085;
  robotiq.finger_width_m = 0.022;
  robotiq.finger_thickness_m = 0.009;
  robotiq.finger_length_m = 0.045;
  robotiq.finger_insertion_m = 0.012;
  robotiq.palm_thickness_m = 0.03;
  return robotiq;
}

// The pre-grasp opening and the insertion depth: as wide and as deep as the observed
// points allow, never narrower than the contact width plus clearance on both sides.
TEST_F(Planner, PregraspOpeningAndInsertionAreCollisionFreeExtremes)
{
  const GripperProfile robotiq = robotiqLike();
  plan(boxFromAbove(), robotiq);
  ASSERT_FALSE(result_.grasps.empty()) << result_.stats.reason();
  for (const Grasp& g : result_.grasps) {
    EXPECT_GE(g.pregrasp_opening_m, g.width_m + 2 * robotiq.clearance_m - 1e-9);
    EXPECT_LE(g.pregrasp_opening_m, robotiq.max_opening_m + 1e-9);
    EXPECT_GE(g.insertion_m, robotiq.finger_insertion_m - 1e-9);
    EXPECT_LE(g.insertion_m, robotiq.finger_length_m -
                                 params_.collision.insertion_palm_standoff_m + 1e-9);
  }
  // A lone 12 cm tall box: nothing beside it for the opened jaws to hit, and the
  // fingers can go as deep as their length allows.
  const Grasp& best = result_.grasps[0];
  EXPECT_NEAR(best.pregrasp_opening_m, robotiq.max_opening_m, 1e-9);
  EXPECT_NEAR(best.insertion_m,
              robotiq.finger_length_m - params_.collision.insertion_palm_standoff_m,
              1e-9);

  // Turned off, the insertion is the profile's.
  params_.collision.insertion_step_m = 0;
  plan(boxFromAbove(), robotiq);
  ASSERT_FALSE(result_.grasps.empty());
  EXPECT_NEAR(result_.grasps[0].insertion_m, robotiq.finger_insertion_m, 1e-12);
}

// An upright can wider than the 2F-85's fingers are long (7.6 cm across, 4.5 cm
// fingers) seen from the side, its top rim thin: closed across its silhouettes along
// the plane of its front, the palm meets the front's bulge. Placed again from above,
// the fingers go down beside it and the palm stays over its top.
TEST_F(Planner, UprightCanSeenFromTheSideIsTakenFromAbove)
{
  const GripperProfile robotiq = robotiqLike();
  synth::Scene s = test::cylinderScene(0.038);
  // The camera 5 mm over the can's top: the top is seen edge-on (no rim), and the
  // contacts, 12 mm under it, lie lower than the camera.
  s.camera_position = Eigen::Vector3d(0.0, -0.7, 0.125);
  s.look_at = Eigen::Vector3d(0, 0, 0.06);
  auto fromAbove = [&] {
    int n = 0;
    for (const Grasp& g : result_.grasps)
      if (world_.dir(g.approach).z() < -0.95) {
        ++n;
        EXPECT_NEAR(g.width_m, 0.076, 0.006);
        for (const Contact& c : g.contacts)
          EXPECT_NEAR(world_.point(c.point).z(), 0.12 - robotiq.finger_insertion_m,
                      0.006);
        expectFrame(g);
      }
    return n;
  };
  params_.plane.from_above = false;
  params_.record_candidates = true;
  plan(s, robotiq);
  EXPECT_EQ(fromAbove(), 0);
  EXPECT_TRUE(std::any_of(
      result_.candidates.begin(), result_.candidates.end(),
      [](const CandidateRecord& c) { return c.stage == CandidateStage::Collision; }));
  params_.plane.from_above = true;
  plan(s, robotiq);
  EXPECT_GT(fromAbove(), 0) << result_.stats.reason();
}

TEST_F(Planner, PregraspOpeningNarrowsBesideANeighbour)
{
  // Box A (5 cm along x) with a box B 1.5 cm beside it along x: jaws closing along x
  // cannot open to 8.5 cm (a finger would enter B), only to about 2·(2.5 + 1.5 − 0.9).
  GripperProfile g;
  g.min_opening_m = 0.0;
  g.max_opening_m = 0.085;
  g.finger_width_m = 0.022;
  g.finger_thickness_m = 0.009;
  g.finger_length_m = 0.045;
  g.finger_insertion_m = 0.012;
  g.palm_thickness_m = 0.03;
  synth::Scene s = test::boxScene(false, 0.05, 0.0);
  synth::Primitive b = s.objects[0];
  b.center.x() = 0.025 + 0.015 + 0.025;
  s.objects.push_back(b);
  plan(s, g);
  int checked = 0;
  for (const Grasp& gr : result_.grasps) {
    const Eigen::Vector3d closing = world_.dir(gr.closing);
    const Eigen::Vector3d at = world_.point(gr.position);
    if (std::fabs(closing.x()) < 0.95 || std::fabs(at.x()) > 0.01)
      continue; // not across box A's 5 cm faces
    ++checked;
    EXPECT_LT(gr.pregrasp_opening_m, 0.075) << "opening " << gr.pregrasp_opening_m;
    EXPECT_GE(gr.pregrasp_opening_m, gr.width_m + 2 * g.clearance_m - 1e-9);
  }
  EXPECT_GT(checked, 0) << result_.grasps.size() << " grasps, none across box A";
}

} // namespace

TEST(PlannerWidths, JawSpanIsTheObjectsExtentUnderThePads)
{
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  // A 10 cm cube turned 45 deg about z, pads 2 cm wide closing along x from above
  // (approach −z), their faces from 2 cm above the centre to 1 cm below it.
  synth::Primitive cube;
  cube.type = synth::Primitive::Type::Box;
  cube.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  cube.center = Eigen::Vector3d(0.2, -0.1, 0.05);
  cube.yaw_rad = M_PI / 4;
  const double half_diag = 0.05 * std::sqrt(2.0);
  // Over the centre line: the diagonal, as the whole extent along x.
  EXPECT_NEAR(synth::jawSpan(cube, cube.center, x, y, -z, 0.02, -0.02, 0.01),
              2 * half_diag, 1e-9);
  EXPECT_NEAR(synth::extentAlong(cube, x), 2 * half_diag, 1e-12);
  // 5 cm off it, toward a corner: the pads meet the cube over y in [4, 6] cm, where it
  // is 2·(half diagonal − 4 cm) long along x.
  EXPECT_NEAR(synth::jawSpan(cube, cube.center + 0.05 * y, x, y, -z, 0.02, -0.02, 0.01),
              2 * (half_diag - 0.04), 1e-9);
  // Past the corner the pads miss it.
  EXPECT_EQ(synth::jawSpan(cube, cube.center + 0.09 * y, x, y, -z, 0.02, -0.02, 0.01),
            0.0);
  // A 4 cm sphere, pads 3 cm off its centre across the axis: they reach 2 cm from it,
  // a chord of 2·sqrt(r² − 2²); within 1 cm they touch the full diameter.
  synth::Primitive ball;
  ball.type = synth::Primitive::Type::Sphere;
  ball.size = Eigen::Vector3d(0.04, 0.04, 0.04);
  ball.center = Eigen::Vector3d(0, 0, 0.04);
  EXPECT_NEAR(
      synth::jawSpan(ball, ball.center + 0.03 * y, x, y, -z, 0.02, -0.005, 0.005),
      2 * std::sqrt(0.04 * 0.04 - 0.02 * 0.02), 1e-9);
  EXPECT_NEAR(
      synth::jawSpan(ball, ball.center + 0.008 * y, x, y, -z, 0.02, -0.005, 0.005),
      0.08, 1e-9);
  // An upright 3 cm cylinder 12 cm tall, closed along z (its height) by pads at its
  // axis, and along x by pads 2 cm off the axis: a chord of its circle.
  synth::Primitive can;
  can.type = synth::Primitive::Type::Cylinder;
  can.size = Eigen::Vector3d(0.03, 0.03, 0.12);
  can.center = Eigen::Vector3d(0, 0, 0.06);
  EXPECT_NEAR(synth::jawSpan(can, can.center, z, y, x, 0.01, -0.005, 0.005), 0.12,
              1e-9);
  EXPECT_NEAR(synth::jawSpan(can, can.center + 0.02 * y, x, y, -z, 0.0, -0.01, 0.01),
              2 * std::sqrt(0.03 * 0.03 - 0.02 * 0.02), 1e-9);
}

TEST(PlannerWidths, SyntheticGraspsAreJudgedOnTheTrueWidthUnderThePads)
{
  // An 8 x 5 x 5 cm box on the table; two top-down grasps at its centre, one closing
  // across its 8 cm, one across its 5 cm, both valid by the labels.
  synth::Scene scene;
  synth::Primitive box;
  box.type = synth::Primitive::Type::Box;
  box.size = Eigen::Vector3d(0.08, 0.05, 0.05);
  box.center = Eigen::Vector3d(0.05, 0.02, 0.025);
  scene.objects.push_back(box);
  const Eigen::Matrix3d R = synth::cameraRotation(scene);
  auto grasp = [&](const Eigen::Vector3d& closing_world) {
    Grasp g;
    g.position = R.transpose() *
                 (box.center + Eigen::Vector3d(0, 0, 0.02) - scene.camera_position);
    g.approach = R.transpose() * Eigen::Vector3d(0, 0, -1);
    g.closing = R.transpose() * closing_world;
    g.third = g.closing.cross(g.approach);
    g.insertion_m = 0.015;
    return g;
  };
  const std::vector<Grasp> grasps = {grasp(Eigen::Vector3d::UnitX()),
                                     grasp(Eigen::Vector3d::UnitY())};
  auto labelValid = [&] {
    eval::SceneScore s;
    for (std::size_t k = 0; k < grasps.size(); ++k) {
      eval::Verdict v;
      v.valid = true;
      v.object[0] = v.object[1] = v.object[2] = 2;
      s.verdicts.push_back(v);
    }
    s.valid = 2;
    s.detected = {2};
    return s;
  };
  GripperProfile jaws; // 2–7 cm
  eval::SceneScore s = labelValid();
  synth::judgeTrueWidths(scene, grasps, jaws, s);
  EXPECT_FALSE(s.verdicts[0].valid);
  EXPECT_NE(s.verdicts[0].why.find("8.0 cm"), std::string::npos) << s.verdicts[0].why;
  EXPECT_TRUE(s.verdicts[1].valid);
  EXPECT_EQ(s.valid, 1u);
  EXPECT_EQ(s.detected, std::vector<int>{2});
  // Nothing fits a hand that closes to no less than 6 cm and opens to 7.
  jaws.min_opening_m = 0.06;
  s = labelValid();
  synth::judgeTrueWidths(scene, grasps, jaws, s);
  EXPECT_EQ(s.valid, 0u);
  EXPECT_TRUE(s.detected.empty());
  // A three-finger hand keeps the labels' verdicts.
  GripperProfile three = jaws;
  three.kind = GripperProfile::Kind::ThreeFinger;
  s = labelValid();
  synth::judgeTrueWidths(scene, grasps, three, s);
  EXPECT_EQ(s.valid, 2u);
}

// Widths on the synthetic benchmark set (samples/scenes/bench, generated in-process):
// width_m against each object's true extent along the grasp's closing axis and against
// the span its pads close on, for every valid unconstrained grasp, by object kind and
// noise; and width_m is exactly (contact 1 − contact 0)·closing.
TEST(PlannerWidths, SyntheticSetWidthsAreExact)
{
  const GripperProfile free = GripperProfile::unconstrained();
  const GraspPlanner planner(PlannerParams{}, free);
  // |error| against the object's whole extent along the axis, and against the span
  // the pads close on (jawSpan).
  std::map<std::string, std::vector<double>> abs_err, pad_err;
  std::size_t faces = 0, faces_found = 0;
#ifdef EDGEGRASP_SANITIZED
  // Rendering 48 scenes in a Debug + ASan build takes over 15 minutes: there, six
  // scenes check memory safety and the exact-width identity; the accuracy bounds below
  // are asserted by the Release run.
  constexpr std::size_t kEvery = 8;
#else
  constexpr std::size_t kEvery = 1;
#endif
  const std::vector<synth::NamedScene> set = synth::benchmarkSet();
  for (std::size_t k = 0; k < set.size(); k += kEvery) {
    const synth::NamedScene& ns = set[k];
    synth::Rendering r;
    std::string error;
    ASSERT_TRUE(synth::render(ns.scene, r, error)) << ns.name << ": " << error;
    PlanResult res;
    ASSERT_TRUE(planner.plan(r.xyz, &ns.scene.camera, res, error)) << error;
    const eval::SceneScore s =
        eval::scoreScene(r.labels, r.xyz.width, r.xyz.height, res.grasps, free);
    std::vector<int> objects;
    for (const auto& v : s.verdicts)
      objects.push_back(v.valid ? v.object[0] : -1);
    for (const Grasp& g : res.grasps)
      EXPECT_NEAR(g.width_m, (g.contacts[1].point - g.contacts[0].point).dot(g.closing),
                  1e-9)
          << ns.name;
    const std::vector<synth::FacePair> pairs =
        synth::graspableFacePairs(ns.scene, r.labels, free);
    faces += pairs.size();
    faces_found += synth::facePairsFound(ns.scene, pairs, res.grasps, objects);
    for (const synth::WidthError& e :
         synth::widthErrors(ns.scene, res.grasps, objects, free)) {
      const char* kind = e.type == synth::Primitive::Type::Box        ? "box"
                         : e.type == synth::Primitive::Type::Cylinder ? "cylinder"
                                                                      : "sphere";
      const std::string key =
          std::string(kind) + (ns.scene.noise.enabled ? " noisy" : " clean");
      abs_err[key].push_back(std::fabs(e.error_m));
      pad_err[key].push_back(std::fabs(e.jaw_error_m));
    }
  }
  if (kEvery > 1)
    GTEST_SKIP() << "accuracy bounds are asserted in the Release build only (sanitizer "
                    "build: six scenes, exactness only)";
  // Graspable-face recall (every box's two face pairs, every diameter, that fit): 354
  // of 519 with the authors' 80 % approach-plane inliers, 365 since 60 % (2026-12-24),
  // which keeps pairs across a box's top and side faces (a quarter of the surface
  // between the contacts off its dominant plane); 367 since round silhouettes close
  // across the viewing ray and edge directions are line fits (2026-12-25).
  std::printf("[ metric   ] graspable faces found: %zu of %zu\n", faces_found, faces);
  EXPECT_GE(static_cast<double>(faces_found), 0.70 * static_cast<double>(faces));
  ASSERT_EQ(abs_err.size(), 6u);
  ASSERT_EQ(pad_err.size(), 6u);
  auto stats = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return std::make_pair(v[v.size() / 2], v[(v.size() * 95) / 100]);
  };
  for (const auto& kv : abs_err) {
    const auto whole = stats(kv.second), pads = stats(pad_err[kv.first]);
    std::printf("[ metric   ] width %s: %zu grasps, median |error| %.2f mm, 95th pct "
                "%.2f mm; under the pads %.2f mm, %.2f mm\n",
                kv.first.c_str(), kv.second.size(), 1e3 * whole.first,
                1e3 * whole.second, 1e3 * pads.first, 1e3 * pads.second);
    // Measured when set (2026-12-25, late), under the pads: medians 0.76–0.89 mm clean,
    // 0.53–1.69 mm noisy; 95th percentiles 2.1–4.8 mm clean, 1.6–4.3 mm noisy: issue
    // 9's 1.5 / 3 mm and 5 mm. Before the pads were rectangles on the line through both
    // contacts (they were discs about each) the boxes' 95th percentiles were 5.8 and
    // 5.5 mm; before upright cans closed on the circle their rims and sides lie on
    // (uprightContacts), the noisy cylinders' was 10.5 mm; before round silhouettes
    // closed across the viewing ray and on the diameter of the circle through both
    // arcs, the spheres' was 16.1 mm. The whole extent is wider than what the pads
    // touch on grasps across a box's corner region or a cylinder off its axis: medians
    // 0.6–2.0 mm, 95th percentiles 1.7–14.7 mm.
    const bool noisy = kv.first.find("noisy") != std::string::npos;
    EXPECT_LE(pads.first, noisy ? 0.0025 : 0.0015) << kv.first;
    EXPECT_LE(pads.second, 0.005) << kv.first;
    EXPECT_LE(whole.first, 0.0035) << kv.first;
    EXPECT_LE(whole.second, 0.025) << kv.first;
  }
}
