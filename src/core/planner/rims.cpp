// Rim pinches: the jaws straddle the wall of an open container at its rim, where the
// camera sees the wall's inside (planner_stages.h, rimPinch).
#include "frame_access.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/planner_stages.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;
using detail::kDeg;
using detail::roundPx;
using detail::validAt;

namespace {

// Points nearer than this (m) are not pinched (a camera pressed against something).
constexpr double kMinDepth = 0.05;

Eigen::Vector3d
pointAt(const OrganizedXYZ& xyz, std::size_t i)
{
  return Eigen::Vector3d(xyz.x[i], xyz.y[i], xyz.z[i]);
}

Eigen::Vector2d
project(const CameraIntrinsics& k, const Eigen::Vector3d& p)
{
  return Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
}

double
median(std::vector<double> v)
{
  const std::size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The rim: the segment's points one pixel in from the edge (the edge pixel itself when
// that one has no depth), in segment order, with their pixels.
void
rimPoints(const OrganizedXYZ& xyz, const Segment& s, std::vector<Eigen::Vector3d>& pts,
          std::vector<Eigen::Vector2i>& px)
{
  const int du = roundPx(s.normal.x()), dv = roundPx(s.normal.y());
  for (const int i : s.pixels) {
    const int u = i % xyz.width, v = i / xyz.width;
    for (const Eigen::Vector2i& q :
         {Eigen::Vector2i(u + du, v + dv), Eigen::Vector2i(u, v)})
      if (validAt(xyz, q.x(), q.y())) {
        pts.push_back(
            pointAt(xyz, static_cast<std::size_t>(q.y()) * xyz.width + q.x()));
        px.push_back(q);
        break;
      }
  }
}

// The wall's inside under the pad: points within half a pad of the rim's centre along
// it, 0 < inward <= reach, from the rim's height down to `depth` below it.
std::vector<Eigen::Vector3d>
wallPoints(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
           const SupportPlane& support, const Eigen::Vector3d& centre,
           double rim_height, const Eigen::Vector3d& along,
           const Eigen::Vector3d& inward, double half_pad, double reach, double depth)
{
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector2d c = project(camera, centre);
  const int r =
      static_cast<int>(std::ceil(std::max(reach, half_pad) *
                                 std::max(camera.fx, camera.fy) / centre.z())) +
      2;
  const int u0 = std::max(0, roundPx(c.x()) - r),
            u1 = std::min(xyz.width - 1, roundPx(c.x()) + r);
  const int v0 = std::max(0, roundPx(c.y()) - r),
            v1 = std::min(xyz.height - 1, roundPx(c.y()) + r);
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i))
        continue;
      const Eigen::Vector3d q = pointAt(xyz, i);
      const Eigen::Vector3d d = q - centre;
      const double y = d.dot(inward), below = rim_height - support.distance(q);
      if (std::fabs(d.dot(along)) <= half_pad && y > 0 && y <= reach && below >= 0 &&
          below <= depth)
        out.push_back(q);
    }
  return out;
}

// Walks from the rim's centre along the object side `n` (image). A container's inside:
// within `reach` inward, crossing no depth edge (a few missing pixels are stepped
// over), the surface drops more than `depth` below the rim; then, within `span` inward,
// it rises again to within `depth` of the rim's height (missing depth is passed:
// insides have holes). A visible surface that rises as it comes toward the camera faces
// away from it and up: the inside of a hollow, here its other wall. Or the rise lies
// across a depth edge to a nearer surface (its far side, DD_OCCLUDED, met first, or its
// near side nearer than the surface before it: a deep container's near rim hides its
// inside), but not after the walk ran along the support
// for kOnSupport: then it left the object (the drop was a solid's side or step) and the
// edge is another object's. An edge to a farther surface (its near side, DD, met
// first, no nearer), or a surface more than `reach` outward of the rim, is the walk
// leaving the object over its silhouette: no cavity.
bool
enclosedCavity(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
               const CameraIntrinsics& camera, const SupportPlane& support,
               const SceneParams& scene, const Eigen::Vector2f& n,
               const Eigen::Vector3d& centre, double rim_height, double reach,
               double span, double depth, const Eigen::Vector3d& inward)
{
  constexpr int kMaxGap = 2, kFirstEdgeFree = 3;
  constexpr double kOnSupport = 0.015, kJump = 0.02; // kJump: the DD test's ratio
  const Eigen::Vector2d c = project(camera, centre);
  const int steps =
      static_cast<int>(std::ceil(3.0 * span * camera.fx / centre.z())) + 3;
  bool dropped = false, left_object = false, nearer_ahead = false;
  int gap = 0;
  double on_support = 0, last_z = centre.z(); // last_z: the last pixel off any edge
  for (int k = 1; k <= steps; ++k) {
    const int u = roundPx(c.x() + k * n.x()), v = roundPx(c.y() + k * n.y());
    if (u < 0 || v < 0 || u >= xyz.width || v >= xyz.height)
      return false;
    if (!validAt(xyz, u, v)) {
      if (!dropped && ++gap > kMaxGap)
        return false;
      continue;
    }
    gap = 0;
    const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
    const Eigen::Vector3d q = pointAt(xyz, i);
    const double y = (q - centre).dot(inward), below = rim_height - support.distance(q);
    if (!dropped) {
      if (k > kFirstEdgeFree && (labels[i] & (EDGE_DD | EDGE_DD_OCCLUDED)))
        return false;
      last_z = q.z();
      if (std::fabs(y) > reach)
        return false;
      dropped = below > depth;
      continue;
    }
    if (y > span || y < -reach)
      return false;
    // Into a depth jump: its far side (DD_OCCLUDED) first, or its near side (DD) nearer
    // by a jump than the last pixel off the edge (a jump across missing depth labels no
    // far side), and a nearer surface lies ahead; its near side first and no nearer,
    // the walk leaves this surface for a farther one.
    const std::uint32_t edge = labels[i] & (EDGE_DD | EDGE_DD_OCCLUDED);
    if (edge) {
      nearer_ahead |= (edge & EDGE_DD_OCCLUDED) || q.z() < (1.0 - kJump) * last_z;
      if (!nearer_ahead || left_object)
        return false;
      continue;
    }
    nearer_ahead = false;
    last_z = q.z();
    if (below <= depth)
      return true;
    if (std::fabs(support.distance(q)) <= supportTolerance(q, scene)) {
      on_support += q.z() / camera.fx;
      left_object |= on_support > kOnSupport;
    }
    else
      on_support = 0;
  }
  return false;
}

// Least squares y = a + b·below over the wall points: b is how far the wall moves
// inward per metre down; rms the residual.
bool
wallLean(const std::vector<Eigen::Vector3d>& wall, const Eigen::Vector3d& centre,
         const Eigen::Vector3d& inward, const SupportPlane& support, double rim_height,
         double& b, double& rms)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(wall.size());
  for (const Eigen::Vector3d& q : wall) {
    const double x = rim_height - support.distance(q), y = (q - centre).dot(inward);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double var = sxx - sx * sx / n;
  if (!(var > 1e-8)) // the points span under 0.1 mm in depth: no lean to tell
    return false;
  b = (sxy - sx * sy / n) / var;
  const double a = (sy - b * sx) / n;
  double ss = 0;
  for (const Eigen::Vector3d& q : wall) {
    const double x = rim_height - support.distance(q), y = (q - centre).dot(inward);
    ss += (y - a - b * x) * (y - a - b * x);
  }
  rms = std::sqrt(ss / n);
  return true;
}

// The principal axes of `pts` (columns, by increasing spread): the last runs along
// them, the first is the normal of the plane fitted to them.
Eigen::Matrix3d
principalAxes(const std::vector<Eigen::Vector3d>& pts)
{
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : pts)
    mean += q;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& q : pts)
    cov += (q - mean) * (q - mean).transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
}

// The angle (degrees) between `axis` and the normal of the plane fitted to `pts`.
double
angleToNormal(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& axis)
{
  return std::acos(detail::clamp01(std::fabs(principalAxes(pts).col(0).dot(axis)))) /
         kDeg;
}

// Whether the camera sees past the inner jaw: samples over its pad face (across the
// pad, and from the contacts down to the profile's insertion), at the jaws' closing
// opening; a sample is seen free when the surface its pixel sees lies behind it along
// the ray. Two thirds of them must be: where depth is missing (a hole in a stereo
// frame), the space is not known to be free.
bool
innerJawSeenFree(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                 const GripperProfile& gripper, const Grasp& g)
{
  const double y =
      0.5 * g.width_m + gripper.clearance_m + 0.5 * gripper.finger_thickness_m;
  int seen = 0, total = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = 0; b <= 2; ++b) {
      const Eigen::Vector3d q = g.position + y * g.closing +
                                (0.4 * a * gripper.finger_width_m) * g.third +
                                (0.5 * b * gripper.finger_insertion_m) * g.approach;
      ++total;
      if (!(q.z() > 0))
        continue;
      const Eigen::Vector2d px = project(camera, q);
      const int u = roundPx(px.x()), v = roundPx(px.y());
      if (validAt(xyz, u, v) &&
          xyz.z[static_cast<std::size_t>(v) * xyz.width + u] > q.z())
        ++seen;
    }
  return 3 * seen >= 2 * total;
}

} // namespace

namespace {

// The rim's part under the pad, around the segment's middle: its centre, its direction
// in the support plane (the segment points' principal axis), its median height above
// the support, its first and last pixels and its extent along it.
struct RimSpan {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), along = Eigen::Vector3d::Zero();
  double height = 0, extent = 0;
  Eigen::Vector2i px0 = Eigen::Vector2i::Zero(), px1 = Eigen::Vector2i::Zero();
};

bool
rimSpan(const OrganizedXYZ& xyz, const Segment& s, const SupportPlane& support,
        double half_pad, RimSpan& out)
{
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector2i> px;
  rimPoints(xyz, s, pts, px);
  if (pts.size() < 3)
    return false;
  const Eigen::Vector3d& up = support.normal;
  out.along = principalAxes(pts).col(2);
  out.along -= out.along.dot(up) * up;
  if (!(out.along.norm() > 0.5))
    return false; // the rim runs along the support's normal: a wall's side, no rim
  out.along.normalize();
  const Eigen::Vector3d mid = pts[pts.size() / 2];
  std::vector<double> heights;
  out.centre = Eigen::Vector3d::Zero();
  double lo = 1e9, hi = -1e9;
  bool first = true;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const double x = (pts[k] - mid).dot(out.along);
    if (std::fabs(x) > half_pad)
      continue;
    out.centre += pts[k];
    heights.push_back(support.distance(pts[k]));
    if (first)
      out.px0 = px[k];
    out.px1 = px[k];
    first = false;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (heights.size() < 3)
    return false;
  out.centre /= static_cast<double>(heights.size());
  out.height = median(heights);
  out.extent = hi - lo;
  return true;
}

// Where a jaw closing from inside first touches the wall: the 90th percentile of the
// wall points along `closing` from c0, at least a pixel's footprint; `down` the wall
// band's middle depth along `approach` (the pad presses on all of it; the middle is
// where the wall is seen, a few pixels inside the rim).
double
wallWidth(const std::vector<Eigen::Vector3d>& wall, const Eigen::Vector3d& c0,
          const Eigen::Vector3d& closing, const Eigen::Vector3d& approach,
          double pixel_m, double& down)
{
  std::vector<double> reach, depth;
  reach.reserve(wall.size());
  depth.reserve(wall.size());
  for (const Eigen::Vector3d& q : wall) {
    reach.push_back((q - c0).dot(closing));
    depth.push_back((q - c0).dot(approach));
  }
  const std::size_t at = (reach.size() * 9) / 10;
  std::nth_element(reach.begin(), reach.begin() + static_cast<long>(at), reach.end());
  down = std::max(0.0, median(depth));
  return std::max(reach[at], pixel_m);
}

// The grasp of a rim pinch: contacts c0 (the rim, on segment s) and c1 (the wall, on no
// edge), the frame, the pre-grasp; the measurements but the friction angle.
void
poseRim(const Eigen::Vector3d& c0, const Eigen::Vector3d& c1,
        const Eigen::Vector3d& approach, const Eigen::Vector3d& closing,
        const RimSpan& rim, double half_pad, const Segment& s, const OrganizedXYZ& xyz,
        const CameraIntrinsics& camera, const GripperProfile& gripper, Grasp& g)
{
  g.position = 0.5 * (c0 + c1);
  g.approach = approach;
  g.closing = closing;
  g.third = closing.cross(approach);
  g.orientation = detail::frameRotation(g.third, g.closing, g.approach);
  g.width_m = (c1 - c0).dot(closing);
  g.pregrasp_position = g.position - gripper.pregrasp_backoff_m * approach;
  Contact& outer = g.contacts[0];
  outer.point = c0;
  outer.pixel = project(camera, c0);
  outer.pixel_segment << rim.px0.x(), rim.px0.y(), rim.px1.x(), rim.px1.y();
  outer.edge_type = EDGE_DD;
  outer.segment_id = s.id;
  Contact& inner = g.contacts[1];
  inner.point = c1;
  inner.pixel = project(camera, c1);
  const Eigen::Vector2d e0 = project(camera, c1 - half_pad * rim.along),
                        e1 = project(camera, c1 + half_pad * rim.along);
  inner.pixel_segment << e0.x(), e0.y(), e1.x(), e1.y();
  inner.edge_type = EDGE_NONE;
  inner.segment_id = -1;
  const double rim_length = detail::segmentLength3d(xyz, s);
  g.segment_length_m = {rim_length, rim_length};
  g.overlap_m = rim.extent;
  g.plane_inlier_ratio = 1.0;
  g.approach_angle_deg =
      std::acos(detail::clamp01(approach.dot(g.position.normalized()))) / kDeg;
}

} // namespace

Rim
rimPinch(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
         const Segment& s, const SupportPlane& support, const SceneParams& scene,
         const CameraIntrinsics& camera, const GripperProfile& gripper,
         const RimParams& p, double friction_deg, Grasp& g)
{
  if (!p.enabled || !support.found || gripper.threeFinger() || s.edge_type != EDGE_DD ||
      !s.has_side || s.pixels.size() < 3)
    return Rim::None;
  const double half_pad = 0.5 * gripper.finger_width_m;
  RimSpan rim;
  if (!rimSpan(xyz, s, support, half_pad, rim) || rim.height < p.min_height_m ||
      !(rim.centre.z() > kMinDepth))
    return Rim::None;
  const Eigen::Vector3d& up = support.normal;
  const Eigen::Vector3d& centre = rim.centre;
  // The camera looks down on the rim: from beside it (a box's top edge seen from the
  // side) the space behind the edge is the object itself, hidden.
  if (-centre.normalized().dot(up) < std::sin(p.min_view_elevation_deg * kDeg))
    return Rim::None;
  // Inward: across the rim in the support plane, toward the object side in the image;
  // an enclosed hollow there.
  Eigen::Vector3d inward = up.cross(rim.along).normalized();
  if ((project(camera, centre + 0.01 * inward) - project(camera, centre))
          .dot(s.normal.cast<double>()) < 0)
    inward = -inward;
  const double depth = gripper.finger_insertion_m;
  if (!enclosedCavity(xyz, labels, camera, support, scene, s.normal, centre, rim.height,
                      p.wall_reach_m, p.max_opening_m, depth, inward))
    return Rim::None;
  // The wall's inside under the pad, from the rim down to the pads' reach, and its
  // lean.
  const std::vector<Eigen::Vector3d> wall =
      wallPoints(xyz, camera, support, centre, rim.height, rim.along, inward, half_pad,
                 p.wall_reach_m, depth);
  constexpr std::size_t kMinWall = 5;
  double lean = 0, rms = 0;
  if (wall.size() < kMinWall ||
      !wallLean(wall, centre, inward, support, rim.height, lean, rms))
    return Rim::None;
  const double theta = std::atan(lean);
  if (std::fabs(theta) > p.max_lean_deg * kDeg)
    return Rim::None;
  // The hand leans with the wall: approach down along it, closing inward across it.
  const Eigen::Vector3d approach = -std::cos(theta) * up + std::sin(theta) * inward;
  const Eigen::Vector3d closing = std::cos(theta) * inward + std::sin(theta) * up;
  const Eigen::Vector3d c0 =
      centre - detail::silhouetteShift(centre.z(), closing, camera.fx) * closing;
  double down = 0;
  const double width =
      wallWidth(wall, c0, closing, approach, centre.z() / camera.fx, down);
  g = Grasp{};
  g.friction_angle_deg = angleToNormal(wall, closing);
  if (g.friction_angle_deg > friction_deg)
    return Rim::None; // not a wall the closing axis pushes across
  poseRim(c0, c0 + width * closing + down * approach, approach, closing, rim, half_pad,
          s, xyz, camera, gripper, g);
  g.plane_rms_m = rms;
  if (!innerJawSeenFree(xyz, camera, gripper, g))
    return Rim::None;
  if (!(width >= gripper.min_opening_m && width <= gripper.maxObjectWidth()))
    return Rim::Width;
  return Rim::Posed;
}

} // namespace stages
} // namespace edgegrasp
