/**
 * \file benchmark_set.h
 * \brief The synthetic benchmark scenes (samples/scenes/bench) and the graspable face
 * pairs their geometry defines, for recall of graspable faces.
 */
#pragma once

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>
#include <edgegrasp/synth/scene.h>

#include <string>
#include <vector>

namespace edgegrasp {
namespace synth {

struct NamedScene {
  std::string name;
  Scene scene;
};

/** Deterministic set: boxes, cylinders, spheres, mixed, stacked and touching objects;
 * 2, 5, 9 and 16 objects; clean and noisy; Kinect v1 and Kinect One alternating. */
std::vector<NamedScene>
benchmarkSet();

/** A pair of opposite faces of one object that a gripper could close on: a box's two
 * faces normal to its x or y axis, a cylinder's or a sphere's diameter (horizontal). */
struct FacePair {
  int object = 0;          ///< mOSD object id (2 = first object)
  Eigen::Vector3d axis;    ///< closing axis, world frame (unit, horizontal)
  double separation_m = 0; ///< distance between the faces
};

/** Face pairs whose separation fits [min_opening_m, maxObjectWidth()] of the gripper
 * and whose object is visible (at least 200 labelled pixels in `labels`). */
std::vector<FacePair>
graspableFacePairs(const Scene& scene, const std::vector<std::uint32_t>& labels,
                   const GripperProfile& gripper);

/** A face pair counts as found when a grasp on its object closes along its axis (within
 * 20°) with a width within 1 cm of its separation. Returns how many pairs were found.
 */
std::size_t
facePairsFound(const Scene& scene, const std::vector<FacePair>& pairs,
               const std::vector<Grasp>& grasps, const std::vector<int>& grasp_objects);

/** Width error of one grasp against the geometry it closes on. */
struct WidthError {
  std::size_t grasp = 0; ///< index in the grasps
  int object = 0;
  Primitive::Type type = Primitive::Type::Box;
  double error_m = 0; ///< width_m − true extent (negative: the grasp is short)
  /** width_m − the span the grasp's pads close to (jawSpan): what the jaws touch when
   * the object is wider than the pads, as across a box's corner. */
  double jaw_error_m = 0;
};

/** Extent of an object along unit direction `d` (world frame, m): the distance between
 * the two jaw planes normal to `d` that touch it. */
double
extentAlong(const Primitive& p, const Eigen::Vector3d& d);

/** Distance (m) from world point `q` to the surface of `p` (unsigned: a contact point
 * 2 mm inside or outside the solid is 2 mm off). */
double
surfaceDistance(const Primitive& p, const Eigen::Vector3d& q);

/** For every grasp on an object of `scene` (grasp_objects[g] >= 2), width_m minus the
 * object's extent along the grasp's closing axis (the jaw planes that touch the whole
 * object), and width_m minus the span its pads close to: jawSpan over the pad faces of
 * `gripper` (finger_width_m across, from insertion_m − finger_length_m to insertion_m
 * along the approach, at the grasp's position). */
std::vector<WidthError>
widthErrors(const Scene& scene, const std::vector<Grasp>& grasps,
            const std::vector<int>& grasp_objects, const GripperProfile& gripper);

/** jawSpan of object `object` (mOSD id, >= 2) of `scene` under the pads of `gripper`
 * at `grasp` (camera frame): what its jaws close on. */
double
padSpan(const Scene& scene, const Grasp& grasp, int object,
        const GripperProfile& gripper);

/** Synthetic scenes know every object's geometry: a jaw grasp whose pads would close on
 * more than the hand opens (or less than it closes to) is no grasp, whatever width it
 * reports, and neither is one whose pads miss the object. Each grasp of `s` valid by
 * the labels (eval::judge) is judged again on its padSpan against [min_opening_m,
 * max_opening_m] (0: a miss); `s.valid` and `s.detected` are counted again.
 * Three-finger hands keep the labels' verdicts. */
void
judgeTrueWidths(const Scene& scene, const std::vector<Grasp>& grasps,
                const GripperProfile& gripper, eval::SceneScore& s);

/** The span of `p` between two pads closing along `closing` (world frame, unit): the
 * object's extent along `closing` over the part of it the pads sweep, the faces
 * |x·third| <= pad_width_m/2, x·approach in [pad_from_m, pad_to_m] around `centre`.
 * Exact along the axis, sampled every 0.5 mm over the face; 0 when the pads miss it. */
double
jawSpan(const Primitive& p, const Eigen::Vector3d& centre,
        const Eigen::Vector3d& closing, const Eigen::Vector3d& third,
        const Eigen::Vector3d& approach, double pad_width_m, double pad_from_m,
        double pad_to_m);

} // namespace synth
} // namespace edgegrasp
