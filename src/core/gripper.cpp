// Gripper profile checks and the unconstrained profile.
#include <edgegrasp/gripper.h>

#include <cmath>
#include <sstream>

namespace edgegrasp {

double
ThreeFingerLayout::angleDeg(int k) const
{
  if (kind == Kind::Centric)
    return 120.0 * k;
  return k == 0 ? 0.0 : k == 1 ? 180.0 - 0.5 * spread_deg : 180.0 + 0.5 * spread_deg;
}

double
ThreeFingerLayout::offsetM(int k) const
{
  if (kind == Kind::Centric || k == 0)
    return 0.0;
  // Fingers 1 and 2 face the thumb; their lines pass the axis on either side.
  return (k == 1 ? 0.5 : -0.5) * finger_spacing_m;
}

namespace {

std::string
validateThree(const GripperProfile& g)
{
  std::ostringstream e;
  const ThreeFingerLayout& t = g.three;
  if (!(t.min_stroke_m >= 0 && std::isfinite(t.min_stroke_m)))
    e << "gripper min_stroke_m must be >= 0 m, got " << t.min_stroke_m;
  else if (!(t.max_stroke_m > t.min_stroke_m && t.max_stroke_m <= 0.5))
    e << "gripper max_stroke_m must exceed min_stroke_m and be at most 0.5 m, got "
      << t.max_stroke_m;
  else if (t.kind == ThreeFingerLayout::Kind::Opposed &&
           !(t.spread_deg >= 0 && t.spread_deg <= 150))
    e << "gripper spread_deg must be in [0, 150] deg, got " << t.spread_deg;
  else if (t.kind == ThreeFingerLayout::Kind::Opposed &&
           !(t.finger_spacing_m >= 0 && t.finger_spacing_m <= 2 * t.max_stroke_m))
    e << "gripper finger_spacing_m must be in [0, 2 max_stroke_m], got "
      << t.finger_spacing_m;
  else if (t.kind == ThreeFingerLayout::Kind::Opposed && t.spread_deg < 10 &&
           t.finger_spacing_m < g.finger_width_m)
    e << "gripper fingers 1 and 2 would overlap: with spread_deg under 10 deg "
         "finger_spacing_m must be at least finger_width_m ("
      << g.finger_width_m << " m), got " << t.finger_spacing_m;
  else if (t.kind == ThreeFingerLayout::Kind::Opposed && t.linked && t.spread_deg < 10)
    e << "gripper linked must be false for an opposed layout with spread_deg under 10 "
         "deg: fingers 1 and 2 closing side by side cannot share one stroke with the "
         "thumb";
  else if (t.kind == ThreeFingerLayout::Kind::Centric && !t.linked)
    e << "gripper layout centric moves its jaws together: linked must be true";
  else if (!(t.friction_margin_deg >= 0 &&
             t.friction_margin_deg < std::atan(g.friction_coefficient) * 180.0 / M_PI))
    e << "gripper friction_margin_deg must be in [0, "
      << std::atan(g.friction_coefficient) * 180.0 / M_PI
      << ") deg (inside the friction cone of friction_coefficient "
      << g.friction_coefficient << "), got " << t.friction_margin_deg;
  else if (std::abs(g.min_opening_m - 2 * t.min_stroke_m) > 1e-9 ||
           std::abs(g.max_opening_m - 2 * t.max_stroke_m) > 1e-9)
    e << "gripper min/max_opening_m of a three_finger hand are twice its strokes";
  return e.str();
}

} // namespace

std::string
GripperProfile::validate() const
{
  std::ostringstream e;
  auto pos = [&](double v, const char* f) {
    if (!(v > 0 && std::isfinite(v)) && e.str().empty())
      e << "gripper " << f << " must be a finite length > 0 m, got " << v;
  };
  if (!(min_opening_m >= 0 && std::isfinite(min_opening_m)))
    e << "gripper min_opening_m must be >= 0 m, got " << min_opening_m;
  pos(max_opening_m, "max_opening_m");
  pos(finger_width_m, "finger_width_m");
  pos(finger_thickness_m, "finger_thickness_m");
  pos(finger_length_m, "finger_length_m");
  if (e.str().empty() && kind == Kind::ThreeFinger)
    e << validateThree(*this);
  if (e.str().empty() && !(maxObjectWidth() > min_opening_m))
    e << "gripper max_opening_m must exceed min_opening_m";
  if (e.str().empty() &&
      !(finger_insertion_m >= 0 && finger_insertion_m < finger_length_m))
    e << "gripper finger_insertion_m must be in [0, finger_length_m)";
  if (e.str().empty() && !(clearance_m >= 0 && palm_thickness_m >= 0))
    e << "gripper clearance_m and palm_thickness_m must be >= 0 m";
  if (e.str().empty() && !(friction_coefficient > 0 && friction_coefficient < 10))
    e << "gripper friction_coefficient must be in (0, 10), got "
      << friction_coefficient;
  if (e.str().empty() && !(pregrasp_backoff_m >= 0 && pregrasp_backoff_m < 2))
    e << "gripper pregrasp_backoff_m must be in [0, 2) m, got " << pregrasp_backoff_m;
  if (e.str().empty() && !(grip_force_n > 0 && std::isfinite(grip_force_n)))
    e << "gripper grip_force_n must be a finite force > 0 N, got " << grip_force_n;
  if (e.str().empty() && !(tcp_from_tip_m >= 0 && tcp_from_tip_m <= 1))
    e << "gripper tcp_from_tip_m must be in [0, 1] m, got " << tcp_from_tip_m;
  if (e.str().empty() && !(lift_m >= 0 && lift_m <= 1))
    e << "gripper lift_m must be in [0, 1] m, got " << lift_m;
  if (e.str().empty()) {
    const auto& q = tcp_rotation_xyzw;
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(n - 1.0) <= 1e-3))
      e << "gripper tcp_rotation_xyzw must be a unit quaternion (norm " << n << ")";
  }
  return e.str();
}

GripperProfile
GripperProfile::unconstrained()
{
  GripperProfile g;
  g.name = "unconstrained";
  g.min_opening_m = 0.0;
  g.max_opening_m = 0.30;
  g.finger_width_m = 0.02;
  g.finger_thickness_m = 0.005;
  g.finger_length_m = 0.03;
  g.finger_insertion_m = 0.005;
  g.clearance_m = 0.002;
  g.palm_thickness_m = 0.0;
  g.friction_coefficient = 0.5;
  g.pregrasp_backoff_m = 0.10;
  return g;
}

} // namespace edgegrasp
