/**
 * \file gripper.h
 * \brief Geometry and friction of a two-finger parallel gripper.
 */
#pragma once

#include <array>
#include <string>

namespace edgegrasp {

/**
 * \brief A parallel-jaw gripper, in the grasp frame of grasp.h.
 *
 * Each finger is a box finger_width_m (along the grasp x axis) × finger_thickness_m
 * (along the closing axis y) × finger_length_m (along the approach z). At the final
 * pose the finger tips reach finger_insertion_m beyond the contact points along the
 * approach, the inner faces stand clearance_m outside the contacts, and a palm box
 * palm_thickness_m deep closes the fingers' back ends.
 */
struct GripperProfile {
  std::string name = "baxter_parallel";
  /** Opening range of the jaws (m). Baxter electric gripper as in the paper: 2–7 cm. */
  double min_opening_m = 0.02;
  double max_opening_m = 0.07;
  double finger_width_m = 0.02;
  double finger_thickness_m = 0.01;
  double finger_length_m = 0.08;
  double finger_insertion_m = 0.015;
  double clearance_m = 0.005;
  double palm_thickness_m = 0.02;
  /** Coulomb friction at the pads; the friction cone half-angle is atan(mu). */
  double friction_coefficient = 0.5;
  /** Pre-grasp stand-off along −approach from the grasp position (m). */
  double pregrasp_backoff_m = 0.10;
  /** Normal force each pad applies when closed on an object (N); the closing drive is
   * force-limited to it (used by the simulator and written to the output). */
  double grip_force_n = 20.0;
  /** The tool centre point (robot.h): on the approach axis, this far behind the finger
   * tips toward the palm (m); 0 = between the finger tips. */
  double tcp_from_tip_m = 0.0;
  /** The TCP frame in the grasp frame (x, y, z, w; unit): identity keeps z along the
   * approach and y along the closing direction. */
  std::array<double, 4> tcp_rotation_xyzw = {0.0, 0.0, 0.0, 1.0};
  /** Lift after closing (m), straight up (robot.h, liftDirection()). */
  double lift_m = 0.10;

  /** Widest object the jaws close around: the full opening. The clearance belongs to
   * the pre-grasp opening (and the jaw_margin score term, which ranks such grasps
   * low), not to the object width: with exact widths, an object up to the full opening
   * fits when the approach is exact. Measured in simulation (README): widths within 5
   * mm of the full opening held in 62 % of perturbed trials, 7–8 cm with an 8.5 cm
   * gripper in 91 %. On mOSD, max_opening − clearance found 53.0 % (Robotiq) and 35.3 %
   * (Baxter) of the objects, the full opening 56.0 % and 39.2 %, at 100 % precision. */
  double
  maxObjectWidth() const
  {
    return max_opening_m;
  }

  /** Empty when valid, otherwise one sentence naming the bad field. */
  std::string
  validate() const;

  /** "No gripper constraint" (opening up to 30 cm, thin short fingers): the setting in
   * which the paper's Table 1 counts graspable objects. Same as
   * samples/grippers/unconstrained.yaml. */
  static GripperProfile
  unconstrained();
};

} // namespace edgegrasp
