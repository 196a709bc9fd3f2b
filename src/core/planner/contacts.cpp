// Contact regions and contact points (METHOD step 9): the overlap of each segment, the
// mixed-pixel fix that moves DD pixels onto the object surface, and the point where the
// closing jaw first touches.
#include "frame_access.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;
using detail::pointAt;
using detail::validAt;

namespace {

// Which of s's normals n is: 0 for +normal, 1 for −normal, -1 for neither.
int
normalSide(const Segment& s, const Eigen::Vector2f& n)
{
  return n == s.normal ? 0 : n == -s.normal ? 1 : -1;
}

// A pixel of a segment picked for a region: where it lies along the segment, its
// index in the frame and its place in the segment's pixels.
struct Picked {
  float t;
  int idx, at;
};

bool
buildRegion(const OrganizedXYZ& xyz, const Segment& s, const Eigen::Vector2f& n,
            float lo, float hi, const ContactParams& p, const EdgeParams& edges,
            ContactRegion& r, const MixedPixelFixes* fixes)
{
  const Eigen::Vector2f d = s.direction();
  std::vector<Picked> picked;
  for (std::size_t k = 0; k < s.pixels.size(); ++k) {
    const int idx = s.pixels[k];
    const Eigen::Vector2f q(static_cast<float>(idx % xyz.width),
                            static_cast<float>(idx / xyz.width));
    const float t = (q - s.p0).dot(d);
    if (t >= lo - 0.5f && t <= hi + 0.5f)
      picked.push_back({t, idx, static_cast<int>(k)});
  }
  if (picked.empty())
    return false;
  // Along the segment, then by pixel index.
  std::sort(picked.begin(), picked.end(), [](const Picked& a, const Picked& b) {
    return a.t < b.t || (!(b.t < a.t) && a.idx < b.idx);
  });
  const std::vector<Eigen::Vector2i>* fixed = fixes ? fixes->find(s, n) : nullptr;
  std::size_t valid = 0;
  Eigen::Vector2d sum_px = Eigen::Vector2d::Zero();
  for (const Picked& tp : picked) {
    const int u = tp.idx % xyz.width, v = tp.idx / xyz.width;
    const Eigen::Vector2i q =
        fixed ? (*fixed)[static_cast<std::size_t>(tp.at)]
              : fixMixedPixel(xyz, u, v, n, s.edge_type == EDGE_DD, p, edges);
    r.pixels.push_back(q);
    if (validAt(xyz, q.x(), q.y())) {
      r.points.push_back(pointAt(xyz, q.x(), q.y()));
      sum_px += q.cast<double>();
      ++valid;
    }
  }
  if (valid < 2 ||
      static_cast<float>(valid) < p.min_contact_valid_ratio * picked.size())
    return false;
  for (const auto& pt : r.points)
    r.centre += pt;
  r.centre /= static_cast<double>(valid);
  r.centre_px = sum_px / static_cast<double>(valid);
  r.px_segment = Eigen::Vector4d(r.pixels.front().x(), r.pixels.front().y(),
                                 r.pixels.back().x(), r.pixels.back().y());
  r.length_m = (r.points.back() - r.points.front()).norm();
  return true;
}

} // namespace

void
MixedPixelFixes::add(const OrganizedXYZ& xyz, const Segment& s,
                     const Eigen::Vector2f& n, const ContactParams& p,
                     const EdgeParams& edges)
{
  const int side = normalSide(s, n);
  if (s.edge_type != EDGE_DD || side < 0 || s.id < 0)
    return;
  if (fixed_.size() <= static_cast<std::size_t>(s.id))
    fixed_.resize(static_cast<std::size_t>(s.id) + 1);
  std::vector<Eigen::Vector2i>& out = fixed_[static_cast<std::size_t>(s.id)][side];
  if (!out.empty())
    return;
  out.reserve(s.pixels.size());
  for (const int idx : s.pixels)
    out.push_back(
        fixMixedPixel(xyz, idx % xyz.width, idx / xyz.width, n, true, p, edges));
}

const std::vector<Eigen::Vector2i>*
MixedPixelFixes::find(const Segment& s, const Eigen::Vector2f& n) const
{
  const int side = normalSide(s, n);
  if (s.edge_type != EDGE_DD || side < 0 || s.id < 0 ||
      static_cast<std::size_t>(s.id) >= fixed_.size())
    return nullptr;
  const std::vector<Eigen::Vector2i>& f = fixed_[static_cast<std::size_t>(s.id)][side];
  return f.size() == s.pixels.size() && !f.empty() ? &f : nullptr;
}

bool
contactRegion(const OrganizedXYZ& xyz, const Segment& s, const Eigen::Vector2f& n,
              float lo, float hi, const ContactParams& p, const EdgeParams& edges,
              ContactRegion& r, const MixedPixelFixes* fixes)
{
  r = ContactRegion{};
  return buildRegion(xyz, s, n, lo, hi, p, edges, r, fixes) &&
         r.length_m <= p.max_contact_length_m;
}

// Walk along the inward normal from one pixel outside to `search` pixels inside, find
// the strongest depth step between consecutive valid samples, and take the first pixel
// past it (plus the inset) as the contact on the object surface. When the pixel just
// outside has no depth (a shadow or a hole), the DD pixel is the first one on the
// object unless a step further in is itself a discontinuity: smaller steps are depth
// noise on its surface, not its boundary (in the synthetic noisy set, stepping over
// them made widths 3–4 mm short).
Eigen::Vector2i
fixMixedPixel(const OrganizedXYZ& xyz, int u, int v, const Eigen::Vector2f& n, bool dd,
              const ContactParams& p, const EdgeParams& edges)
{
  if (!dd)
    return Eigen::Vector2i(u, v);
  float best = 0.0f;
  int best_k = 0;
  float prev_z = NAN;
  bool gap_outside = false;
  for (int k = -1; k <= p.mixed_pixel_search_px; ++k) {
    const int uu = detail::roundPx(u + k * n.x());
    const int vv = detail::roundPx(v + k * n.y());
    if (!validAt(xyz, uu, vv)) {
      gap_outside |= k == -1;
      continue;
    }
    const float z = xyz.z[static_cast<std::size_t>(vv) * xyz.width + uu];
    const float need = gap_outside ? edges.jumpThreshold(z) : 0.0f;
    if (std::isfinite(prev_z) && prev_z - z > best && prev_z - z > need) {
      best = prev_z - z;
      best_k = k;
    }
    prev_z = z;
  }
  const int k = std::max(0, best_k) + p.contact_inset_px;
  int uu = detail::roundPx(u + k * n.x());
  int vv = detail::roundPx(v + k * n.y());
  if (!validAt(xyz, uu, vv)) {
    uu = detail::roundPx(u + std::max(0, best_k) * n.x());
    vv = detail::roundPx(v + std::max(0, best_k) * n.y());
  }
  return Eigen::Vector2i(uu, vv);
}

bool
contactRegions(const OrganizedXYZ& xyz, const std::vector<Segment>& segments,
               const PairCandidate& c, const ContactParams& p, const EdgeParams& edges,
               std::array<ContactRegion, 2>& r)
{
  r = {};
  return buildRegion(xyz, segments[c.i], c.n[0], c.lo[0], c.hi[0], p, edges, r[0],
                     nullptr) &&
         buildRegion(xyz, segments[c.j], c.n[1], c.lo[1], c.hi[1], p, edges, r[1],
                     nullptr) &&
         r[0].length_m <= p.max_contact_length_m &&
         r[1].length_m <= p.max_contact_length_m;
}

void
chainPoints(const OrganizedXYZ& xyz, const std::vector<Segment>& segments, int id,
            int hops, const ContactParams& p, const EdgeParams& edges,
            std::vector<Eigen::Vector3d>& out)
{
  out.clear();
  const int n = static_cast<int>(segments.size());
  for (const int step : {-1, 1}) {
    int at = id;
    for (int h = 0; h < hops; ++h) {
      const int next = at + step;
      if (next < 0 || next >= n)
        break;
      const Segment& a = segments[static_cast<std::size_t>(at)];
      const Segment& b = segments[static_cast<std::size_t>(next)];
      // extractSegments numbers a chain's pieces in order, each starting on the last
      // pixel of the one before.
      if (b.edge_type != a.edge_type || a.pixels.empty() || b.pixels.empty() ||
          (step > 0 ? a.pixels.back() != b.pixels.front()
                    : a.pixels.front() != b.pixels.back()))
        break;
      for (const int idx : b.pixels) {
        const Eigen::Vector2i q =
            fixMixedPixel(xyz, idx % xyz.width, idx / xyz.width, b.normal,
                          b.edge_type == EDGE_DD, p, edges);
        if (validAt(xyz, q.x(), q.y()))
          out.push_back(pointAt(xyz, q.x(), q.y()));
      }
      at = next;
    }
  }
}

double
centreDistance(const std::array<ContactRegion, 2>& r)
{
  return (r[1].centre - r[0].centre).norm();
}

// Each region's centre moves along the closing axis to the outermost points (10th
// percentile, robust to a stray pixel) under the finger pad: the pad face,
// finger_width_m across, along the approach from finger_insertion_m − finger_length_m
// to the deepest insertion the hand may take, on the line through both centres. On a
// straight edge normal to the axis this is the edge; on a rim arc it is the arc's apex,
// not its chord.
double
placeContacts(std::array<ContactRegion, 2>& r, const Eigen::Vector3d& closing,
              const Eigen::Vector3d& approach, const std::array<bool, 2>& dd,
              const CameraIntrinsics& camera, const GripperProfile& gripper,
              double deepest_insertion_m)
{
  const Eigen::Vector3d mid = 0.5 * (r[0].centre + r[1].centre);
  const Eigen::Vector3d third = closing.cross(approach);
  const double half_width = 0.5 * gripper.finger_width_m;
  const double from = gripper.finger_insertion_m - gripper.finger_length_m,
               to = std::max(gripper.finger_insertion_m, deepest_insertion_m);
  std::vector<double> proj;
  for (int k = 0; k < 2; ++k) {
    proj.clear();
    proj.reserve(r[k].points.size());
    for (const auto& q : r[k].points) {
      const Eigen::Vector3d d = q - mid;
      const double along = d.dot(approach);
      if (std::fabs(d.dot(third)) <= half_width && along >= from && along <= to)
        proj.push_back(q.dot(closing));
    }
    // None of the region's points on the pad face (the regions lie far apart along the
    // approach, beyond a short finger's reach): the outermost of all of them.
    if (proj.empty())
      for (const auto& q : r[k].points)
        proj.push_back(q.dot(closing));
    if (proj.empty())
      continue;
    const std::size_t at = proj.size() / 10;
    if (k == 0)
      std::nth_element(proj.begin(), proj.begin() + at, proj.end());
    else
      std::nth_element(proj.begin(), proj.begin() + at, proj.end(),
                       std::greater<double>());
    double target = proj[at];
    if (dd[k])
      target += (k == 0 ? -1.0 : 1.0) *
                detail::silhouetteShift(r[k].centre.z(), closing, camera.fx);
    r[k].centre += (target - r[k].centre.dot(closing)) * closing;
  }
  return (r[1].centre - r[0].centre).dot(closing);
}

bool
fromAbove(const std::array<ContactRegion, 2>& regions, const Eigen::Vector3d& closing,
          const SupportPlane& support, const GripperProfile& gripper,
          const CameraIntrinsics& camera, ApproachPlane& top,
          std::array<ContactRegion, 2>& out)
{
  constexpr double kAlongSupport = 0.17364817766693; // sin 10°
  constexpr double kBand = 0.005;
  if (!support.found || std::fabs(closing.dot(support.normal)) > kAlongSupport)
    return false;
  double highest = -1e9;
  for (const ContactRegion& r : regions)
    for (const auto& q : r.points)
      highest = std::max(highest, support.distance(q));
  const double at = highest - gripper.finger_insertion_m;
  out = regions;
  for (ContactRegion& r : out) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& q : r.points)
      if (std::fabs(support.distance(q) - at) <= kBand) {
        sum += q;
        ++n;
      }
    if (n == 0)
      return false;
    r.centre = sum / n;
    if (!(r.centre.z() > 1e-6))
      return false;
    r.centre_px = Eigen::Vector2d(camera.fx * r.centre.x() / r.centre.z() + camera.cx,
                                  camera.fy * r.centre.y() / r.centre.z() + camera.cy);
  }
  // The camera lies support.offset over the support: contacts higher than it would turn
  // the hand toward the camera (graspApproach keeps the approach pointing away from
  // it), up from under the table.
  if (!(support.distance(0.5 * (out[0].centre + out[1].centre)) < support.offset))
    return false;
  top.normal = support.normal;
  top.offset = support.offset;
  return true;
}

} // namespace stages
} // namespace edgegrasp
