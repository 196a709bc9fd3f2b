// The hand against the observed points (METHOD step 11): finger and palm boxes at the
// grasp pose and along the approach, the insertion depth and the pre-grasp opening.
#include "box_frame.h"

#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;

namespace {

// Observed points inside a box (grasp frame centre c, half extents h) of the grasp;
// once stop_at are found the count stops (it is then at least stop_at).
int
pointsInBox(const OrganizedXYZ& xyz, const CameraIntrinsics& k,
            const Eigen::Matrix3d& R, const Eigen::Vector3d& origin,
            const Eigen::Vector3d& c, const Eigen::Vector3d& h, int stop_at)
{
  if ((h.array() <= 0).any())
    return 0;
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d l(c.x() + ((corner & 1) ? h.x() : -h.x()),
                            c.y() + ((corner & 2) ? h.y() : -h.y()),
                            c.z() + ((corner & 4) ? h.z() : -h.z()));
    const Eigen::Vector3d pc = origin + R * l;
    if (pc.z() < 0.05) {
      umin = vmin = 0;
      umax = k.width - 1;
      vmax = k.height - 1;
      break;
    }
    const double u = k.fx * pc.x() / pc.z() + k.cx, v = k.fy * pc.y() / pc.z() + k.cy;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  const int u0 = std::max(0, static_cast<int>(std::floor(umin)));
  const int u1 = std::min(xyz.width - 1, static_cast<int>(std::ceil(umax)));
  const int v0 = std::max(0, static_cast<int>(std::floor(vmin)));
  const int v1 = std::min(xyz.height - 1, static_cast<int>(std::ceil(vmax)));
  if (u1 < u0 || v1 < v0) // beside or beyond the frame
    return 0;
  const detail::BoxInFrame box = detail::boxInFrame(R.transpose(), origin, c, h);
  // Row by row; counting stops after the row where it reaches stop_at.
  const std::size_t i = static_cast<std::size_t>(v0) * xyz.width + u0;
  return detail::countInBoxRows(&xyz.x[i], &xyz.y[i], &xyz.z[i],
                                static_cast<std::size_t>(xyz.width), v1 - v0 + 1,
                                u1 - u0 + 1, box, stop_at);
}

} // namespace

// Points hidden behind observed surfaces cannot be checked from one view; this is what
// a single depth frame can tell.
bool
collides(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const Grasp& g,
         const GripperProfile& gr, const CollisionParams& p, double opening,
         double sweep_m, double insertion_m)
{
  Eigen::Matrix3d R;
  R.col(0) = g.third;
  R.col(1) = g.closing;
  R.col(2) = g.approach;
  const double m = p.margin_m;
  const double half_open = 0.5 * opening;
  const double z_tip = insertion_m, z_back = insertion_m - gr.finger_length_m - sweep_m;
  const Eigen::Vector3d finger_half(0.5 * gr.finger_width_m - m,
                                    0.5 * gr.finger_thickness_m - m,
                                    0.5 * (z_tip - z_back) - m);
  for (int s = -1; s <= 1; s += 2) {
    const Eigen::Vector3d c(0, s * (half_open + 0.5 * gr.finger_thickness_m),
                            0.5 * (z_tip + z_back));
    if (pointsInBox(xyz, k, R, g.position, c, finger_half, p.min_points) >=
        p.min_points)
      return true;
  }
  if (gr.palm_thickness_m <= 0)
    return false;
  const double palm_front = insertion_m - gr.finger_length_m;
  const double palm_back = palm_front - gr.palm_thickness_m - sweep_m;
  const Eigen::Vector3d palm_c(0, 0, 0.5 * (palm_front + palm_back));
  const Eigen::Vector3d palm_half(0.5 * gr.finger_width_m - m,
                                  half_open + gr.finger_thickness_m - m,
                                  0.5 * (palm_front - palm_back) - m);
  return pointsInBox(xyz, k, R, g.position, palm_c, palm_half, p.min_points) >=
         p.min_points;
}

bool
clearHand(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
          const GripperProfile& gripper, const CollisionParams& p, Grasp& g)
{
  const double tight =
      std::min(gripper.max_opening_m, g.width_m + 2 * gripper.clearance_m);
  if (collides(xyz, camera, g, gripper, p, tight, 0.0, gripper.finger_insertion_m))
    return false;
  // Insertion: as deep as the fingers and the palm stay clear of observed points.
  g.insertion_m = gripper.finger_insertion_m;
  if (p.insertion_step_m > 0)
    for (double ins = gripper.finger_length_m - p.insertion_palm_standoff_m;
         ins > gripper.finger_insertion_m; ins -= p.insertion_step_m)
      if (!collides(xyz, camera, g, gripper, p, tight, 0.0, ins)) {
        g.insertion_m = ins;
        break;
      }
  // Pre-grasp opening: as wide as the jaws go while the opened fingers and the palm, on
  // their way in from the pre-grasp pose, clear every observed point; a jaw opened only
  // to the contact width plus clearance turns small pose errors into pushes.
  g.pregrasp_opening_m = tight;
  for (double o = gripper.max_opening_m; o > tight; o -= p.pregrasp_opening_step_m)
    if (!collides(xyz, camera, g, gripper, p, o, gripper.pregrasp_backoff_m,
                  g.insertion_m)) {
      g.pregrasp_opening_m = o;
      break;
    }
  return true;
}

bool
collidesThreeFinger(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const Grasp& g,
                    const GripperProfile& gr, const CollisionParams& p,
                    double open_stroke_m, double sweep_m, double insertion_m)
{
  const double m = p.margin_m;
  const double z_tip = insertion_m, z_back = insertion_m - gr.finger_length_m - sweep_m;
  const Eigen::Vector3d finger_half(0.5 * gr.finger_width_m - m,
                                    0.5 * gr.finger_thickness_m - m,
                                    0.5 * (z_tip - z_back) - m);
  Eigen::Matrix3d G;
  G.col(0) = g.third;
  G.col(1) = g.closing;
  G.col(2) = g.approach;
  // The palm covers the fingers' footprint (grasp x and y).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (std::size_t f = 0; f < g.fingers.size(); ++f) {
    const Finger& fi = g.fingers[f];
    // Finger frame: x across the pad, y outward (away from the hand axis), z approach.
    Eigen::Matrix3d R;
    R.col(1) = -fi.closing;
    R.col(2) = g.approach;
    R.col(0) = R.col(1).cross(R.col(2));
    const double pad = std::max(open_stroke_m, fi.stroke_m + gr.clearance_m);
    // The tip's line of action passes the contact; the pad face stands `pad` from the
    // axis along it.
    const Eigen::Vector3d c(0, pad - fi.stroke_m + 0.5 * gr.finger_thickness_m,
                            0.5 * (z_tip + z_back));
    for (int corner = 0; corner < 4; ++corner) {
      const Eigen::Vector3d l(
          ((corner & 1) ? 0.5 : -0.5) * gr.finger_width_m,
          c.y() + ((corner & 2) ? 0.5 : -0.5) * gr.finger_thickness_m, 0.0);
      const Eigen::Vector3d q = G.transpose() * (fi.tip + R * l - g.position);
      lo = lo.cwiseMin(q.head<2>());
      hi = hi.cwiseMax(q.head<2>());
    }
    if (pointsInBox(xyz, k, R, fi.tip, c, finger_half, p.min_points) >= p.min_points)
      return true;
  }
  if (gr.palm_thickness_m <= 0)
    return false;
  const double palm_front = insertion_m - gr.finger_length_m;
  const double palm_back = palm_front - gr.palm_thickness_m - sweep_m;
  const Eigen::Vector3d palm_c(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()),
                               0.5 * (palm_front + palm_back));
  const Eigen::Vector3d palm_half(0.5 * (hi.x() - lo.x()) - m,
                                  0.5 * (hi.y() - lo.y()) - m,
                                  0.5 * (palm_front - palm_back) - m);
  return pointsInBox(xyz, k, G, g.position, palm_c, palm_half, p.min_points) >=
         p.min_points;
}

bool
clearThreeFingerHand(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                     const GripperProfile& gripper, const CollisionParams& p, Grasp& g)
{
  if (collidesThreeFinger(xyz, camera, g, gripper, p, 0.0, 0.0,
                          gripper.finger_insertion_m))
    return false;
  g.insertion_m = gripper.finger_insertion_m;
  if (p.insertion_step_m > 0)
    for (double ins = gripper.finger_length_m - p.insertion_palm_standoff_m;
         ins > gripper.finger_insertion_m; ins -= p.insertion_step_m)
      if (!collidesThreeFinger(xyz, camera, g, gripper, p, 0.0, 0.0, ins)) {
        g.insertion_m = ins;
        break;
      }
  // Pre-grasp: every pad as far out as it goes while the opened hand, on its way in,
  // clears every observed point (each pad at least clearance_m outside its contact).
  double tight = 0;
  for (const Finger& f : g.fingers)
    tight = std::max(tight, f.stroke_m + gripper.clearance_m);
  const double max_s = gripper.three.max_stroke_m;
  double open = 0.0;
  for (double s = max_s; s > tight; s -= 0.5 * p.pregrasp_opening_step_m)
    if (!collidesThreeFinger(xyz, camera, g, gripper, p, s, gripper.pregrasp_backoff_m,
                             g.insertion_m)) {
      open = s;
      break;
    }
  double widest = 0;
  for (Finger& f : g.fingers) {
    f.pregrasp_stroke_m =
        std::min(max_s, std::max(open, f.stroke_m + gripper.clearance_m));
    widest = std::max(widest, f.pregrasp_stroke_m);
  }
  g.pregrasp_opening_m = 2.0 * widest;
  return true;
}

} // namespace stages
} // namespace edgegrasp
