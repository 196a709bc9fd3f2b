/**
 * \file robot.h
 * \brief Grasps as a robot controller takes them: tool-centre-point (TCP) poses for the
 * approach, the grasp and the lift, in the camera frame and — through the camera's
 * extrinsics — in the robot's base frame.
 *
 * The TCP frame is the grasp frame of grasp.h (z approach, y closing, x = y × z) moved
 * along z to the gripper's TCP, then turned by the profile's tcp_rotation (for a robot
 * whose TCP convention differs, e.g. x along the approach).
 */
#pragma once

#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace edgegrasp {

/** A rigid pose: position (m) and orientation (rotates frame vectors into the parent
 * frame). */
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/**
 * The camera optical frame (x right, y down, z forward) in the robot base frame, as a
 * hand-eye calibration gives it, plus an optional workspace box in the base frame.
 */
struct Extrinsics {
  std::string parent_frame = "base_link";
  std::string child_frame = "camera_depth_optical_frame";
  /** The camera origin in the base frame (m). */
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  /** Rotates camera-frame vectors into the base frame (unit). */
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  /** Grasps whose position lies outside [workspace_min, workspace_max] (base frame, m)
   * are dropped when has_workspace. */
  bool has_workspace = false;
  Eigen::Vector3d workspace_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d workspace_max = Eigen::Vector3d::Zero();

  Eigen::Vector3d
  pointToBase(const Eigen::Vector3d& p) const
  {
    return rotation * p + translation;
  }
  Eigen::Vector3d
  directionToBase(const Eigen::Vector3d& d) const
  {
    return rotation * d;
  }
  Pose
  toBase(const Pose& p) const
  {
    return {pointToBase(p.position), (rotation * p.orientation).normalized()};
  }
  /** True when `camera_point` lies in the workspace box (always true without one). */
  bool
  inWorkspace(const Eigen::Vector3d& camera_point) const;
  /** Empty when valid, else one sentence naming the bad field. */
  std::string
  validate() const;
};

/** What a controller executes for one grasp, TCP poses in one frame. */
struct RobotPoses {
  /** Approach start: the grasp TCP pose moved pregrasp_backoff_m back along the
   * approach, jaws at `pregrasp_opening_m`. */
  Pose pregrasp;
  /** Close here, from `pregrasp_opening_m` to the object's `width_m`. */
  Pose grasp;
  /** After closing: the grasp TCP pose moved lift_m along the lift direction. */
  Pose lift;
};

/**
 * TCP poses of `grasp` in the camera frame. The TCP lies on the approach axis,
 * tcp_from_tip_m behind the finger tips, which reach grasp.insertion_m past the
 * contacts: tcp = position + (insertion_m − tcp_from_tip_m)·approach. `lift_dir` (unit,
 * camera frame) is where the lift goes (liftDirection()).
 */
RobotPoses
robotPoses(const Grasp& grasp, const GripperProfile& gripper,
           const Eigen::Vector3d& lift_dir);

/** One box of the hand in the grasp frame (x third, y closing, z approach; origin at
 * the grasp position): its centre, its edge lengths (m) along its own axes, and their
 * rotation in the grasp frame (about z; identity for jaws and palms). */
struct HandBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/**
 * The hand as the collision test places it: the two fingers (jaws `opening_m` apart,
 * tips `insertion_m` past the contacts along the approach), then the palm behind them
 * when the profile has one. A three-finger hand: its three fingers by its layout, each
 * pad `opening_m`/2 from the hand axis, then its palm over their footprint. For
 * pictures, markers and viewers.
 */
std::vector<HandBox>
handBoxes(const GripperProfile& gripper, double opening_m, double insertion_m);

/**
 * Up, in the camera frame: the base frame's +z through the extrinsics (REP 103: z up);
 * without them the support plane's normal (away from the table, toward the camera);
 * without a support plane, back along the approach.
 */
Eigen::Vector3d
liftDirection(const Grasp& grasp, const SupportInfo& support,
              const Extrinsics* extrinsics);

} // namespace edgegrasp
