// Segment pairs in image space (METHOD step 8): angle, overlap, relative position,
// image distance and friction-cone tests.
#include "frame_access.h"

#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>

namespace edgegrasp {
namespace stages {

using detail::kDeg;

double
angleLimitDeg(const PairParams& p, const GripperProfile& gripper)
{
  return p.angle_test == PairParams::AngleTest::FrictionCone
             ? std::atan(gripper.friction_coefficient) / kDeg
             : p.angle_tolerance_deg;
}

std::vector<PairCandidate>
findPairs(const std::vector<Segment>& segments, const std::vector<int>& ids,
          const std::vector<float>& depth_m, const CameraIntrinsics& camera,
          const GripperProfile& gripper, const PairParams& p, PlanStats& st,
          std::vector<CandidateRecord>* rejected)
{
  auto reject = [&](CandidateStage stage, const Segment& a, const Segment& b) {
    if (!rejected)
      return;
    const int two[2] = {a.id, b.id};
    rejected->push_back(detail::segmentRecord(stage, segments, two, 2));
  };
  const double phi_deg = angleLimitDeg(p, gripper);
  // Two segments that both pass the friction test at their contacts differ by at most
  // twice the cone half-angle; the fixed test bounds the angle between them directly.
  const float cos_parallel = static_cast<float>(std::cos(
      std::min(89.0, p.angle_test == PairParams::AngleTest::FrictionCone ? 2 * phi_deg
                                                                         : phi_deg) *
      kDeg));
  // Each segment's direction and length once, not once per pair (the same floats).
  std::vector<Eigen::Vector2f> dir(ids.size());
  std::vector<float> len(ids.size());
  for (std::size_t a = 0; a < ids.size(); ++a) {
    dir[a] = segments[ids[a]].direction();
    len[a] = segments[ids[a]].lengthPx();
  }
  std::vector<PairCandidate> cands;
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b) {
      const Segment& si = segments[ids[a]];
      const Segment& sj = segments[ids[b]];
      ++st.pairs_tried;
      const Eigen::Vector2f di = dir[a], dj = dir[b];
      if (std::fabs(di.dot(dj)) < cos_parallel) {
        reject(CandidateStage::Angle, si, sj);
        continue;
      }
      ++st.pass_angle;
      // Overlap: each segment's part that the other projects onto is its contact
      // region.
      const float li = len[a], lj = len[b];
      const float ti0 = (sj.p0 - si.p0).dot(di), ti1 = (sj.p1 - si.p0).dot(di);
      const float tj0 = (si.p0 - sj.p0).dot(dj), tj1 = (si.p1 - sj.p0).dot(dj);
      PairCandidate c;
      c.i = si.id;
      c.j = sj.id;
      c.lo[0] = std::max(0.0f, std::min(ti0, ti1));
      c.hi[0] = std::min(li, std::max(ti0, ti1));
      c.lo[1] = std::max(0.0f, std::min(tj0, tj1));
      c.hi[1] = std::min(lj, std::max(tj0, tj1));
      if (c.hi[0] - c.lo[0] < p.min_overlap_px ||
          c.hi[1] - c.lo[1] < p.min_overlap_px) {
        reject(CandidateStage::Overlap, si, sj);
        continue;
      }
      ++st.pass_overlap;
      const Eigen::Vector2f ci = si.p0 + di * (0.5f * (c.lo[0] + c.hi[0]));
      const Eigen::Vector2f cj = sj.p0 + dj * (0.5f * (c.lo[1] + c.hi[1]));
      const Eigen::Vector2f line = cj - ci;
      // Relative position: each object side faces the other segment. CD normals have no
      // measured side and are turned toward the partner.
      c.n[0] =
          si.has_side ? si.normal : (si.normal.dot(line) >= 0 ? si.normal : -si.normal);
      c.n[1] = sj.has_side ? sj.normal
                           : (sj.normal.dot(-line) >= 0 ? sj.normal : -sj.normal);
      if (!(c.n[0].dot(line) > 0 && c.n[1].dot(-line) > 0 && c.n[0].dot(c.n[1]) < 0)) {
        reject(CandidateStage::Facing, si, sj);
        continue;
      }
      ++st.pass_relative;
      const float dist = std::fabs(line.dot(c.n[0]));
      const float max_px =
          p.max_pair_distance_px > 0
              ? p.max_pair_distance_px
              : static_cast<float>(
                    1.25 * gripper.max_opening_m * camera.fx /
                    std::max(0.05f, std::min(depth_m[si.id], depth_m[sj.id])));
      if (!(dist > p.min_pair_distance_px && dist < max_px)) {
        reject(CandidateStage::ImageWidth, si, sj);
        continue;
      }
      ++st.pass_image_distance;
      const Eigen::Vector2f l = line.normalized();
      const double ai = std::acos(std::min(1.0f, c.n[0].dot(l))) / kDeg;
      const double aj = std::acos(std::min(1.0f, c.n[1].dot(-l))) / kDeg;
      if (p.angle_test == PairParams::AngleTest::FrictionCone)
        c.worst_angle_deg = static_cast<float>(std::max(ai, aj));
      else
        c.worst_angle_deg =
            static_cast<float>(std::acos(std::min(1.0f, -c.n[0].dot(c.n[1]))) / kDeg);
      if (c.worst_angle_deg > phi_deg) {
        reject(CandidateStage::ImageFriction, si, sj);
        continue;
      }
      ++st.pass_friction;
      cands.push_back(c);
    }
  return cands;
}

} // namespace stages
} // namespace edgegrasp
