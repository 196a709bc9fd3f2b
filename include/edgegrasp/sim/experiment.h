/**
 * \file experiment.h
 * \brief The simulated robot experiments: single objects at several poses (top-K grasps
 * each), clutter clearing (plan, execute rank 1, remove what was lifted, re-render,
 * repeat), and robustness under seeded pose perturbations (Dex-Net's robust success).
 *
 * Every trial starts from a settled world; the frame the planner sees is ray-cast from
 * the simulated geometry. Results are ordered by input, whatever the thread count, and
 * a seed fixes everything except the timings.
 */
#pragma once

#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/sim/world.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace edgegrasp {
namespace sim {

/** A scene to run, with the kind it is reported under (boxes, cylinders, ...). */
struct SceneInput {
  std::string name;
  std::string kind;
  synth::Scene scene;
};

/** "boxes" from "bench_00_boxes_02_clean_kinect_v1"; "sample" otherwise. */
std::string
sceneKindFromName(const std::string& name);

struct ExperimentOptions {
  bool single = true, clutter = true, robust = true;
  /** Single objects: grasps executed per object pose (ranks 1..top_k). */
  int top_k = 3;
  /** Single objects: poses per object (turned by 37° and moved ±4 cm per pose; the CLI
   * allows at most 8, which keeps every pose within 16 cm of the scene's). */
  int poses = 2;
  /** Robustness: perturbed executions of each single-object rank-1 grasp. */
  int perturbations = 5;
  double sigma_m = 0.005;
  double sigma_deg = 5.0;
  /** Clutter clearing runs on scenes with at least this many objects. */
  int clutter_min_objects = 2;
  std::uint32_t seed = 1;
  int threads = 2;
  /** How wide the jaws open before the approach: the planner's pregrasp_opening_m, the
   * contact width plus twice the clearance ("tight"), or fully ("full"). */
  enum class Opening { Planned, Tight, Full };
  Opening opening = Opening::Planned;
  /** Insert the fingers only the profile's finger_insertion_m past the contacts instead
   * of the grasp's planned insertion_m (to measure what the planned depth changes). */
  bool fixed_insertion = false;
  /** Folder receiving overlay PNGs (first pose / first attempt of every scene); empty =
   * none. */
  std::string overlay_dir;
  /** Folder receiving the same frames as labelled organized PCDs (mOSD labels), which
   * edgegrasp_eval scores like any labelled set; empty = none. */
  std::string frame_dir;
  /** Called after each finished unit of work (done, total, what). */
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
};

/** One executed grasp. */
struct TrialRecord {
  std::string mode; ///< "single", "clutter" or "robust"
  std::string scene, scene_kind;
  int scene_objects = 0;
  /** Single / robust: the object's index in its scene (0-based) and the pose; clutter:
   * the attempt number (1-based). */
  int object_index = -1, pose = 0, attempt = 0;
  /** Kind of the target: box, cylinder, sphere, or none. */
  std::string object_kind;
  int rank = 0;
  double score = 0;
  /** −1 when the grasp ran as planned. */
  int perturbation = -1;
  Eigen::Vector3d perturb_translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d perturb_rotation_deg = Eigen::Vector3d::Zero();
  double planned_width_m = 0, pregrasp_opening_m = 0, insertion_m = 0;
  /** The planned grasp's approach and closing axes in the world frame (z up). */
  Eigen::Vector3d approach_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d closing_world = Eigen::Vector3d::Zero();
  /** Edge types of the two contacts, e.g. "DD+CD_CONVEX". */
  std::string contact_types;
  TrialResult result;
};

/** A single-object pose or clutter frame that got no grasp at all. */
struct NoGrasp {
  std::string mode, scene, scene_kind, object_kind, reason;
  int object_index = -1, pose = 0, attempt = 0;
};

/** One clutter-clearing run. */
struct ClutterRun {
  std::string scene, scene_kind;
  int objects = 0, attempts = 0, successes = 0, cleared = 0, lost = 0;
  /** Objects the gripper can span at all: a box's smaller horizontal extent, a
   * cylinder's or sphere's diameter within [min_opening_m, maxObjectWidth()]. */
  int graspable = 0;
  /** Why it ended: "table clear", "two failures in a row", "no grasp", "attempt limit".
   */
  std::string ended;
};

struct ExperimentResult {
  std::vector<TrialRecord> trials;
  std::vector<NoGrasp> no_grasp;
  std::vector<ClutterRun> clutter;
  double wall_single_s = 0, wall_clutter_s = 0, wall_robust_s = 0;
};

/** Run the modes the options ask for. False + error on invalid options, profiles or a
 * scene the simulator cannot build. */
bool
runExperiment(const std::vector<SceneInput>& scenes, const GripperProfile& gripper,
              const PhysicsProfile& physics, const PlannerParams& planner,
              const ExperimentOptions& options, ExperimentResult& result,
              std::string& error);

} // namespace sim
} // namespace edgegrasp
