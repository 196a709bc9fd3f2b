// The 6D grasp pose (METHOD step 11): frame from the contacts and the approach plane.
#include "frame_access.h"

#include <edgegrasp/planner_stages.h>

#include <Eigen/Geometry>

#include <cmath>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;
using detail::clamp01;
using detail::kDeg;
using detail::pointAt;

namespace {

double
segmentLength3d(const OrganizedXYZ& xyz, const Segment& s)
{
  int first = -1, last = -1;
  for (int idx : s.pixels)
    if (xyz.finite(static_cast<std::size_t>(idx))) {
      if (first < 0)
        first = idx;
      last = idx;
    }
  if (first < 0)
    return 0.0;
  return (pointAt(xyz, first % xyz.width, first / xyz.width) -
          pointAt(xyz, last % xyz.width, last / xyz.width))
      .norm();
}

} // namespace

bool
graspPose(const OrganizedXYZ& xyz, const std::vector<Segment>& segments,
          const PairCandidate& pair, const std::array<ContactRegion, 2>& r,
          double width, const ApproachPlane& plane, const GripperProfile& gripper,
          Grasp& g)
{
  g = Grasp{};
  g.position = 0.5 * (r[0].centre + r[1].centre);
  g.approach =
      plane.normal.dot(g.position) > 0 ? plane.normal : Eigen::Vector3d(-plane.normal);
  Eigen::Vector3d close = r[1].centre - r[0].centre;
  close -= close.dot(g.approach) * g.approach;
  if (close.norm() < 0.3 * width)
    return false; // contacts lie along the approach: no closing direction in the plane
  g.closing = close.normalized();
  g.third = g.closing.cross(g.approach);
  Eigen::Matrix3d R;
  R.col(0) = g.third;
  R.col(1) = g.closing;
  R.col(2) = g.approach;
  g.orientation = Eigen::Quaterniond(R).normalized();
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
  return true;
}

} // namespace stages
} // namespace edgegrasp
