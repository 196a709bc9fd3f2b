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

bool
buildRegion(const OrganizedXYZ& xyz, const Segment& s, const Eigen::Vector2f& n,
            float lo, float hi, const ContactParams& p, ContactRegion& r)
{
  const Eigen::Vector2f d = s.direction();
  std::vector<std::pair<float, int>> picked;
  for (int idx : s.pixels) {
    const Eigen::Vector2f q(static_cast<float>(idx % xyz.width),
                            static_cast<float>(idx / xyz.width));
    const float t = (q - s.p0).dot(d);
    if (t >= lo - 0.5f && t <= hi + 0.5f)
      picked.emplace_back(t, idx);
  }
  if (picked.empty())
    return false;
  std::sort(picked.begin(), picked.end());
  std::size_t valid = 0;
  Eigen::Vector2d sum_px = Eigen::Vector2d::Zero();
  for (const auto& tp : picked) {
    const int u = tp.second % xyz.width, v = tp.second / xyz.width;
    const Eigen::Vector2i q = fixMixedPixel(xyz, u, v, n, s.edge_type == EDGE_DD, p);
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

// Walk along the inward normal from one pixel outside to `search` pixels inside, find
// the strongest depth step between consecutive valid samples, and take the first pixel
// past it (plus the inset) as the contact on the object surface.
Eigen::Vector2i
fixMixedPixel(const OrganizedXYZ& xyz, int u, int v, const Eigen::Vector2f& n, bool dd,
              const ContactParams& p)
{
  if (!dd)
    return Eigen::Vector2i(u, v);
  float best = 0.0f;
  int best_k = 0;
  float prev_z = NAN;
  for (int k = -1; k <= p.mixed_pixel_search_px; ++k) {
    const int uu = static_cast<int>(std::lround(u + k * n.x()));
    const int vv = static_cast<int>(std::lround(v + k * n.y()));
    if (!validAt(xyz, uu, vv))
      continue;
    const float z = xyz.z[static_cast<std::size_t>(vv) * xyz.width + uu];
    if (std::isfinite(prev_z) && prev_z - z > best) {
      best = prev_z - z;
      best_k = k;
    }
    prev_z = z;
  }
  const int k = std::max(0, best_k) + p.contact_inset_px;
  int uu = static_cast<int>(std::lround(u + k * n.x()));
  int vv = static_cast<int>(std::lround(v + k * n.y()));
  if (!validAt(xyz, uu, vv)) {
    uu = static_cast<int>(std::lround(u + std::max(0, best_k) * n.x()));
    vv = static_cast<int>(std::lround(v + std::max(0, best_k) * n.y()));
  }
  return Eigen::Vector2i(uu, vv);
}

bool
contactRegions(const OrganizedXYZ& xyz, const std::vector<Segment>& segments,
               const PairCandidate& c, const ContactParams& p,
               std::array<ContactRegion, 2>& r)
{
  r = {};
  return buildRegion(xyz, segments[c.i], c.n[0], c.lo[0], c.hi[0], p, r[0]) &&
         buildRegion(xyz, segments[c.j], c.n[1], c.lo[1], c.hi[1], p, r[1]) &&
         r[0].length_m <= p.max_contact_length_m &&
         r[1].length_m <= p.max_contact_length_m;
}

// Each region's centre moves along the closing direction to the outermost points (10th
// percentile) under the finger pad (within half a finger width of the centre). On a
// straight edge this is the centre; on a rim arc it is the arc, not its chord.
double
placeContacts(std::array<ContactRegion, 2>& r, const GripperProfile& gripper)
{
  const Eigen::Vector3d dir = (r[1].centre - r[0].centre).normalized();
  std::vector<double> proj;
  for (int k = 0; k < 2; ++k) {
    proj.clear();
    proj.reserve(r[k].points.size());
    for (const auto& q : r[k].points) {
      const Eigen::Vector3d d = q - r[k].centre;
      if ((d - d.dot(dir) * dir).norm() <= 0.5 * gripper.finger_width_m)
        proj.push_back(q.dot(dir));
    }
    if (proj.empty())
      continue;
    const std::size_t at = proj.size() / 10;
    if (k == 0)
      std::nth_element(proj.begin(), proj.begin() + at, proj.end());
    else
      std::nth_element(proj.begin(), proj.begin() + at, proj.end(),
                       std::greater<double>());
    r[k].centre += (proj[at] - r[k].centre.dot(dir)) * dir;
  }
  return (r[1].centre - r[0].centre).dot(dir);
}

} // namespace stages
} // namespace edgegrasp
