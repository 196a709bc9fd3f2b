/**
 * \file planner_stages.h
 * \brief The method stages behind GraspPlanner::plan (METHOD.md steps 6–12), one
 * function each, for tests, pictures and callers that build their own pipeline.
 *
 * plan() is exactly: labelEdges → extractSegments → findPairs → findSupportPlane → for
 * every pair (contactRegions → centreDistance → interiorContinuity →
 * approachPlanePixels → fitApproachPlane → closingAxis → up to four tries
 * (for two arcs of depth edges: silhouetteClosing's axis on a circle, closingAxis' on a
 * circle, silhouetteClosing's on the outermost points, closingAxis' on them; for other
 * pairs: closingAxis' on a circle, then on the outermost points; a circle is
 * rimContacts' or else uprightContacts' (on chainPoints, found once per pair when first
 * needed), the outermost points placeContacts'; the points are tried only when no
 * circle fitted, nothing after a silhouette's circle), each → graspPose → onSupport →
 * inWorkspace → clearHand (with beneathObject) → scoreGrasp, the first kept grasp
 * ending them), then for every long segment rimPinch → onSupport → inWorkspace →
 * clearHand (without beneathObject) → scoreGrasp (jaws only, RimParams::enabled) →
 * rankGrasps over both. With a three-finger hand, findTriples and for every triple
 * (threeFingerGrasp → onSupport → inWorkspace → clearThreeFingerHand (with
 * beneathObject) → scoreGrasp) stand in for the pairs. No PCL header is included here.
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/filters/organized_xyz.h>
#include <edgegrasp/grasp.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/gripper.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace edgegrasp {
namespace stages {

// --- the scene: support plane and workspace ---------------------------------------

/** The plane the objects stand on, n·p + offset = 0 with n toward the camera. */
struct SupportPlane {
  bool found = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  double inlier_ratio = 0; ///< of the sampled points

  /** Signed distance of p (m), positive on the camera's side. */
  double
  distance(const Eigen::Vector3d& p) const
  {
    return normal.dot(p) + offset;
  }
};

/** RANSAC (fixed seed) on a grid sample of the frame; the largest plane counts as the
 * support when at least support_min_inlier_ratio of the sample lies on it and at least
 * 1 % of the sample stands in front of it (on the camera's side). */
SupportPlane
findSupportPlane(const filters::OrganizedXYZ& xyz, const SceneParams& params);

/** Inlier distance at the depth of p: support_distance_m · z², floored. */
double
supportTolerance(const Eigen::Vector3d& p, const SceneParams& params);

/** True when both contacts of `grasp` lie on the support plane or beneath it (behind
 * it as the camera sees it: the floor beyond a table's edge). */
bool
onSupport(const Grasp& grasp, const SupportPlane& support, const SceneParams& params);

/** True when the grasp position lies inside the workspace depth range and, with the
 * robot cell's box, inside that box (base frame). */
bool
inWorkspace(const Grasp& grasp, const SceneParams& params);

// --- step 6: segments --------------------------------------------------------------

/** How many pixels carry each edge type. */
struct EdgePixelCounts {
  std::size_t dd = 0, cd_convex = 0, cd_concave = 0;
};

/** Chains → segments. `labels` as from filters::labelEdges. `counts`, when given, gets
 * the labelled pixels of each type, counted in the same pass that gathers the chains'
 * pixels. `edge_pixels`, when given, lists every pixel with a DD or CD bit in index
 * order (as labelEdges lists them): the pass then walks it instead of the frame. */
void
extractSegments(const filters::OrganizedXYZ& xyz,
                const std::vector<std::uint32_t>& labels, const SegmentParams& params,
                std::vector<Segment>& segments, std::size_t& chains,
                EdgePixelCounts* counts = nullptr,
                const std::vector<std::size_t>* edge_pixels = nullptr);

/** Ids of the segments at least min_segment_px long, in id order. */
std::vector<int>
longSegments(const std::vector<Segment>& segments, const SegmentParams& params);

/** Median valid depth of every segment's pixels (m), indexed by id; 1 m when none. */
std::vector<float>
segmentDepths(const filters::OrganizedXYZ& xyz, const std::vector<Segment>& segments);

// --- step 8: pairs -----------------------------------------------------------------

/** A segment pair that passed the image-space tests. */
struct PairCandidate {
  int i = -1, j = -1; ///< segment ids
  /** The finger force direction on each segment (its normal, toward the other). */
  Eigen::Vector2f n[2];
  /** Contact region on each segment, in px along its fitted direction from p0. */
  float lo[2] = {0, 0}, hi[2] = {0, 0};
  /** Worst angle between the joining line and a contact normal (friction test), or
   * the angle between the normals (fixed-tolerance test), degrees. */
  float worst_angle_deg = 0;
};

/** Half-angle (deg) the pair must stay within: atan(mu) for the friction-cone test,
 * angle_tolerance_deg for the fixed test. */
double
angleLimitDeg(const PairParams& params, const GripperProfile& gripper);

/** All pairs of `ids` that pass the angle, overlap, relative-position, image-distance
 * and friction tests; counts each pass in `stats`. `depth_m` from segmentDepths. With
 * `rejected`, every pair that failed one of them is appended there, with the stage it
 * failed and the segments' midpoints (PlannerParams::record_candidates). */
std::vector<PairCandidate>
findPairs(const std::vector<Segment>& segments, const std::vector<int>& ids,
          const std::vector<float>& depth_m, const CameraIntrinsics& camera,
          const GripperProfile& gripper, const PairParams& params, PlanStats& stats,
          std::vector<CandidateRecord>* rejected = nullptr);

// --- step 9: contacts --------------------------------------------------------------

/** The contact region of one segment of a pair, after the mixed-pixel fix. */
struct ContactRegion {
  /** Region pixels after the fix, ordered along the segment. */
  std::vector<Eigen::Vector2i> pixels;
  /** Their 3D points (valid ones only), metres. */
  std::vector<Eigen::Vector3d> points;
  /** Contact point: the mean, then (placeContacts) the point the closing jaw touches.
   */
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  /** First and last pixel: [u1, v1, u2, v2]. */
  Eigen::Vector4d px_segment = Eigen::Vector4d::Zero();
  /** 3D distance from the first to the last valid point (m). */
  double length_m = 0;
  /** 3D points of the segments next to the region's one along its edge chain
   * (chainPoints): the rest of a rim past a chord, the side of a can below its rim.
   * uprightContacts fits them with the region's points. Empty unless filled. */
  std::vector<Eigen::Vector3d> beside;
};

/** METHOD step 9 mixed-pixel fix: from DD pixel (u, v), walk along the inward normal
 * `n` to the strongest depth step and return the first pixel past it (plus the inset).
 * When the pixel outside has no depth (a shadow gap), only a step that passes `edges`'
 * jump test counts; without one the pixel itself is the contact. Convex CD pixels (`dd`
 * false) are on the surface already. */
Eigen::Vector2i
fixMixedPixel(const filters::OrganizedXYZ& xyz, int u, int v, const Eigen::Vector2f& n,
              bool dd, const ContactParams& params, const filters::EdgeParams& edges);

/** fixMixedPixel of every pixel of some DD segments, each along one or both of its
 * normals (±Segment::normal), for the candidates that share a segment: a frame's
 * triples fix each pixel several times over (mOSD test57, three_finger_opposed: 10 199
 * fixes of 2 875 distinct pixels). Filled before the candidates are planned;
 * read-only, and so safe to share between threads, after. */
class MixedPixelFixes {
public:
  /** Fixes the pixels of segment s (segments[s.id]) along n, once; nothing when s is
   * not DD or n is neither s.normal nor −s.normal. */
  void
  add(const filters::OrganizedXYZ& xyz, const Segment& s, const Eigen::Vector2f& n,
      const ContactParams& params, const filters::EdgeParams& edges);

  /** s's pixels fixed along n, in the order of s.pixels; null when not added. */
  const std::vector<Eigen::Vector2i>*
  find(const Segment& s, const Eigen::Vector2f& n) const;

private:
  /** Per segment id: the pixels fixed along +normal and along −normal (empty: not
   * added). */
  std::vector<std::array<std::vector<Eigen::Vector2i>, 2>> fixed_;
};

/** Both contact regions of `pair`; false when either has too few valid points or is
 * longer than max_contact_length_m. */
bool
contactRegions(const filters::OrganizedXYZ& xyz, const std::vector<Segment>& segments,
               const PairCandidate& pair, const ContactParams& params,
               const filters::EdgeParams& edges, std::array<ContactRegion, 2>& regions);

/** Distance between the two regions' centres (m): an upper bound of the width a jaw
 * spans on a straight edge pair, for rejecting pairs before the plane fit. */
double
centreDistance(const std::array<ContactRegion, 2>& regions);

/** The 3D points of the segments next to segment `id` along its edge chain: those of
 * its type whose end pixel is its first or last one (extractSegments splits a chain
 * there), up to `hops` segments each way, each DD pixel moved onto the object by
 * fixMixedPixel along its own segment's object side. A rim's outline is split into
 * straight chords of 9–17 px; the chords next to a region's show the circle it lies
 * on. */
void
chainPoints(const filters::OrganizedXYZ& xyz, const std::vector<Segment>& segments,
            int id, int hops, const ContactParams& params,
            const filters::EdgeParams& edges, std::vector<Eigen::Vector3d>& out);

/** Moves each region's centre along `closing` (unit, from region 0 toward region 1) to
 * the outermost of its points under the finger pad (10th percentile), where a jaw
 * closing along that axis first touches. The pad face is finger_width_m wide across the
 * axis and reaches along `approach` (unit, normal to `closing`) from finger_insertion_m
 * − finger_length_m to `deepest_insertion_m` (the deepest the fingers may go; the
 * insertion is chosen later, by the collision test), on the line through both
 * centres. DD contacts also move one pixel's footprint outward (the silhouette lies
 * beyond the last pixel centre that sees the object). A region with no point on the pad
 * face (two regions far apart along the approach, beyond a short finger's reach) takes
 * the outermost of all its points. Returns the width (centre 1 − centre 0)·closing
 * (m). */
double
placeContacts(std::array<ContactRegion, 2>& regions, const Eigen::Vector3d& closing,
              const Eigen::Vector3d& approach, const std::array<bool, 2>& dd,
              const CameraIntrinsics& camera, const GripperProfile& gripper,
              double deepest_insertion_m);

// --- step 10: interior and approach plane -------------------------------------------

/** The image quadrilateral between the two contact regions: a0→a1 on region 0 and
 * b0→b1 on region 1, with b0 facing a0. `path_a`/`path_b` (interiorQuad() sets them)
 * are the regions' pixels in order a0→a1 and b0→b1: an interior line ends on the pixel
 * at its fraction of a path when that pixel lies within 2 px of the straight side,
 * else on the straight side. Where a region follows an edge that bends a little (a
 * box's corner, a stereo camera's ragged outline) its straight side leaves the object
 * across the region's own edge, and lines ending there would start broken. A region
 * that leaves it by more has stepped onto another object (a wider one stacked flush
 * under the target), and there the straight side is what a flat pad spans. */
struct InteriorQuad {
  Eigen::Vector2d a0, a1, b0, b1;
  std::vector<Eigen::Vector2d> path_a, path_b;

  /** The ends of the line at fraction s (0..1) along both sides. */
  void
  lineAt(double s, Eigen::Vector2d& e0, Eigen::Vector2d& e1) const;
};

InteriorQuad
interiorQuad(const std::array<ContactRegion, 2>& regions);

/** What lies between the contacts. */
enum class Interior {
  Continuous, ///< one face: fewer than two of five lines are broken
  Occluded,   ///< broken only by something in front of the face (an object on top)
  Broken      ///< a gap, a crease or an edge: two surfaces, not one to squeeze
};

/** With `tell_occluded` false, broken lines are not walked again to tell an occluder
 * apart: the result is Continuous or Broken.
 *
 * Five lines from region 0 to region 1, each broken by a depth jump, a DD or concave
 * CD label, or mostly missing depth (away from its ends). A broken line is occluded
 * when nothing on it lies behind the depth interpolated between its ends, something
 * lies in front by more than the jump threshold with the face showing on both sides
 * of it, and every edge on the face is within four samples of that occluder. */
Interior
interiorContinuity(const filters::OrganizedXYZ& xyz,
                   const std::vector<std::uint32_t>& labels, const InteriorQuad& quad,
                   const filters::EdgeParams& edges, bool tell_occluded = true);

/** interiorContinuity(...) == Interior::Continuous. */
bool
interiorContinuous(const filters::OrganizedXYZ& xyz,
                   const std::vector<std::uint32_t>& labels, const InteriorQuad& quad,
                   const filters::EdgeParams& edges);

/** Pixels the approach plane is fitted to: both regions and a grid (interior_step_px)
 * over the quadrilateral, valid ones only, each once, sorted. With `skip_nearer`, grid
 * pixels nearer than the depth interpolated across the quadrilateral by more than its
 * jump threshold are left out (an occluded interior: the occluder is not the face). */
void
approachPlanePixels(const filters::OrganizedXYZ& xyz,
                    const std::array<ContactRegion, 2>& regions,
                    const InteriorQuad& quad, const PlaneParams& params,
                    std::vector<int>& pixels,
                    const filters::EdgeParams* skip_nearer = nullptr);

/** A plane n·p + offset = 0 fitted by PCL's SAC plane model. */
struct ApproachPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  double rms_m = 0; ///< RMS distance of the inliers
  double inlier_ratio = 0;
};

/** RANSAC plane (fixed seed) through `pixels`, refined on its inliers; false when the
 * points are (nearly) collinear or the inlier ratio is under min_inlier_ratio. */
bool
fitApproachPlane(const filters::OrganizedXYZ& xyz, const std::vector<int>& pixels,
                 const PlaneParams& params, ApproachPlane& plane);

/** The closing axis in the approach plane: perpendicular to the contact edges (the
 * mean 3D direction of both regions, projected into the plane), pointing from region 0
 * toward region 1. Jaw pads normal to it lie flat on the faces of a box and touch a
 * rim at the ends of its diameter. False when it is undefined (the edges run along the
 * approach, or the regions lie one behind the other) or when two straight regions are
 * not parallel within 2·angle_limit_deg (angleLimitDeg: the friction cone). */
bool
closingAxis(const std::array<ContactRegion, 2>& regions, const ApproachPlane& plane,
            const ContactParams& params, double angle_limit_deg,
            Eigen::Vector3d& closing);

/** Two depth-edge regions that are both arcs (a sphere's silhouette, a lying
 * cylinder's, a bowl's seen from the side): a jaw closing on a round silhouette first
 * touches it where the surface is tangent to the viewing ray, so the closing axis must
 * lie across that ray. `across_ray` is `closing` (from closingAxis) without its part
 * along the ray through the regions' midpoint, pointing from region 0 toward region 1.
 * In the approach plane of a round surface the axis leans along the ray, and the jaws
 * touch the object beyond the silhouette points: the spheres' widths of the synthetic
 * set came out up to 25 mm short. False when a region is straight (isStraight: a box's
 * or an upright cylinder's silhouette, where closingAxis' axis is the faces' normal) or
 * has fewer than three points, or when the axis mostly runs along the ray (less than
 * half of it is left, or what is left no longer points from region 0 toward region 1).
 */
bool
silhouetteClosing(const std::array<ContactRegion, 2>& regions,
                  const Eigen::Vector3d& closing, Eigen::Vector3d& across_ray);

/** Two regions that are arcs of one circle (a sphere's silhouette, a rim seen whole)
 * close on its diameter: the circle fitted to both regions' points in the plane normal
 * to `normal` (least squares, algebraic), each region's centre moved onto the line
 * along `closing` through the circle's centre, at centre ∓ radius (region 0 first), a
 * DD contact one pixel's footprint further out as in placeContacts; each centre pixel
 * follows its contact. Returns the width, or −1 (regions unchanged) when a region is
 * straight (isStraight) or has fewer than five points, when the points lie more than
 * max(1.5 mm, 5 % of the radius) RMS off the circle, or when the two regions are not
 * on either side of its centre along the axis (their means at least half a radius from
 * it). Two straight edges whose regions are not straight by isStraight (a stray end
 * point) can fit a wide circle within a millimetre; their width then comes out about
 * L²/(6W) too wide (1 mm for 2 cm edges 6 cm apart). Two chords of a round silhouette
 * that overlap beside its centre put placeContacts' jaws on a chord up to 25 mm short
 * of the diameter the pads close on. */
double
rimContacts(std::array<ContactRegion, 2>& regions, const Eigen::Vector3d& closing,
            const Eigen::Vector3d& normal, const std::array<bool, 2>& dd,
            const CameraIntrinsics& camera);

/** An upright round object standing on the support (a can, a cup, a bowl's rim) closes
 * on its diameter: seen along the support normal, every point of a vertical cylinder's
 * side and rim lies on one circle. The regions' points and those `beside` them
 * (chainPoints: the rest of the rim past a chord, the side below it), projected on the
 * support plane, are fitted with a circle (algebraic least squares, then once more
 * without the points more than max(3 mm, 2.5 RMS) off it); each region's centre moves
 * onto the diameter along the axis' level part, at
 * centre ∓ radius, keeping its height, a DD contact one pixel's footprint further out,
 * its pixel following. Returns the width (centre 1 − centre 0)·closing, or −1 (regions
 * unchanged) when no support was found, the axis leans more than 5 deg off the support
 * plane, a side has fewer than eight points, more than one in five lie off the first
 * circle or fewer than three a side are left, the points lie more than max(1 mm, 3 % of
 * the radius) RMS off the circle (a box's outline fits one to 4.5–5 %) or cover less
 * than a quarter of it (a box's vertical edges project to two dots, which any circle
 * through them fits), a region's own points lie more than max(1.5 mm, 5 %) RMS off it,
 * or the regions are not on either side of its centre (their means at least half a
 * radius from it). On the synthetic set's noisy renders the last pixels seen down a
 * can's side lay inside its silhouette, and jaws placed on them came out 5–30 mm short
 * of the diameter. */
double
uprightContacts(std::array<ContactRegion, 2>& regions, const Eigen::Vector3d& closing,
                const SupportPlane& support, const std::array<bool, 2>& dd,
                const CameraIntrinsics& camera);

/** A pair seen from the side (its closing axis within 10° of the support) placed from
 * above: `top` takes the support's normal and offset (its fit's rms and inlier ratio
 * stay), and `out` the regions with each centre at the mean of its points within 5 mm
 * of the height finger_insertion_m under the highest point of both regions (over the
 * support), centre_px that point's pixel. The insertion search and the collision test
 * decide the rest. False without a support, when the closing axis leaves the support by
 * more, when a region has no point at that height, or when the contacts lie higher over
 * the support than the camera (the hand would have to come toward the camera, from
 * under the table). */
bool
fromAbove(const std::array<ContactRegion, 2>& regions, const Eigen::Vector3d& closing,
          const SupportPlane& support, const GripperProfile& gripper,
          const CameraIntrinsics& camera, ApproachPlane& top,
          std::array<ContactRegion, 2>& out);

// --- step 11: pose and collision -----------------------------------------------------

/** The grasp's approach at `position`: the plane normal pointing away from the camera,
 * without its part along `closing` (unit) when that is not in the plane
 * (silhouetteClosing's axis). */
Eigen::Vector3d
graspApproach(const ApproachPlane& plane, const Eigen::Vector3d& position,
              const Eigen::Vector3d& closing);

/** The grasp frame: position at the contacts' midpoint, approach graspApproach's, the
 * given closing axis; contacts,
 * width, pre-grasp position, segment lengths and the measurements behind the score
 * filled in. */
void
graspPose(const filters::OrganizedXYZ& xyz, const std::vector<Segment>& segments,
          const PairCandidate& pair, const std::array<ContactRegion, 2>& regions,
          double width_m, const ApproachPlane& plane, const Eigen::Vector3d& closing,
          const GripperProfile& gripper, Grasp& grasp);

/** True when at least min_points observed points fall inside a finger box or the palm
 * box, with the jaws at `opening_m`, the tips `insertion_m` past the contacts and every
 * box stretched `sweep_m` back along the approach. */
bool
collides(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
         const Grasp& grasp, const GripperProfile& gripper,
         const CollisionParams& params, double opening_m, double sweep_m,
         double insertion_m);

/** With clearHand or clearThreeFingerHand: the support and scene that beneathObject
 * needs; `found` tells whether the hand was refused for a finger beneath what rests on
 * the support. */
struct BeneathCheck {
  const SupportPlane& support;
  const SceneParams& scene;
  bool found = false;
};

/** Checks the hand at the grasp pose (jaws at width + 2·clearance, the profile's
 * insertion) and returns false on collision; otherwise sets insertion_m (deepest clear)
 * and pregrasp_opening_m (widest clear along the approach). With `beneath`, the
 * deepest clear insertion must also pass beneathObject, else the profile's insertion is
 * taken, and false is returned (beneath->found) when that one fails it too. */
bool
clearHand(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
          const GripperProfile& gripper, const CollisionParams& params, Grasp& grasp,
          BeneathCheck* beneath = nullptr);

// --- rim pinches (jaws): the wall of an open container at its rim ------------------

/** How a DD segment did as a rim (rimPinch). */
enum class Rim {
  None,  ///< no pinch, nothing recorded: not a rim seen from its hollow, or a wall the
         ///< hand cannot pinch (too few wall points, leaning too far, outside the
         ///< friction cone, no room seen for the inner jaw)
  Width, ///< a rim, but the measured wall outside the hand's range
  Posed  ///< a rim: the grasp's pose, contacts and measurements are filled in
};

/** A pinch across the wall of an open container at its rim (RimParams), on a DD segment
 * whose object side is the container's inside (its far rim, or a side of it, as the
 * camera sees it): the segment's points (one pixel in from the edge) stand at least
 * min_height_m above the support, the camera looks down on them by
 * min_view_elevation_deg or more, and a walk from the rim's middle along the object
 * side finds an enclosed hollow: within wall_reach_m inward, crossing no depth edge,
 * the surface drops deeper than the pads reach (finger_insertion_m) below the rim,
 * then, within max_opening_m, rises again to the pads' reach below the rim —
 * continuously (a visible surface that rises toward the camera faces away from it: a
 * hollow's other wall) or across a depth edge to a nearer surface (a deep container's
 * near rim), not after running along the support (the walk left the object) nor across
 * an edge to a farther surface or outward of the rim. A solid's side or step, a lid, a
 * box top, a cap, a near rim (its drop is the outer wall, down to the table) are no
 * hollow. The wall is the observed surface under the pad from the rim down to the pads'
 * reach: a line fit of how far it moves inward per depth gives its lean, and the hand
 * leans with it (at most max_lean_deg): the approach runs down along the wall, the
 * closing axis (contact 0 → contact 1) inward across it, within friction_deg of the
 * fitted wall's normal. Contact 0 is the rim's outer face (its points one pixel in from
 * the edge, moved one pixel's footprint outward along the closing axis), contact 1 the
 * wall's inside where a closing jaw first touches it (the 90th percentile of the wall
 * points along the closing axis, at least one pixel's footprint inside contact 0), on
 * the line across the rim at the wall band's middle depth: EDGE_NONE, segment −1, its
 * pixel_segment the pad's width on that line. The camera must see past the inner jaw
 * (two thirds of nine samples over its pad face have depth behind them). The fit's RMS
 * stands for the plane RMS, the angle to the wall's normal for the friction angle, the
 * rim points' extent under the pad for the overlap. Rim::Width when all that holds but
 * the width lies outside the hand's range. Needs the support; never for a three-finger
 * hand. */
Rim
rimPinch(const filters::OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
         const Segment& segment, const SupportPlane& support, const SceneParams& scene,
         const CameraIntrinsics& camera, const GripperProfile& gripper,
         const RimParams& params, double friction_deg, Grasp& grasp);

// --- three-finger hands (GripperProfile::Kind::ThreeFinger) ------------------------

/** The paper's triangular grasp in the plane: a force-focus point f strictly inside the
 * triangle p0 p1 p2 such that, for every contact k, the line from p_k to f lies within
 * angle_deg of the inward normal n_k (unit), i.e. inside its friction cone; then the
 * three contact forces toward f sum to zero with positive weights. Returns false when
 * no such point exists. Otherwise `focus` is the point of that region deepest inside
 * the cones and `margin_deg` by how much every cone could narrow before it vanishes. */
bool
forceFocus(const std::array<Eigen::Vector2d, 3>& p,
           const std::array<Eigen::Vector2d, 3>& n, double angle_deg,
           Eigen::Vector2d& focus, double& margin_deg);

/** Planar force closure of three point contacts with Coulomb friction, exactly: the
 * edges of the three friction cones (half-angle angle_deg about the inward normals
 * n_k, unit) as wrenches (force, torque about the contacts' centroid) positively span
 * the plane's wrench space, and every normal points into the contacts' triangle (a
 * finger pushes, it does not pull). A force-focus point (forceFocus) is sufficient for
 * it, not necessary: a thumb opposite two side-by-side fingers on a narrow part has
 * none and is still in closure. `margin_deg`: by how much every cone could narrow
 * before the closure is lost (all of it when any friction at all closes the grasp, as
 * for that thumb and its two fingers). */
bool
forceClosure(const std::array<Eigen::Vector2d, 3>& p,
             const std::array<Eigen::Vector2d, 3>& n, double angle_deg,
             double& margin_deg);

/** The same test without the margin (one evaluation instead of a bisection). */
bool
forceClosure(const std::array<Eigen::Vector2d, 3>& p,
             const std::array<Eigen::Vector2d, 3>& n, double angle_deg);

/** Three segments that passed the image-space tests for a three-finger hand. Two of
 * the ids are the same when fingers 1 and 2 of an opposed hand share one edge (ids[1]
 * == ids[2]; ids[0] is then the thumb's). */
struct TripleCandidate {
  std::array<int, 3> ids = {-1, -1, -1};
  /** The finger force direction on each segment: its normal, toward the others. */
  std::array<Eigen::Vector2f, 3> n;
  /** Contact region on each segment, in px along its fitted direction from p0. */
  std::array<float, 3> lo = {0, 0, 0}, hi = {0, 0, 0};
};

/** All triples of `ids` that pass, in image space: the angle test (the normals'
 * friction cones positively span the plane), the overlap test (the three segments'
 * projection strips meet, and each back-projects a region of at least min_overlap_px;
 * a shared edge carries both of its fingers' regions), relative position (every
 * normal faces the other regions), image distance (every two regions closer than the
 * hand's reach, twice max_stroke_m at that depth plus 25 %) and force closure
 * (forceClosure) on the region centres (with 5° of slack for the perspective; the
 * metric test comes later). Counts in `stats` as pairs do (pairs_tried = triples
 * tried). Segments are paired only with those in reach and facing them, so the cost
 * stays far from cubic. With `rejected`, every failed triple is appended there as
 * findPairs does, and every two segments out of reach (ImageWidth) or facing away
 * (Facing) as a record of two.
 */
std::vector<TripleCandidate>
findTriples(const std::vector<Segment>& segments, const std::vector<int>& ids,
            const std::vector<float>& depth_m, const CameraIntrinsics& camera,
            const GripperProfile& gripper, const PairParams& params, PlanStats& stats,
            std::vector<CandidateRecord>* rejected = nullptr);

/** The contact region of one segment between lo and hi (px along it), after the
 * mixed-pixel fix along `n` (read from `fixes` when it holds the segment along n,
 * fixed with these params and edges); false when too few of its pixels have depth. */
bool
contactRegion(const filters::OrganizedXYZ& xyz, const Segment& segment,
              const Eigen::Vector2f& n, float lo, float hi, const ContactParams& params,
              const filters::EdgeParams& edges, ContactRegion& region,
              const MixedPixelFixes* fixes = nullptr);

/** The whole metric stage of a triple (the analogue of contactRegions …
 * scoreGrasp for a pair, minus support, workspace and collision): contact regions,
 * interior continuity between every two regions, the approach plane through all three
 * (PCL's SAC plane model), the hand on that plane — which finger goes to which
 * contact, the hand's rotation about the approach and its centre, each finger's
 * closing direction inside its contact's friction cone, each pad on its contact region
 * at the outermost points under it, every stroke within [min, max]_stroke_m (one
 * stroke for linked fingers) — and the metric force-closure test on the contacts (the
 * force-focus point, when there is one, goes to Grasp::focus). Fills the pose,
 * contacts, fingers and measurements of `grasp`; counts pass_contacts, pass_interior,
 * pass_plane, pass_closing (hand placed, in force closure) and pass_width (strokes) in
 * `stats`; when false, `failed` (if given) tells the stage.
 *
 * `later` (optional) is the caller's next stages (support, workspace, collision,
 * beneath), returning the stage the grasp reached, CandidateStage::Kept when kept. It
 * is called on the grasp; when that returns CandidateStage::Collision or Beneath, on up
 * to
 * CollisionParams::three_finger_retries other placements of the hand on the same
 * contacts until one is kept: best first, each in force closure and with a finger apart
 * from every placement tried before (see three_finger_retries). `grasp` is then the
 * kept placement (else the best one), and `failed` the stage `later` gave the grasp:
 * Kept, or the best placement's stage when none was kept. `fixes` (optional) as for
 * contactRegion, fixed with params.contacts and edges. */
bool
threeFingerGrasp(const filters::OrganizedXYZ& xyz,
                 const std::vector<std::uint32_t>& labels,
                 const std::vector<Segment>& segments, const TripleCandidate& triple,
                 const CameraIntrinsics& camera, const GripperProfile& gripper,
                 const PlannerParams& params, const filters::EdgeParams& edges,
                 PlanStats& stats, Grasp& grasp, CandidateStage* failed = nullptr,
                 const std::function<CandidateStage(Grasp&)>& later = {},
                 const MixedPixelFixes* fixes = nullptr);

/** True when at least min_points observed points fall inside a finger box or the palm
 * box: every pad at `open_stroke_m` from the hand axis (at least clearance_m outside
 * its contact; 0 = all at that), the tips `insertion_m` past the contacts and every box
 * stretched `sweep_m` back along the approach. The palm covers the fingers'
 * footprint. */
bool
collidesThreeFinger(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                    const Grasp& grasp, const GripperProfile& gripper,
                    const CollisionParams& params, double open_stroke_m, double sweep_m,
                    double insertion_m);

/** clearHand for three fingers: false on collision at the grasp pose (pads
 * clearance_m outside their contacts) or, with `beneath`, as for clearHand; otherwise
 * sets insertion_m, every finger's
 * pregrasp_stroke_m (the widest clear along the approach, up to max_stroke_m, one for
 * all) and pregrasp_opening_m (twice it). */
bool
clearThreeFingerHand(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                     const GripperProfile& gripper, const CollisionParams& params,
                     Grasp& grasp, BeneathCheck* beneath = nullptr);

/** CollisionParams::beneath_check at the grasp pose (jaws at width + 2·clearance, or
 * pads clearance_m outside their contacts; the tips grasp.insertion_m past the
 * contacts): true when a pad that looks up by beneath_min_tilt_deg or more has at least
 * min_points observed points standing on the support above it, within
 * beneath_search_m, their columns down to the support meeting the (margin-shrunk) pad
 * face where the camera cannot see it: behind an observed surface, without depth or
 * outside the frame (the finger would press up from under what rests there). False
 * without a support plane or with the check off. */
bool
beneathObject(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
              const SupportPlane& support, const SceneParams& scene,
              const GripperProfile& gripper, const CollisionParams& params,
              const Grasp& grasp);

// --- step 12: ranking --------------------------------------------------------------

/** Fills the score terms and the weighted score from the grasp's measurements (three
 * fingers: width_margin from the strokes, jaw_margin from the pre-grasp strokes). */
void
scoreGrasp(const GripperProfile& gripper, double angle_limit_deg,
           const PlaneParams& plane, const RankingParams& params, Grasp& grasp);

/** Best first (ties by segment ids), duplicates suppressed, at most max_grasps. */
void
rankGrasps(std::vector<Grasp>& candidates, const RankingParams& params,
           std::vector<Grasp>& ranked, std::size_t& suppressed);

} // namespace stages
} // namespace edgegrasp
