/**
 * \file world.h
 * \brief A table-top scene as a MuJoCo 2.2 world: objects as free bodies that settle
 * under gravity, depth frames ray-cast from the simulated geometry (mj_ray), and the
 * parallel gripper of a gripper profile executing one grasp by the paper's protocol.
 *
 * World frame as in synth::Scene: z up, metres, table top at table_height_m. MuJoCo
 * headers stay in the .cpp files.
 */
#pragma once

#include <edgegrasp/gripper.h>
#include <edgegrasp/sim/physics.h>
#include <edgegrasp/synth/scene.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace edgegrasp {
namespace sim {

/** One object of the world: its shape, mass and current pose. */
struct Body {
  /** Index of the object in the original scene (0-based): its mOSD object id is
   * index + 2 and its label 10·(index + 2), whatever has been removed since. */
  int index = 0;
  synth::Primitive shape;
  double mass_kg = 0.2;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/** The camera, table and noise of `view` plus the bodies that are on the table now. */
struct WorldState {
  synth::Scene view;
  std::vector<Body> bodies;
};

/** The scene's objects at their scene poses with masses from `physics` (densities,
 * clamped) unless the scene gives mass_kg. */
WorldState
initialState(const synth::Scene& scene, const PhysicsProfile& physics);

/** Let the bodies come to rest (up to physics.settle_s, stopping early when every
 * speed is below 1 mm/s); bodies that fell below the table top are removed. False +
 * error when MuJoCo rejects the model or the simulation diverges. */
bool
settle(WorldState& state, const PhysicsProfile& physics, std::string& error);

/** The depth frame (and labels, ground-truth edges) the camera of state.view sees,
 * ray-cast against the simulated geometry, with the view's noise when enabled. */
bool
renderState(const WorldState& state, const PhysicsProfile& physics,
            synth::Rendering& out, std::string& error);

/** Empty when the simulator can build and drive this gripper, otherwise one sentence:
 * fingers under 2 mm thick or wide (they tunnel through objects at a 2 ms step), under
 * 2 mm of jaw travel, or a grip (2 pads · friction · grip force) that cannot carry an
 * object of the physics profile's max_mass_kg. */
std::string
simulatorGripperProblem(const GripperProfile& gripper, const PhysicsProfile& physics);

/** A grasp in the world frame, as the hand executes it. */
struct HandGoal {
  /** Grasp position (midpoint of the contacts), world frame. */
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /** Columns: third axis x, closing axis y, approach axis z (world frame). */
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  /** Opening of the jaws at the pre-grasp pose and during the approach (m). */
  double pregrasp_opening_m = 0.07;
  /** Stand-off of the pre-grasp pose along −approach (m). */
  double backoff_m = 0.10;
};

/** Convert a planned grasp (camera optical frame) into the world frame of `view`. */
HandGoal
handGoalFromGrasp(const synth::Scene& view, const Eigen::Vector3d& position_cam,
                  const Eigen::Matrix3d& rotation_cam, double pregrasp_opening_m,
                  double backoff_m);

/** Why a trial failed; Success when it did not. */
enum class Outcome {
  Success,
  BlockedApproach,   ///< the hand could not reach the grasp pose (stopped > 1 cm short)
  PushedApproach,    ///< the target moved > pushed_m before the fingers closed
  MissedClosing,     ///< after closing the target does not touch every pad
  DroppedLift,       ///< held after closing, not held at the top of the lift
  DroppedHold,       ///< held at the top of the lift, lost during the hold
  WrongObject,       ///< another object ended in the hand
  KnockedNeighbours, ///< the target was lifted but a neighbour was knocked over
  NoTarget,          ///< the grasp's contacts lie on no object (table or nothing)
  Diverged           ///< the contact solver diverged (the hand drove into something)
};

/** Stable snake_case name ("success", "pushed_approach", ...). */
const char*
outcomeName(Outcome o);

struct TrialResult {
  Outcome outcome = Outcome::MissedClosing;
  bool success = false;
  /** The object the grasp was planned on (mOSD id), 0 for none. */
  int target_object = 0;
  /** The object that ended in the hand (touching every pad, lifted), 0 for none. */
  int lifted_object = 0;
  /** Distance between the pads' inner faces after closing (m). */
  double closed_width_m = 0;
  /** Distance the hand stopped short of the grasp pose (m). */
  double reach_error_m = 0;
  /** How far the target moved during the approach (m). */
  double pushed_m = 0;
  /** Height gained by the target at the end (m). */
  double lift_m = 0;
  int knocked_neighbours = 0;
  double simulated_s = 0;
  double wall_s = 0;
};

/**
 * Execute one grasp: pre-grasp pose with the jaws at goal.pregrasp_opening_m → straight
 * approach to the grasp pose → force-limited close (grip_force_n per pad, fingers
 * coupled like a parallel linkage) → lift lift_height_m → hold hold_s. `target_object`
 * is the mOSD id the grasp was planned on (0 = none). `after`, when given, receives
 * the bodies' final poses without the lifted object (for clutter clearing). False +
 * error when the model cannot be built (e.g. a gripper the simulator cannot make).
 */
bool
runTrial(const WorldState& state, int target_object, const HandGoal& goal,
         const GripperProfile& gripper, const PhysicsProfile& physics,
         TrialResult& result, std::string& error, WorldState* after = nullptr);

/** The MJCF text of a world (with the hand when `goal` is given): for debugging and
 * for the tests that check what the simulator is given. */
std::string
worldXml(const WorldState& state, const PhysicsProfile& physics,
         const GripperProfile* gripper, const HandGoal* goal);

} // namespace sim
} // namespace edgegrasp
