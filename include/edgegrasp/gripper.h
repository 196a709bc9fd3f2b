/**
 * \file gripper.h
 * \brief Geometry and friction of the hand: a two-finger parallel gripper, or a
 * three-finger hand (one finger opposing two, or three jaws at 120°).
 */
#pragma once

#include <array>
#include <string>

namespace edgegrasp {

/**
 * \brief Where the three fingers of a three-finger hand stand and how they close, on
 * the approach plane (the palm plane), about the hand axis.
 *
 * Finger k closes along cos(a_k)·y + sin(a_k)·x of the grasp frame, a_k =
 * angleDeg(k) (finger 0, the thumb, along y: the grasp's closing axis), from the far
 * side of the hand axis: d_k = −(its closing direction) points from the axis to it.
 * Its line of action runs offsetM(k) to the side of the axis (along approach × d_k),
 * and its pad centre stands a stroke from the axis along d_k when it touches: each
 * finger closes until it touches (independent, as underactuated fingers do), or all
 * three move together (linked, a centric jaw).
 */
struct ThreeFingerLayout {
  enum class Kind {
    Opposed, ///< finger 0 (the thumb) opposing fingers 1 and 2, spread about 180°
    Centric  ///< three jaws at 0°, 120°, 240°, linked
  };
  Kind kind = Kind::Opposed;
  /** Opposed: the angle between the closing directions of fingers 1 and 2 (deg); they
   * stand at 180° ± spread/2. */
  double spread_deg = 60.0;
  /** Opposed: distance between the lines of action of fingers 1 and 2 at the hand
   * axis (m); 0 = both through the axis (Barrett-like), > 0 = side by side
   * (Robotiq-3F-like, with spread 0). */
  double finger_spacing_m = 0.0;
  /** Radial distance of a pad from the hand axis: [min, max] (m). */
  double min_stroke_m = 0.0;
  double max_stroke_m = 0.05;
  /** The fingers move together (one stroke for all three). */
  bool linked = false;
  /** Each finger's closing direction at least this far inside its contact's friction
   * cone (deg; below atan(friction_coefficient)); with PairParams::AngleTest::Fixed it
   * is taken off angle_tolerance_deg instead. Linked jaws push with one force each
   * and cannot load one jaw more than another: in simulation centric jaws on a box,
   * two of them 30° off the faces' normals against a 31° cone, mostly slipped. */
  double friction_margin_deg = 0.0;

  /** Angle of finger k (deg) and the offset of its line of action (m). */
  double
  angleDeg(int k) const;
  double
  offsetM(int k) const;
};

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
  enum class Kind {
    Parallel,   ///< two jaws closing along the grasp y axis (min/max_opening_m)
    ThreeFinger ///< three fingers on the approach plane (`three_finger`)
  };
  Kind kind = Kind::Parallel;
  std::string name = "baxter_parallel";
  /** ThreeFinger only. The finger boxes are as below, one per finger, the thickness
   * along its closing direction; the palm, palm_thickness_m deep, covers the fingers'
   * footprint. min/max_opening_m are twice the strokes. */
  ThreeFingerLayout three;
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

  bool
  threeFinger() const
  {
    return kind == Kind::ThreeFinger;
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
