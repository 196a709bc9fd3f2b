// Three-finger hands in image space (the paper's triangular grasp, §2 and §4): the
// force-focus test, and triples of segments that pass the angle, overlap, relative
// position, image distance and force-focus tests.
#include "frame_access.h"

#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>

namespace edgegrasp {
namespace stages {

using detail::kDeg;

namespace {

using Poly = std::vector<Eigen::Vector2d>;

double
cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a.x() * b.y() - a.y() * b.x();
}

// v turned by the angle whose cosine and sine are c and s (turning by −rad is
// turning by cos rad and −sin rad: one sincos serves both sides of a cone).
Eigen::Vector2d
rotate(const Eigen::Vector2d& v, double c, double s)
{
  return Eigen::Vector2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

// Keeps the part of the convex polygon where m·(x − a) >= 0.
void
clip(Poly& poly, const Eigen::Vector2d& a, const Eigen::Vector2d& m, Poly& tmp)
{
  tmp.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[i + 1 == n ? 0 : i + 1]; // no division
    const double dp = m.dot(p - a), dq = m.dot(q - a);
    if (dp >= 0)
      tmp.push_back(p);
    if ((dp >= 0) != (dq >= 0))
      tmp.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  poly.swap(tmp);
}

double
area(const Poly& poly)
{
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i)
    a += cross2(poly[i], poly[i + 1 == poly.size() ? 0 : i + 1]);
  return 0.5 * a;
}

// The triangle of the contacts, cut down to the points inside all three cones of
// half-angle `angle_rad` (< 90°).
void
focusRegion(const std::array<Eigen::Vector2d, 3>& p,
            const std::array<Eigen::Vector2d, 3>& n, double angle_rad, Poly& poly,
            Poly& tmp)
{
  poly.assign(p.begin(), p.end());
  if (cross2(p[1] - p[0], p[2] - p[0]) < 0)
    std::swap(poly[1], poly[2]);
  // Inward normals of each cone's two boundary rays: n turned by ±(angle − 90°).
  const double c = std::cos(angle_rad - M_PI / 2), s = std::sin(angle_rad - M_PI / 2);
  for (int k = 0; k < 3 && poly.size() >= 3; ++k) {
    clip(poly, p[k], rotate(n[k], c, s), tmp);
    clip(poly, p[k], rotate(n[k], c, -s), tmp);
  }
}

} // namespace

bool
forceFocus(const std::array<Eigen::Vector2d, 3>& p,
           const std::array<Eigen::Vector2d, 3>& n, double angle_deg,
           Eigen::Vector2d& focus, double& margin_deg)
{
  const double tri = std::fabs(cross2(p[1] - p[0], p[2] - p[0])) * 0.5;
  if (!(tri > 0) || !(angle_deg > 0) || !(angle_deg < 90))
    return false;
  // A region of positive area: points strictly inside the triangle and the cones.
  const double tiny = 1e-9 * tri;
  Poly poly, tmp;
  auto feasible = [&](double a_deg) {
    focusRegion(p, n, a_deg * kDeg, poly, tmp);
    return poly.size() >= 3 && area(poly) > tiny;
  };
  if (!feasible(angle_deg))
    return false;
  // The narrowest cones that still leave a region: its centroid is the focus point
  // deepest inside all three.
  double lo = 0.0, hi = angle_deg;
  for (int it = 0; it < 24; ++it) {
    const double mid = 0.5 * (lo + hi);
    (feasible(angle_deg - mid) ? lo : hi) = mid;
  }
  margin_deg = lo;
  feasible(angle_deg - lo);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& s = poly[i];
    const Eigen::Vector2d& t = poly[i + 1 == poly.size() ? 0 : i + 1];
    const double w = cross2(s, t);
    c += (s + t) * w;
    a += w;
  }
  if (std::fabs(a) > 0)
    focus = c / (3.0 * a);
  else {
    focus = Eigen::Vector2d::Zero();
    for (const auto& q : poly)
      focus += q;
    focus /= static_cast<double>(poly.size());
  }
  return true;
}

namespace {

// True when the wrenches positively span R³: rank 3 and no plane through the origin
// has them all on one side (such a plane, when there is one, can be turned onto a
// face of their cone: it contains two of them).
bool
positivelySpan(const std::array<Eigen::Vector3d, 6>& w)
{
  double scale = 0;
  for (const auto& v : w)
    scale = std::max(scale, v.norm());
  const double eps = 1e-9 * scale * scale * scale;
  bool rank3 = false;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = i + 1; j < w.size(); ++j) {
      const Eigen::Vector3d c = w[i].cross(w[j]);
      if (c.norm() <= 1e-9 * scale * scale)
        continue;
      bool pos = true, neg = true;
      for (const auto& v : w) {
        const double d = c.dot(v);
        rank3 |= std::fabs(d) > eps;
        pos &= d >= -eps;
        neg &= d <= eps;
      }
      if (pos || neg)
        return false;
    }
  return rank3;
}

bool
closureAt(const std::array<Eigen::Vector2d, 3>& p,
          const std::array<Eigen::Vector2d, 3>& n, double angle_rad)
{
  const Eigen::Vector2d o = (p[0] + p[1] + p[2]) / 3.0;
  double rho = 0;
  for (const auto& q : p)
    rho += (q - o).norm() / 3.0;
  if (!(rho > 0))
    return false;
  std::array<Eigen::Vector3d, 6> w;
  const double cs = std::cos(angle_rad), sn = std::sin(angle_rad);
  for (int k = 0; k < 3; ++k)
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector2d f = rotate(n[k], cs, s == 0 ? sn : -sn);
      w[2 * k + s] = Eigen::Vector3d(f.x(), f.y(), cross2(p[k] - o, f) / rho);
    }
  return positivelySpan(w);
}

} // namespace

bool
forceClosure(const std::array<Eigen::Vector2d, 3>& p,
             const std::array<Eigen::Vector2d, 3>& n, double angle_deg)
{
  // Every contact pushes into the object: toward the other two.
  const Eigen::Vector2d centroid = (p[0] + p[1] + p[2]) / 3.0;
  for (int k = 0; k < 3; ++k)
    if (!(n[k].dot(centroid - p[k]) > 0))
      return false;
  return angle_deg > 0 && angle_deg < 90 && closureAt(p, n, angle_deg * kDeg);
}

bool
forceClosure(const std::array<Eigen::Vector2d, 3>& p,
             const std::array<Eigen::Vector2d, 3>& n, double angle_deg,
             double& margin_deg)
{
  if (!forceClosure(p, n, angle_deg))
    return false;
  double lo = 0.0, hi = angle_deg;
  for (int it = 0; it < 20; ++it) {
    const double mid = 0.5 * (lo + hi);
    (closureAt(p, n, (angle_deg - mid) * kDeg) ? lo : hi) = mid;
  }
  margin_deg = lo;
  return true;
}

namespace {

struct SegInfo {
  Eigen::Vector2d p0, p1, d, mid, n;
  double length = 0;
  bool has_side = false;
  float depth = 1.0f;
};

double
pointSegmentDistance(const Eigen::Vector2d& q, const SegInfo& s)
{
  const double t = std::clamp((q - s.p0).dot(s.d), 0.0, s.length);
  return (q - (s.p0 + t * s.d)).norm();
}

double
segmentDistance(const SegInfo& a, const SegInfo& b)
{
  return std::min({pointSegmentDistance(a.p0, b), pointSegmentDistance(a.p1, b),
                   pointSegmentDistance(b.p0, a), pointSegmentDistance(b.p1, a)});
}

// Largest angular gap (deg) between the directions of three unit vectors.
double
maxGapDeg(const std::array<Eigen::Vector2d, 3>& n)
{
  std::array<double, 3> a;
  for (int k = 0; k < 3; ++k)
    a[k] = std::atan2(n[k].y(), n[k].x()) / kDeg;
  std::sort(a.begin(), a.end());
  return std::max({a[1] - a[0], a[2] - a[1], 360.0 - (a[2] - a[0])});
}

// The finger force direction on each of a triple's segments (shared: the second
// carries two fingers): its measured object side, or toward the other segments.
std::array<Eigen::Vector2d, 3>
tripleNormals(const std::array<const SegInfo*, 3>& seg, bool shared)
{
  const int distinct = shared ? 2 : 3;
  std::array<Eigen::Vector2d, 3> nn;
  for (int k = 0; k < distinct; ++k) {
    const SegInfo& s = *seg[k];
    Eigen::Vector2d others = Eigen::Vector2d::Zero();
    for (int j = 0; j < distinct; ++j)
      if (j != k)
        others += seg[j]->mid / (distinct - 1);
    nn[k] = s.has_side || s.n.dot(others - s.mid) >= 0 ? s.n : Eigen::Vector2d(-s.n);
  }
  if (shared)
    nn[2] = nn[1];
  return nn;
}

// The overlap test of a triple's segments (shared: two, the second taking two pads):
// their projection strips intersected in `poly` (tmp: scratch) and projected back onto
// each segment, a region of at least min_overlap_px on each. Fills the candidate's
// ranges and normals (nn) and the regions' centres; not its ids.
bool
overlapRegions(const std::array<const SegInfo*, 3>& seg,
               const std::array<Eigen::Vector2d, 3>& nn, bool shared,
               double min_overlap_px, Poly& poly, Poly& tmp, TripleCandidate& c,
               std::array<Eigen::Vector2d, 3>& centre)
{
  const int distinct = shared ? 2 : 3;
  Eigen::Vector2d lo_box(1e9, 1e9), hi_box(-1e9, -1e9);
  for (int k = 0; k < distinct; ++k)
    for (const Eigen::Vector2d& q : {seg[k]->p0, seg[k]->p1}) {
      lo_box = lo_box.cwiseMin(q);
      hi_box = hi_box.cwiseMax(q);
    }
  lo_box.array() -= 1.0;
  hi_box.array() += 1.0;
  poly = {lo_box, Eigen::Vector2d(hi_box.x(), lo_box.y()), hi_box,
          Eigen::Vector2d(lo_box.x(), hi_box.y())};
  for (int k = 0; k < distinct && poly.size() >= 3; ++k) {
    const SegInfo& s = *seg[k];
    clip(poly, s.p0, s.d, tmp);
    clip(poly, s.p1, -s.d, tmp);
    clip(poly, s.p0, nn[k], tmp);
  }
  if (poly.size() < 3)
    return false;
  for (int k = 0; k < distinct; ++k) {
    const SegInfo& s = *seg[k];
    double lo = 1e9, hi = -1e9;
    if (shared) {
      // Two edges: as for jaws (findPairs), the part of each that the other projects
      // onto, so a pair's regions are the same for either hand.
      const SegInfo& o = *seg[1 - k];
      lo = std::min((o.p0 - s.p0).dot(s.d), (o.p1 - s.p0).dot(s.d));
      hi = std::max((o.p0 - s.p0).dot(s.d), (o.p1 - s.p0).dot(s.d));
    }
    else
      for (const auto& q : poly) {
        const double t = (q - s.p0).dot(s.d);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
    lo = std::max(0.0, lo);
    hi = std::min(s.length, hi);
    // A shared edge carries two pads, but the metric stage looks for their room
    // along the whole edge (as far as the hand reaches sideways): the image asks of
    // it what it asks of any region. Asking twice the overlap lost small spheres,
    // whose facing chords overlap by less than 12 px.
    if (hi - lo < min_overlap_px)
      return false;
    c.lo[k] = static_cast<float>(lo);
    c.hi[k] = static_cast<float>(hi);
    c.n[k] = nn[k].cast<float>();
    centre[k] = s.p0 + s.d * (0.5 * (lo + hi));
  }
  if (shared) {
    c.lo[2] = c.lo[1];
    c.hi[2] = c.hi[1];
    c.n[2] = c.n[1];
    // The two pads' guesses: the centres of the region's halves.
    const SegInfo& s = *seg[1];
    const double q1 = 0.25 * (3.0 * c.lo[1] + c.hi[1]),
                 q2 = 0.25 * (c.lo[1] + 3.0 * c.hi[1]);
    centre[1] = s.p0 + s.d * q1;
    centre[2] = s.p0 + s.d * q2;
  }
  return true;
}

// The segments of `ids` with their directions, midpoints, lengths and depths.
std::vector<SegInfo>
segInfos(const std::vector<Segment>& segments, const std::vector<int>& ids,
         const std::vector<float>& depth_m)
{
  std::vector<SegInfo> info(ids.size());
  for (std::size_t a = 0; a < ids.size(); ++a) {
    const Segment& s = segments[ids[a]];
    SegInfo& f = info[a];
    f.p0 = s.p0.cast<double>();
    f.p1 = s.p1.cast<double>();
    f.length = (f.p1 - f.p0).norm();
    f.d = f.length > 0 ? Eigen::Vector2d((f.p1 - f.p0) / f.length)
                       : Eigen::Vector2d(1, 0);
    f.mid = 0.5 * (f.p0 + f.p1);
    f.n = s.normal.cast<double>();
    f.has_side = s.has_side;
    f.depth = std::max(0.05f, depth_m[s.id]);
  }
  return info;
}

} // namespace

std::vector<TripleCandidate>
findTriples(const std::vector<Segment>& segments, const std::vector<int>& ids,
            const std::vector<float>& depth_m, const CameraIntrinsics& camera,
            const GripperProfile& gripper, const PairParams& p, PlanStats& st,
            std::vector<CandidateRecord>* rejected)
{
  const double phi_deg = angleLimitDeg(p, gripper);
  const double slack_deg = 5.0;
  const bool opposed = gripper.three.kind == ThreeFingerLayout::Kind::Opposed;
  const std::size_t n = ids.size();
  const std::vector<SegInfo> info = segInfos(segments, ids, depth_m);
  auto reachPx = [&](const SegInfo& a, const SegInfo& b) {
    if (p.max_pair_distance_px > 0)
      return static_cast<double>(p.max_pair_distance_px);
    return 1.25 * 2.0 * gripper.three.max_stroke_m * camera.fx /
           std::min(a.depth, b.depth);
  };
  // Segments in reach of each other, neither facing away (a measured object side that
  // has the other segment wholly behind it).
  auto behind = [](const SegInfo& a, const SegInfo& b) {
    return a.has_side && a.n.dot(b.p0 - a.mid) <= 0 && a.n.dot(b.p1 - a.mid) <= 0;
  };
  // A failed candidate's record: its segments and their midpoints.
  auto reject = [&](CandidateStage stage, const std::size_t* at, int count) {
    if (!rejected)
      return;
    int index[3] = {-1, -1, -1};
    for (int k = 0; k < count; ++k)
      index[k] = ids[at[k]];
    rejected->push_back(detail::segmentRecord(stage, segments, index, count));
  };
  // adj[a]: the later segments in reach of a, ascending (no n × n table: a hostile
  // frame may hold thousands of segments).
  std::vector<std::vector<std::size_t>> adj(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const SegInfo &sa = info[a], &sb = info[b];
      const std::size_t two[2] = {a, b};
      if (segmentDistance(sa, sb) > reachPx(sa, sb)) {
        reject(CandidateStage::ImageWidth, two, 2);
        continue;
      }
      if (behind(sa, sb) || behind(sb, sa)) {
        reject(CandidateStage::Facing, two, 2);
        continue;
      }
      adj[a].push_back(b);
    }

  std::vector<TripleCandidate> out;
  Poly poly, tmp;
  std::array<std::size_t, 3> k3;
  auto test = [&](bool shared) {
    ++st.pairs_tried;
    const std::array<const SegInfo*, 3> three = {&info[k3[0]], &info[k3[1]],
                                                 &info[k3[2]]};
    const std::array<Eigen::Vector2d, 3> nn = tripleNormals(three, shared);
    // Angle test: the three cones positively span the plane.
    if (!(maxGapDeg(nn) < 180.0 + 2.0 * (phi_deg + slack_deg)))
      return reject(CandidateStage::Angle, k3.data(), 3);
    ++st.pass_angle;
    // Overlap test.
    TripleCandidate c;
    std::array<Eigen::Vector2d, 3> centre;
    if (!overlapRegions(three, nn, shared, p.min_overlap_px, poly, tmp, c, centre))
      return reject(CandidateStage::Overlap, k3.data(), 3);
    for (int k = 0; k < 3; ++k)
      c.ids[k] = segments[ids[k3[k]]].id;
    ++st.pass_overlap;
    // Relative position: every normal faces the other contacts.
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        if (j != k && c.ids[j] != c.ids[k] && nn[k].dot(centre[j] - centre[k]) <= 0)
          return reject(CandidateStage::Facing, k3.data(), 3);
    ++st.pass_relative;
    const double reach =
        std::min(reachPx(info[k3[0]], info[k3[1]]), reachPx(info[k3[1]], info[k3[2]]));
    for (int k = 0; k < 3; ++k)
      for (int j = k + 1; j < 3; ++j) {
        const double dist = (centre[j] - centre[k]).norm();
        if (dist >= reach || (c.ids[j] != c.ids[k] && dist <= p.min_pair_distance_px))
          return reject(CandidateStage::ImageWidth, k3.data(), 3);
      }
    ++st.pass_image_distance;
    if (!forceClosure(centre, nn, std::min(89.0, phi_deg + slack_deg)))
      return reject(CandidateStage::ImageFriction, k3.data(), 3);
    ++st.pass_friction;
    out.push_back(c);
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t bi = 0; bi < adj[a].size(); ++bi) {
      const std::size_t b = adj[a][bi];
      if (opposed) {
        // Fingers 1 and 2 on one edge, the thumb on the other.
        k3 = {a, b, b};
        test(true);
        k3 = {b, a, a};
        test(true);
      }
      for (std::size_t ci = bi + 1; ci < adj[a].size(); ++ci) {
        const std::size_t c = adj[a][ci];
        if (!std::binary_search(adj[b].begin(), adj[b].end(), c))
          continue;
        k3 = {a, b, c};
        test(false);
      }
    }
  return out;
}

} // namespace stages
} // namespace edgegrasp
