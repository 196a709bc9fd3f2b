// Rim pinches on a ray-cast bowl: a hemispherical shell standing open on a table.
// The pinches are on its far and side rims: on the near rim the camera sees the wall's
// outside drop to the table, no hollow.
#include "test_util.h"

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/shipped_profiles.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace edgegrasp;

namespace {

// World: z up, the table at z = 0. The bowl: the lower half of a spherical shell of
// outer radius R and wall t, its centre at height R (its rim R above the table), or a
// solid box of the bowl's size; seen from `distance` at `elevation_deg` above the
// table, looking at the rim's centre.
struct BowlScene {
  double radius = 0.06, wall = 0.004;
  /** Instead of the bowl a solid box, `box_half` its half extents (x, y) and height. */
  bool solid_box = false;
  Eigen::Vector3d box_half = Eigen::Vector3d(0.06, 0.06, 0.06);
  double distance = 0.7, elevation_deg = 45.0;
  /** Depth on every other pixel of the inside, in a checkerboard (a stereo frame's
   * holes): a walk down the wall steps over the gaps, but half of what lies past the
   * inner jaw is unseen. */
  bool hide_inside = false;
};

struct Cast {
  filters::OrganizedXYZ xyz;
  std::vector<std::uint32_t> labels; // mOSD scheme: 1 table, 20 the bowl
  Eigen::Matrix3d R;                 // camera -> world
  Eigen::Vector3d eye;
};

bool
insideBowl(const BowlScene& s, const Eigen::Vector3d& p)
{
  const Eigen::Vector3d c(0, 0, s.radius);
  if (s.solid_box)
    return std::fabs(p.x()) <= s.box_half.x() && std::fabs(p.y()) <= s.box_half.y() &&
           p.z() >= 0 && p.z() <= s.box_half.z();
  const double r = (p - c).norm();
  return p.z() <= c.z() && r <= s.radius && r >= s.radius - s.wall;
}

// First entry into the bowl's solid along eye + t·d, t in (0, t_max): from the
// surfaces' crossings, the first at which the ray enters it.
double
hitBowl(const BowlScene& s, const Eigen::Vector3d& eye, const Eigen::Vector3d& d,
        double t_max)
{
  std::vector<double> ts;
  const Eigen::Vector3d c(0, 0, s.radius);
  for (const double r : {s.radius, s.radius - s.wall}) {
    const Eigen::Vector3d o = eye - c;
    const double b = o.dot(d), q = o.squaredNorm() - r * r, disc = b * b - q;
    if (disc >= 0)
      for (const double sign : {-1.0, 1.0})
        ts.push_back(-b + sign * std::sqrt(disc));
  }
  for (int axis = 0; axis < 3; ++axis)
    if (std::fabs(d[axis]) > 1e-12)
      for (const double face : {-s.box_half[axis], 0.0, s.box_half[axis], s.radius})
        ts.push_back((face - eye[axis]) / d[axis]);
  std::sort(ts.begin(), ts.end());
  for (const double t : ts)
    if (t > 1e-6 && t < t_max && insideBowl(s, eye + (t + 1e-7) * d) &&
        !insideBowl(s, eye + (t - 1e-7) * d))
      return t;
  return t_max;
}

Cast
castBowl(const BowlScene& s, const CameraIntrinsics& k)
{
  Cast out;
  const double e = s.elevation_deg * M_PI / 180.0;
  const Eigen::Vector3d target(0, 0, s.solid_box ? s.box_half.z() : s.radius);
  out.eye = target + s.distance * Eigen::Vector3d(0, -std::cos(e), std::sin(e));
  const Eigen::Vector3d f = (target - out.eye).normalized();
  const Eigen::Vector3d x = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = f.cross(x);
  out.R.col(0) = x;
  out.R.col(1) = y;
  out.R.col(2) = f;
  out.xyz.resize(k.width, k.height);
  out.labels.assign(out.xyz.size(), 0);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d dc =
          Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      const Eigen::Vector3d d = out.R * dc;
      const double t_table = d.z() < 0 ? -out.eye.z() / d.z() : 1e9;
      const double t_bowl = hitBowl(s, out.eye, d, t_table);
      const double t = std::min(t_table, t_bowl);
      if (!(t < 10.0))
        continue;
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const Eigen::Vector3d p = out.eye + t * d;
      const bool bowl = t_bowl < t_table;
      if (s.hide_inside && bowl && !s.solid_box && (u + v) % 2 == 1 &&
          (p - Eigen::Vector3d(0, 0, s.radius)).norm() < s.radius - s.wall + 1e-4)
        continue;
      const Eigen::Vector3d pc = t * dc;
      out.xyz.x[i] = static_cast<float>(pc.x());
      out.xyz.y[i] = static_cast<float>(pc.y());
      out.xyz.z[i] = static_cast<float>(pc.z());
      out.labels[i] = bowl ? 20u : 1u;
    }
  return out;
}

std::vector<const Grasp*>
rimPinches(const PlanResult& r)
{
  std::vector<const Grasp*> out;
  for (const Grasp& g : r.grasps)
    if (g.contacts[1].edge_type == filters::EDGE_NONE)
      out.push_back(&g);
  return out;
}

class RimPinch : public ::testing::Test {
protected:
  void
  plan(const BowlScene& s)
  {
    cast_ = castBowl(s, camera_);
    std::string error;
    const GraspPlanner planner(params_, robotiq_);
    ASSERT_TRUE(planner.plan(cast_.xyz, &camera_, result_, error)) << error;
  }
  Eigen::Vector3d
  world(const Eigen::Vector3d& pc) const
  {
    return cast_.R * pc + cast_.eye;
  }

  CameraIntrinsics camera_ = CameraIntrinsics::kinectV1();
  GripperProfile robotiq_ = io::gripperByNameOrPath("robotiq_2f85");
  PlannerParams params_;
  Cast cast_;
  PlanResult result_;
};

} // namespace

// A 12 cm bowl is wider than the 8.5 cm hand: the jaws can take it only by its wall, on
// its far and side rims, where the camera sees the wall's inside (contact 0 outside,
// closing toward the bowl's axis).
TEST_F(RimPinch, ABowlWiderThanTheHandIsPinchedAtItsRim)
{
  BowlScene s;
  plan(s);
  const std::vector<const Grasp*> rims = rimPinches(result_);
  ASSERT_FALSE(rims.empty()) << result_.stats.reason();
  int far_rim = 0;
  for (const Grasp* g : rims) {
    const Eigen::Vector3d c0 = world(g->contacts[0].point),
                          c1 = world(g->contacts[1].point);
    const double r0 = std::hypot(c0.x(), c0.y()), r1 = std::hypot(c1.x(), c1.y());
    // The contacts straddle the 4 mm wall at the rim, the jaws closing on it.
    EXPECT_GE(std::min(r0, r1), s.radius - s.wall - 0.003);
    EXPECT_LE(std::max(r0, r1), s.radius + 0.002);
    EXPECT_NEAR(c0.z(), s.radius, 0.004);
    EXPECT_LE(c1.z(), c0.z() + 1e-3);
    EXPECT_GT(g->width_m, 0.001);
    EXPECT_LT(g->width_m, 0.008);
    EXPECT_NEAR((g->contacts[1].point - g->contacts[0].point).dot(g->closing),
                g->width_m, 1e-9);
    // The hand comes down along the wall (near vertical at a hemisphere's rim) and
    // closes across it.
    EXPECT_NEAR(g->approach.dot(g->closing), 0.0, 1e-9);
    EXPECT_LT((g->third - g->closing.cross(g->approach)).norm(), 1e-9);
    const Eigen::Matrix3d rot = g->orientation.toRotationMatrix();
    EXPECT_LT((rot.col(0) - g->third).norm(), 1e-6);
    EXPECT_LT((rot.col(1) - g->closing).norm(), 1e-6);
    EXPECT_LT((rot.col(2) - g->approach).norm(), 1e-6);
    const Eigen::Vector3d a = cast_.R * g->approach, y = cast_.R * g->closing;
    EXPECT_LT(std::acos(-a.z()) * 180 / M_PI, 25.0);
    // Below its rim a hemisphere's wall curves toward the axis: the hand leans in, not
    // out.
    EXPECT_GE(-a.head<2>().dot(c0.head<2>().normalized()), -0.01);
    EXPECT_GT(std::fabs(y.head<2>().dot(c0.head<2>().normalized())), 0.9);
    EXPECT_LT(y.head<2>().dot(c0.head<2>()), 0.0);
    EXPECT_LT(r1, r0);
    far_rim += c0.y() > 0;
    EXPECT_EQ(g->contacts[0].edge_type, filters::EDGE_DD);
    EXPECT_EQ(g->contacts[1].edge_type, filters::EDGE_NONE);
    EXPECT_EQ(g->contacts[1].segment_id, -1);
    EXPECT_GE(g->insertion_m, robotiq_.finger_insertion_m);
    // The judge (METHOD.md) takes both contacts for the bowl's.
    const eval::Verdict v =
        eval::judge(cast_.labels, cast_.xyz.width, cast_.xyz.height, *g, robotiq_);
    EXPECT_TRUE(v.valid) << v.why;
  }
  EXPECT_GT(far_rim, 0);
}

TEST_F(RimPinch, ASolidBoxHasNoRim)
{
  BowlScene s;
  s.solid_box = true;
  plan(s);
  EXPECT_TRUE(rimPinches(result_).empty());
}

// A slab 1.5 cm thick: past its top edge the surface drops (its front face) within the
// wall's reach, but does not rise again before the table: a step, not a hollow.
TEST_F(RimPinch, AThinSlabIsNoContainer)
{
  BowlScene s;
  s.solid_box = true;
  s.box_half = Eigen::Vector3d(0.06, 0.0075, 0.08);
  plan(s);
  EXPECT_TRUE(rimPinches(result_).empty());
}

// Where the inside has no depth (a hole in a stereo frame), nothing says the inner jaw
// has room: no pinch (the walk down the wall steps over the checkerboard's gaps; the
// inner jaw's samples do not see past it).
TEST_F(RimPinch, AnUnseenInsideIsNoRoomForTheInnerJaw)
{
  BowlScene s;
  s.hide_inside = true;
  plan(s);
  EXPECT_TRUE(rimPinches(result_).empty());
}

// Seen from nearly level, the space behind a rim could be the object itself.
TEST_F(RimPinch, NoPinchWhenTheCameraDoesNotLookDownOnTheRim)
{
  BowlScene s;
  s.elevation_deg = 15.0;
  plan(s);
  EXPECT_TRUE(rimPinches(result_).empty());
  params_.rims.min_view_elevation_deg = 10.0;
  plan(s);
  EXPECT_FALSE(rimPinches(result_).empty());
}

TEST_F(RimPinch, OffOrWithAThreeFingerHandNone)
{
  BowlScene s;
  params_.rims.enabled = false;
  plan(s);
  EXPECT_TRUE(rimPinches(result_).empty());
  params_.rims.enabled = true;
  robotiq_ = io::gripperByNameOrPath("three_finger_opposed");
  plan(s);
  EXPECT_TRUE(rimPinches(result_).empty());
}

TEST(RimParams, BadValuesNameTheField)
{
  PlannerParams p;
  EXPECT_TRUE(p.validate().empty());
  p.rims.min_height_m = 0;
  EXPECT_NE(p.validate().find("rims.min_height_m"), std::string::npos);
  p = PlannerParams{};
  p.rims.wall_reach_m = 0.5;
  EXPECT_NE(p.validate().find("rims.wall_reach_m"), std::string::npos);
  p = PlannerParams{};
  p.rims.max_lean_deg = 90;
  EXPECT_NE(p.validate().find("rims.max_lean_deg"), std::string::npos);
  p = PlannerParams{};
  p.rims.min_view_elevation_deg = -1;
  EXPECT_NE(p.validate().find("rims.min_view_elevation_deg"), std::string::npos);
}
