// The explained score and the ranking (METHOD step 12).
#include "frame_access.h"

#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>

namespace edgegrasp {
namespace stages {

using detail::clamp01;
using detail::kDeg;

void
scoreGrasp(const GripperProfile& gripper, double phi_deg, const PlaneParams& plane,
           const RankingParams& p, Grasp& g)
{
  const double max_w = gripper.maxObjectWidth(), min_w = gripper.min_opening_m;
  const double width = g.width_m;
  ScoreTerms& tm = g.terms;
  tm.plane_fit = clamp01(1.0 - g.plane_rms_m / plane.inlier_m);
  tm.segment_length =
      clamp01(*std::min_element(g.segment_length_m.begin(), g.segment_length_m.end()) /
              gripper.finger_width_m);
  tm.overlap = clamp01(g.overlap_m / gripper.finger_width_m);
  tm.friction_margin = clamp01((phi_deg - g.friction_angle_deg) / phi_deg);
  tm.width_margin =
      clamp01(std::min(width - min_w, max_w - width) / (0.5 * (max_w - min_w)));
  tm.approach_angle = clamp01(g.approach.dot(g.position.normalized()));
  tm.jaw_margin = clamp01((g.pregrasp_opening_m - width) / 0.03);
  if (!g.fingers.empty()) {
    // Per finger: its stroke's room to either limit, and its pre-grasp room (half of
    // the jaws' 3 cm across).
    const ThreeFingerLayout& L = gripper.three;
    tm.width_margin = tm.jaw_margin = 1.0;
    for (const Finger& f : g.fingers) {
      tm.width_margin = std::min(
          tm.width_margin,
          clamp01(std::min(f.stroke_m - L.min_stroke_m, L.max_stroke_m - f.stroke_m) /
                  (0.5 * (L.max_stroke_m - L.min_stroke_m))));
      tm.jaw_margin =
          std::min(tm.jaw_margin, clamp01((f.pregrasp_stroke_m - f.stroke_m) / 0.015));
    }
  }
  const RankingParams::Weights& w = p.weights;
  const double wsum = w.plane_fit + w.segment_length + w.overlap + w.friction_margin +
                      w.width_margin + w.approach_angle + w.jaw_margin;
  g.score = (w.plane_fit * tm.plane_fit + w.segment_length * tm.segment_length +
             w.overlap * tm.overlap + w.friction_margin * tm.friction_margin +
             w.width_margin * tm.width_margin + w.approach_angle * tm.approach_angle +
             w.jaw_margin * tm.jaw_margin) /
            wsum;
}

void
rankGrasps(std::vector<Grasp>& grasps, const RankingParams& p, std::vector<Grasp>& out,
           std::size_t& suppressed)
{
  // Best first, ties broken by segment ids so the order is total.
  std::sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
    if (a.score != b.score)
      return a.score > b.score;
    for (std::size_t k = 0; k < std::min(a.contacts.size(), b.contacts.size()); ++k)
      if (a.contacts[k].segment_id != b.contacts[k].segment_id)
        return a.contacts[k].segment_id < b.contacts[k].segment_id;
    if (a.contacts.size() != b.contacts.size())
      return a.contacts.size() < b.contacts.size();
    return a.closing.dot(Eigen::Vector3d::UnitX()) <
           b.closing.dot(Eigen::Vector3d::UnitX());
  });
  out.clear();
  suppressed = 0;
  const double cos_dup = std::cos(20.0 * kDeg);
  for (const Grasp& g : grasps) {
    bool dup = false;
    // A three-finger hand is the same grasp when any of its fingers closes where the
    // other's finger 0 does (a centric hand turned by 120°).
    auto sameAxis = [&](const Grasp& k) {
      if (std::fabs(k.closing.dot(g.closing)) > cos_dup)
        return true;
      for (const Finger& f : k.fingers)
        if (f.closing.dot(g.closing) > cos_dup)
          return true;
      return false;
    };
    if (p.suppress_radius_m > 0)
      for (const Grasp& k : out)
        if ((k.position - g.position).norm() < p.suppress_radius_m && sameAxis(k)) {
          dup = true;
          break;
        }
    if (dup) {
      ++suppressed;
      continue;
    }
    if (p.max_grasps > 0 && static_cast<int>(out.size()) >= p.max_grasps)
      break;
    out.push_back(g);
  }
}

} // namespace stages
} // namespace edgegrasp
