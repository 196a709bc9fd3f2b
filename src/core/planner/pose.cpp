// The 6D grasp pose (METHOD step 11): frame from the contacts and the approach plane.
#include "frame_access.h"

#include <edgegrasp/planner_stages.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;
using detail::clamp01;
using detail::kDeg;
using detail::pointAt;

using detail::segmentLength3d;

namespace {

// Nine in ten points within max(3 mm, 5 % of its length) of the chord from the first
// to the last: an edge, not an arc (mixed and noisy pixels may stray).
bool
isStraight(const std::vector<Eigen::Vector3d>& pts)
{
  const Eigen::Vector3d a = pts.front(), d = pts.back() - pts.front();
  const double len = d.norm();
  const Eigen::Vector3d u = d / len;
  const double tol = std::max(0.003, 0.05 * len);
  std::size_t off = 0;
  for (const auto& q : pts) {
    const Eigen::Vector3d w = q - a;
    off += (w - w.dot(u) * u).norm() > tol;
  }
  return 10 * off <= pts.size();
}

// A region that may be an arc: at least `min_points` points, its ends apart, and not
// straight by isStraight.
bool
isArc(const std::vector<Eigen::Vector3d>& pts, std::size_t min_points)
{
  return pts.size() >= min_points && (pts.back() - pts.front()).norm() >= 1e-6 &&
         !isStraight(pts);
}

// The edge's 3D direction along a region (unit, oriented from its first point to its
// last): the principal axis of the middle half of its points (they are ordered along
// the segment), fitted again, twice, to all its points within `band` of that line, when
// those are at least `share` of them. A region that runs past a box's corner onto the
// next edge has its last few points bent off the line, and its first to last point
// leans toward that edge by up to 45 deg; the line through the rest keeps the edge's
// direction, and it carries less of the sensor's noise than two end points. Otherwise
// (a region bent more than that, as a long arc; or band 0) first to last point. A
// shallow arc within the band takes the line, which on a symmetric arc is its chord's
// direction.
Eigen::Vector3d
edgeDirection(const std::vector<Eigen::Vector3d>& pts, double band, double share)
{
  const Eigen::Vector3d chord = pts.back() - pts.front();
  const std::size_t n = pts.size();
  if (!(band > 0) || n < 4 || chord.norm() < 1e-9)
    return chord.normalized();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::Zero();
  auto near = [&](const Eigen::Vector3d& q) {
    const Eigen::Vector3d w = q - centre;
    return (w - w.dot(axis) * axis).norm() <= band;
  };
  for (int fit = 0; fit < 3; ++fit) {
    // The middle half first, then the points near the last line.
    auto use = [&](std::size_t k) {
      return fit == 0 ? (k >= n / 4 && k < n - n / 4) : near(pts[k]);
    };
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (use(k)) {
        m += pts[k];
        ++used;
      }
    if (used < 2)
      return chord.normalized();
    m /= static_cast<double>(used);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < n; ++k)
      if (use(k))
        cov += (pts[k] - m) * (pts[k] - m).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    axis = eig.eigenvectors().col(2);
    centre = m;
  }
  const std::size_t kept =
      static_cast<std::size_t>(std::count_if(pts.begin(), pts.end(), near));
  if (static_cast<double>(kept) < share * static_cast<double>(n))
    return chord.normalized();
  return axis.dot(chord) < 0 ? Eigen::Vector3d(-axis) : axis;
}

// A circle in a plane: centre, radius, from an algebraic least-squares fit.
struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;

  // RMS distance of the points from the circle.
  double
  rms(const std::array<std::vector<Eigen::Vector2d>, 2>& p) const
  {
    double sq = 0;
    std::size_t n = 0;
    for (const auto& pk : p)
      for (const Eigen::Vector2d& q : pk) {
        const double e = (q - centre).norm() - radius;
        sq += e * e;
        ++n;
      }
    return n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  }

  // How much of the circle the points cover, in 5 deg steps (deg).
  double
  coverageDeg(const std::array<std::vector<Eigen::Vector2d>, 2>& p) const
  {
    std::array<bool, 72> seen{};
    for (const auto& pk : p)
      for (const Eigen::Vector2d& q : pk) {
        const double a = std::atan2(q.y() - centre.y(), q.x() - centre.x()) / kDeg;
        seen[static_cast<std::size_t>(std::clamp((a + 180.0) / 5.0, 0.0, 71.0))] = true;
      }
    return 5.0 * static_cast<double>(std::count(seen.begin(), seen.end(), true));
  }

  // One set on either side of the centre along x (the axis), set 0 first: each mean at
  // least half a radius from it.
  bool
  onBothSides(const std::array<std::vector<Eigen::Vector2d>, 2>& p) const
  {
    for (int k = 0; k < 2; ++k) {
      if (p[k].empty())
        return false;
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& q : p[k])
        m += q;
      m /= static_cast<double>(p[k].size());
      if ((k == 0 ? -1.0 : 1.0) * (m.x() - centre.x()) < 0.5 * radius)
        return false;
    }
    return true;
  }

  // Each region's centre onto the diameter along x (u in 3D; v across it), at centre ∓
  // radius, a DD contact one pixel's footprint further out; the rest of each centre
  // (along u × v) unchanged, and its pixel following it.
  void
  place(std::array<ContactRegion, 2>& r, const Eigen::Vector3d& u,
        const Eigen::Vector3d& v, const Eigen::Vector3d& closing,
        const std::array<bool, 2>& dd, const CameraIntrinsics& camera) const
  {
    for (int k = 0; k < 2; ++k) {
      const double side = k == 0 ? -1.0 : 1.0;
      double at_u = centre.x() + side * radius;
      if (dd[k])
        at_u += side * detail::silhouetteShift(r[k].centre.z(), closing, camera.fx);
      Eigen::Vector3d& q = r[k].centre;
      q += (at_u - q.dot(u)) * u + (centre.y() - q.dot(v)) * v;
      if (q.z() > 1e-6)
        r[k].centre_px = Eigen::Vector2d(camera.fx * q.x() / q.z() + camera.cx,
                                         camera.fy * q.y() / q.z() + camera.cy);
    }
  }
};

// Algebraic circle fit (x² + y² + D x + E y + F = 0, least squares, about the points'
// mean) to both sets together; false when it has no real radius.
bool
fitCircle(const std::array<std::vector<Eigen::Vector2d>, 2>& p, Circle& out)
{
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (const auto& pk : p)
    for (const Eigen::Vector2d& q : pk) {
      mean += q;
      ++n;
    }
  if (n < 3)
    return false;
  mean /= static_cast<double>(n);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& pk : p)
    for (const Eigen::Vector2d& q0 : pk) {
      const Eigen::Vector2d q = q0 - mean;
      const Eigen::Vector3d row(q.x(), q.y(), 1.0);
      A += row * row.transpose();
      b -= row * q.squaredNorm();
    }
  const Eigen::Vector3d sol = A.ldlt().solve(b);
  const Eigen::Vector2d c(-0.5 * sol.x(), -0.5 * sol.y());
  const double r2 = c.squaredNorm() - sol.z();
  if (!sol.allFinite() || !(r2 > 0))
    return false;
  out.centre = mean + c;
  out.radius = std::sqrt(r2);
  return true;
}

} // namespace

bool
closingAxis(const std::array<ContactRegion, 2>& r, const ApproachPlane& plane,
            const ContactParams& params, double angle_limit_deg,
            Eigen::Vector3d& closing)
{
  const Eigen::Vector3d& n = plane.normal;
  const Eigen::Vector3d across = r[1].centre - r[0].centre;
  // Mean edge direction, each region's run (first to last point) oriented alike.
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  Eigen::Vector3d dirs[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  bool straight[2] = {false, false};
  for (int k = 0; k < 2; ++k) {
    const ContactRegion& rr = r[k];
    if (rr.points.size() < 2)
      continue;
    Eigen::Vector3d d =
        (rr.points.back() - rr.points.front()).norm() *
        edgeDirection(rr.points, params.edge_line_band_m, params.edge_line_min_share);
    if (e.dot(d) < 0)
      d = -d;
    e += d;
    dirs[k] = d;
    straight[k] = params.min_straight_length_m > 0 &&
                  d.norm() >= params.min_straight_length_m && isStraight(rr.points);
  }
  if (straight[0] && straight[1] &&
      std::fabs(dirs[0].normalized().dot(dirs[1].normalized())) <
          std::cos(std::min(90.0, 2 * angle_limit_deg) * kDeg))
    return false;
  e -= e.dot(n) * n;
  Eigen::Vector3d c;
  if (e.norm() > 1e-3) {
    c = n.cross(e.normalized());
    if (c.dot(across) < 0)
      c = -c;
  }
  else
    c = across - across.dot(n) * n; // no edge direction (point-like regions)
  // The axis must point across the pair: contacts one behind the other along the
  // approach, or an axis that mostly runs along the edges, give no grasp.
  const Eigen::Vector3d in_plane = across - across.dot(n) * n;
  if (c.norm() < 1e-9 || in_plane.norm() < 0.3 * across.norm())
    return false;
  closing = c.normalized();
  return closing.dot(in_plane.normalized()) > 0.5;
}

bool
silhouetteClosing(const std::array<ContactRegion, 2>& r, const Eigen::Vector3d& closing,
                  Eigen::Vector3d& across_ray)
{
  for (const ContactRegion& rr : r)
    if (!isArc(rr.points, 3))
      return false;
  const Eigen::Vector3d ray = (r[0].centre + r[1].centre).normalized();
  const Eigen::Vector3d c = closing - closing.dot(ray) * ray;
  // Half of the axis left, still from region 0 toward region 1.
  if (!(c.norm() >= 0.5) || c.dot(r[1].centre - r[0].centre) <= 0)
    return false;
  across_ray = c.normalized();
  return true;
}

double
rimContacts(std::array<ContactRegion, 2>& r, const Eigen::Vector3d& closing,
            const Eigen::Vector3d& normal, const std::array<bool, 2>& dd,
            const CameraIntrinsics& camera)
{
  for (const ContactRegion& rr : r)
    if (!isArc(rr.points, 5))
      return -1;
  // The points in the plane normal to `normal` (x along the axis, y across it).
  const Eigen::Vector3d u = closing;
  Eigen::Vector3d v = closing.cross(normal);
  if (v.norm() < 1e-9)
    return -1;
  v.normalize();
  std::array<std::vector<Eigen::Vector2d>, 2> p;
  for (int k = 0; k < 2; ++k)
    for (const auto& q : r[k].points)
      p[k].emplace_back(q.dot(u), q.dot(v));
  Circle circle;
  if (!fitCircle(p, circle) || !circle.onBothSides(p) ||
      !(circle.rms(p) <= std::max(0.0015, 0.05 * circle.radius)))
    return -1;
  circle.place(r, u, v, closing, dd, camera);
  return (r[1].centre - r[0].centre).dot(closing);
}

double
uprightContacts(std::array<ContactRegion, 2>& r, const Eigen::Vector3d& closing,
                const SupportPlane& support, const std::array<bool, 2>& dd,
                const CameraIntrinsics& camera)
{
  const Eigen::Vector3d& n = support.normal;
  // A jaw level with the support, within 5 deg: the contacts move along the axis' level
  // part, and the width is taken along the axis (2R cos 5° is 0.4 % short of 2R).
  if (!support.found || std::fabs(closing.dot(n)) > std::sin(5 * kDeg))
    return -1;
  const Eigen::Vector3d u = (closing - closing.dot(n) * n).normalized();
  const Eigen::Vector3d v = u.cross(n);
  std::array<std::vector<Eigen::Vector2d>, 2> p, own;
  for (int k = 0; k < 2; ++k) {
    for (const auto* set : {&r[k].points, &r[k].beside})
      for (const auto& q : *set)
        p[k].emplace_back(q.dot(u), q.dot(v));
    own[k].assign(p[k].begin(), p[k].begin() + static_cast<long>(r[k].points.size()));
    if (p[k].size() < 8)
      return -1;
  }
  Circle circle;
  if (!fitCircle(p, circle))
    return -1;
  // Once more without the points more than max(3 mm, 2.5 RMS) off the circle (a chain
  // that runs on along another outline), when they are at most one in five.
  const double keep = std::max(0.003, 2.5 * circle.rms(p));
  std::array<std::vector<Eigen::Vector2d>, 2> kept;
  std::size_t total = 0, left = 0;
  for (int k = 0; k < 2; ++k)
    for (const Eigen::Vector2d& q : p[k]) {
      ++total;
      if (std::fabs((q - circle.centre).norm() - circle.radius) <= keep) {
        kept[k].push_back(q);
        ++left;
      }
    }
  if (5 * left < 4 * total || kept[0].size() < 3 || kept[1].size() < 3 ||
      !fitCircle(kept, circle))
    return -1;
  // All points within max(1 mm, 3 % of the radius) RMS of the circle (a box's outline
  // seen along the normal fits one to 4.5-5 %), and around a quarter of it or more (its
  // vertical edges are two dots, which any circle through them fits); the regions' own
  // points, fewer and noisier, within rimContacts' max(1.5 mm, 5 %), on either side of
  // its centre.
  if (!(circle.rms(kept) <= std::max(0.001, 0.03 * circle.radius)) ||
      circle.coverageDeg(kept) < 90 || !circle.onBothSides(own) ||
      !(circle.rms(own) <= std::max(0.0015, 0.05 * circle.radius)))
    return -1;
  circle.place(r, u, v, closing, dd, camera);
  return (r[1].centre - r[0].centre).dot(closing);
}

Eigen::Vector3d
graspApproach(const ApproachPlane& plane, const Eigen::Vector3d& position,
              const Eigen::Vector3d& closing)
{
  Eigen::Vector3d a =
      plane.normal.dot(position) > 0 ? plane.normal : Eigen::Vector3d(-plane.normal);
  // closingAxis' axis lies in the plane (to rounding); silhouetteClosing's need not.
  if (std::fabs(a.dot(closing)) > 1e-9)
    a = (a - a.dot(closing) * closing).normalized();
  return a;
}

void
graspPose(const OrganizedXYZ& xyz, const std::vector<Segment>& segments,
          const PairCandidate& pair, const std::array<ContactRegion, 2>& r,
          double width, const ApproachPlane& plane, const Eigen::Vector3d& closing,
          const GripperProfile& gripper, Grasp& g)
{
  g = Grasp{};
  g.position = 0.5 * (r[0].centre + r[1].centre);
  g.approach = graspApproach(plane, g.position, closing);
  g.closing = closing;
  g.third = g.closing.cross(g.approach);
  g.orientation = detail::frameRotation(g.third, g.closing, g.approach);
  g.width_m = width;
  g.pregrasp_position = g.position - gripper.pregrasp_backoff_m * g.approach;
  for (int k = 0; k < 2; ++k) {
    const Segment& s = segments[k == 0 ? pair.i : pair.j];
    Contact& ct = g.contacts[k];
    ct.point = r[k].centre;
    ct.pixel = r[k].centre_px;
    ct.pixel_segment = r[k].px_segment;
    ct.edge_type = s.edge_type;
    ct.segment_id = s.id;
    g.segment_length_m[k] = segmentLength3d(xyz, s);
  }
  g.plane_rms_m = plane.rms_m;
  g.plane_inlier_ratio = plane.inlier_ratio;
  g.friction_angle_deg = pair.worst_angle_deg;
  g.overlap_m = std::min(r[0].length_m, r[1].length_m);
  g.approach_angle_deg =
      std::acos(clamp01(g.approach.dot(g.position.normalized()))) / kDeg;
}

} // namespace stages
} // namespace edgegrasp
