// TCP poses of a grasp and the camera-to-base transform (include/edgegrasp/robot.h).
#include <edgegrasp/robot.h>

#include <cmath>
#include <sstream>

namespace edgegrasp {

bool
Extrinsics::inWorkspace(const Eigen::Vector3d& camera_point) const
{
  if (!has_workspace)
    return true;
  const Eigen::Vector3d p = pointToBase(camera_point);
  return (p.array() >= workspace_min.array()).all() &&
         (p.array() <= workspace_max.array()).all();
}

std::string
Extrinsics::validate() const
{
  std::ostringstream e;
  if (parent_frame.empty() || child_frame.empty())
    e << "extrinsics parent_frame and child_frame must be named";
  else if (!translation.allFinite() || translation.norm() > 100.0)
    e << "extrinsics translation_m must be finite and within 100 m of the base";
  else if (!rotation.coeffs().allFinite() || std::abs(rotation.norm() - 1.0) > 1e-6)
    e << "extrinsics rotation must be a unit quaternion";
  else if (has_workspace && !(workspace_min.allFinite() && workspace_max.allFinite() &&
                              (workspace_max.array() > workspace_min.array()).all()))
    e << "extrinsics workspace max must exceed min on every axis";
  return e.str();
}

RobotPoses
robotPoses(const Grasp& g, const GripperProfile& gripper,
           const Eigen::Vector3d& lift_dir)
{
  const Eigen::Quaterniond tcp_turn(
      gripper.tcp_rotation_xyzw[3], gripper.tcp_rotation_xyzw[0],
      gripper.tcp_rotation_xyzw[1], gripper.tcp_rotation_xyzw[2]);
  const Eigen::Quaterniond q = (g.orientation * tcp_turn.normalized()).normalized();
  RobotPoses r;
  r.grasp.position = g.position + (g.insertion_m - gripper.tcp_from_tip_m) * g.approach;
  r.grasp.orientation = q;
  r.pregrasp.position = r.grasp.position - gripper.pregrasp_backoff_m * g.approach;
  r.pregrasp.orientation = q;
  r.lift.position = r.grasp.position + gripper.lift_m * lift_dir.normalized();
  r.lift.orientation = q;
  return r;
}

std::vector<HandBox>
handBoxes(const GripperProfile& gr, double opening_m, double insertion_m)
{
  const double half_open = 0.5 * opening_m, t = gr.finger_thickness_m;
  const double len = gr.finger_length_m;
  std::vector<HandBox> boxes;
  if (gr.threeFinger()) {
    for (int f = 0; f < 3; ++f) {
      // Finger f closes along cos(a) y + sin(a) x; it stands on the opposite side.
      const double a = gr.three.angleDeg(f) * M_PI / 180.0;
      const Eigen::Vector3d out(-std::sin(a), -std::cos(a), 0.0);
      const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(out);
      HandBox b;
      b.centre = (half_open + 0.5 * t) * out + gr.three.offsetM(f) * side +
                 Eigen::Vector3d(0, 0, insertion_m - 0.5 * len);
      b.size = Eigen::Vector3d(gr.finger_width_m, t, len);
      // The box's y along `out`: the jaw box turned by -a about z.
      b.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitZ()));
      boxes.push_back(b);
    }
    if (gr.palm_thickness_m > 0) {
      // The palm covers the fingers' footprint, as the collision test has it.
      Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
      for (const HandBox& b : boxes)
        for (int c = 0; c < 4; ++c) {
          const Eigen::Vector3d corner =
              b.centre +
              b.rotation * Eigen::Vector3d(((c & 1) ? 0.5 : -0.5) * b.size.x(),
                                           ((c & 2) ? 0.5 : -0.5) * b.size.y(), 0.0);
          lo = lo.cwiseMin(corner.head<2>());
          hi = hi.cwiseMax(corner.head<2>());
        }
      boxes.push_back(
          {Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()),
                           insertion_m - len - 0.5 * gr.palm_thickness_m),
           Eigen::Vector3d(hi.x() - lo.x(), hi.y() - lo.y(), gr.palm_thickness_m),
           Eigen::Quaterniond::Identity()});
    }
    return boxes;
  }
  for (const double s : {-1.0, 1.0})
    boxes.push_back(
        {Eigen::Vector3d(0, s * (half_open + 0.5 * t), insertion_m - 0.5 * len),
         Eigen::Vector3d(gr.finger_width_m, t, len), Eigen::Quaterniond::Identity()});
  if (gr.palm_thickness_m > 0)
    boxes.push_back(
        {Eigen::Vector3d(0, 0, insertion_m - len - 0.5 * gr.palm_thickness_m),
         Eigen::Vector3d(gr.finger_width_m, 2 * (half_open + t), gr.palm_thickness_m),
         Eigen::Quaterniond::Identity()});
  return boxes;
}

Eigen::Vector3d
liftDirection(const Grasp& g, const SupportInfo& support, const Extrinsics* extrinsics)
{
  if (extrinsics)
    return extrinsics->rotation.conjugate() * Eigen::Vector3d::UnitZ();
  if (support.found)
    return support.normal.normalized(); // toward the camera: away from the table
  return -g.approach;
}

} // namespace edgegrasp
