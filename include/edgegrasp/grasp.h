/**
 * \file grasp.h
 * \brief A planned parallel-gripper grasp and the per-stage record of a planning run.
 *
 * Grasp frame (right-handed, camera optical frame coordinates):
 *
 *        approach z (plane normal, away from the camera: the direction the hand moves)
 *            ^
 *            |   fingers close along  y  (closing axis, from contact 0 toward contact
 * 1)
 *            |
 *            +------> y
 *           /
 *          x = y × z  (third axis, along the contact edges)
 *
 * `position` is the midpoint of the two contact points, `pregrasp_position` lies
 * pregrasp_backoff_m back along −z, and `orientation_xyzw` rotates grasp-frame vectors
 * into the camera frame (its matrix has columns x, y, z).
 */
#pragma once

#include <edgegrasp/camera.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {

/** A line segment of a reachable edge, in pixels. */
struct Segment {
  int id = -1;
  /** filters::EDGE_DD or filters::EDGE_CD_CONVEX. */
  std::uint32_t edge_type = 0;
  Eigen::Vector2f p0 = Eigen::Vector2f::Zero(), p1 = Eigen::Vector2f::Zero();
  /** Unit normal; for DD it points from free space into the object (the finger force).
   */
  Eigen::Vector2f normal = Eigen::Vector2f::Zero();
  /** DD only: the normal is the measured object side. CD normals are oriented per pair.
   */
  bool has_side = false;
  /** Edge pixels of the segment (row-major indices). */
  std::vector<int> pixels;

  float
  lengthPx() const
  {
    return (p1 - p0).norm();
  }
  Eigen::Vector2f
  direction() const
  {
    return (p1 - p0).normalized();
  }
};

struct Contact {
  /** Contact-region centre on the object, metres, camera frame. */
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /** Contact-region centre [u, v] after the mixed-pixel fix. */
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  /** The contact region on its segment: [u1, v1, u2, v2]. */
  Eigen::Vector4d pixel_segment = Eigen::Vector4d::Zero();
  std::uint32_t edge_type = 0;
  int segment_id = -1;
};

/** One finger of a three-finger grasp (GripperProfile::Kind::ThreeFinger). */
struct Finger {
  /** The pad centre when it touches the object, metres, camera frame (the contact
   * itself may lie off it, across the pad, on a curved part). */
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  /** Unit closing direction of the finger (toward the hand axis), camera frame. */
  Eigen::Vector3d closing = Eigen::Vector3d::UnitY();
  /** The pad's distance from the hand axis at contact and at the pre-grasp (m). */
  double stroke_m = 0;
  double pregrasp_stroke_m = 0;
};

/** The explained score: every term in [0, 1], score = weighted mean. */
struct ScoreTerms {
  double plane_fit = 0; ///< 1 − plane RMS / inlier threshold
  double segment_length =
      0;              ///< shorter segment's 3D length / finger width, capped at 1
  double overlap = 0; ///< shorter contact region's 3D length / finger width, capped
  double friction_margin =
      0; ///< (cone half-angle − worst line-to-normal angle) / half-angle
  double width_margin = 0; ///< distance of the width (three fingers: of each stroke) to
                           ///< the nearer limit / half range
  double approach_angle = 0; ///< cos(angle between approach and the viewing ray)
  /** (pregrasp_opening_m − width_m) / 3 cm, capped at 1: room for pose errors. In
   * simulation robust success rose from 68 % below 1 cm of margin to 97 % at 3 cm. */
  double jaw_margin = 0;
};

struct Grasp {
  double score = 0;
  ScoreTerms terms;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d closing = Eigen::Vector3d::UnitY();
  Eigen::Vector3d third = Eigen::Vector3d::UnitX();
  /** Jaw separation at contact: (contact 1 − contact 0)·closing, metres. Three
   * fingers: the widest distance between two contacts. */
  double width_m = 0;
  Eigen::Vector3d pregrasp_position = Eigen::Vector3d::Zero();
  /** Jaw opening for the pre-grasp pose and the approach (m): the widest opening up to
   * max_opening_m at which the opened fingers and the palm, swept from the pre-grasp
   * pose to the grasp pose, clear the observed points. When none does, width_m +
   * 2·clearance, which is checked at the grasp pose only (not along the approach). */
  double pregrasp_opening_m = 0;
  /** How far the finger tips reach past the contacts along the approach (m): the
   * deepest of finger_insertion_m … finger_length_m − palm_standoff at which the
   * fingers and the palm clear the observed points. More pad on the object holds it
   * better (side grasps held in 80 % of simulated trials at the profile's fixed
   * insertion). */
  double insertion_m = 0;
  /** Two contacts (parallel gripper), or three (three-finger hand: contact k is
   * finger k's). */
  std::vector<Contact> contacts = std::vector<Contact>(2);
  /** Three-finger hands only: finger k, at contact k; empty for a parallel gripper.
   * `position` is then on the hand axis, `closing` is finger 0's closing direction
   * and `pregrasp_opening_m` twice the pre-grasp stroke. */
  std::vector<Finger> fingers;
  /** Three-finger hands: the force-focus point of the paper's triangular grasp, a
   * point inside the contacts' triangle from which every contact's line lies in its
   * friction cone (camera frame), when there is one (has_focus). Force closure itself
   * is tested exactly (stages::forceClosure); a focus point is sufficient for it. */
  bool has_focus = false;
  Eigen::Vector3d focus = Eigen::Vector3d::Zero();
  /** Raw measurements behind the terms. */
  double plane_rms_m = 0;
  double plane_inlier_ratio = 0;
  double friction_angle_deg =
      0; ///< worst angle between joining line (three fingers: the line to the focus
         ///< point, and each finger's closing direction) and a contact normal
  double approach_angle_deg = 0;
  /** One per contact. */
  std::vector<double> segment_length_m = std::vector<double>(2, 0.0);
  double overlap_m = 0;
};

/** How many candidates each stage saw and kept: "zero grasps" always has a reason.
 * With a three-finger hand (`triples`), pairs_tried … pass_friction count triples of
 * segments and pass_closing the triples the hand could be placed on. */
struct PlanStats {
  bool triples = false;
  std::size_t dd_pixels = 0, cd_convex_pixels = 0, cd_concave_pixels = 0;
  std::size_t chains = 0, segments = 0, long_segments = 0;
  std::size_t pairs_tried = 0, pass_angle = 0, pass_overlap = 0, pass_relative = 0,
              pass_image_distance = 0, pass_friction = 0, pass_contacts = 0,
              pass_width = 0, pass_interior = 0, pass_plane = 0, pass_closing = 0,
              pass_collision = 0, pass_support = 0, pass_workspace = 0,
              pass_beneath = 0, grasps = 0, suppressed = 0;
  /** Pixels the sensor pre-filter removed (prefilterDepth()). */
  std::size_t flying_pixels = 0, speckle_pixels = 0, ramp_pixels = 0;
  /** The first stage that left nothing, or empty when grasps were found. */
  std::string
  reason() const;
};

/** Where a candidate (a pair or triple of segments) stopped, in pipeline order: the
 * first test it failed, or Kept when it became a grasp. In the image: Angle (not near
 * parallel, or the cones do not span the plane), Overlap, Facing (an object side
 * facing away), ImageWidth (closer than min_pair_distance_px, or farther apart than
 * the hand spans or reaches at that depth), ImageFriction (the line between the
 * region centres outside the cones, or no force closure on them). In metres:
 * TooWide: contact regions far wider apart than the hand spans (jaws) or reaches
 * (three fingers), tested before the interior; Width: the placed contacts' width
 * (jaws) or strokes (three fingers) outside the hand's range; Closing: no closing
 * axis, or a three-finger hand that cannot be placed on the contacts. Beneath: clear
 * of the observed points, but a finger lies beneath points standing on the support
 * (CollisionParams::beneath_check). */
enum class CandidateStage : std::uint8_t {
  Angle,
  Overlap,
  Facing,
  ImageWidth,
  ImageFriction,
  Contacts,
  TooWide,
  Interior,
  Plane,
  Closing,
  Width,
  Support,
  Workspace,
  Collision,
  Beneath,
  Kept
};

/** "contacts", "too wide", "interior", …, "kept". */
const char*
stageName(CandidateStage stage);

/** One candidate's fate (PlannerParams::record_candidates). */
struct CandidateRecord {
  CandidateStage stage = CandidateStage::Contacts;
  /** 2 for a pair or a rim pinch, 3 for a triple. */
  int count = 2;
  std::array<int, 3> segment_id = {-1, -1, -1};
  /** Each contact's pixel: a pair's region centres once the regions exist, a kept
   * triple's contacts (segment_id then follows the contacts), a rim pinch's contacts
   * (segment_id[1] −1: contact 1 lies on the wall, on no segment); otherwise the
   * segments' midpoints. */
  std::array<Eigen::Vector2f, 3> pixel = {
      Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero()};
};

struct PlanTiming {
  double edges_ms = 0, segments_ms = 0, pairs_ms = 0, geometry_ms = 0, ranking_ms = 0,
         total_ms = 0;
};

/** The plane the objects stand on, in the camera frame: n·p + offset = 0, n toward the
 * camera. */
struct SupportInfo {
  bool found = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  double inlier_ratio = 0;
};

struct PlanResult {
  /** Best first. */
  std::vector<Grasp> grasps;
  SupportInfo support;
  PlanStats stats;
  PlanTiming timing;
  CameraIntrinsics camera;
  /** "profile" (checked against the cloud), "estimated" (from the cloud, with the fit
   * residual), or "default" (fewer than 16 valid points: nothing to estimate from; the
   * Kinect v1 defaults stand in and rms is NaN, null in JSON). */
  std::string camera_source;
  double camera_rms_px = 0;
  /** Edge labels (filters::EdgeType words) and segments, for pictures and debugging. */
  std::vector<std::uint32_t> edge_labels;
  std::vector<Segment> segments;
  /** Every pair or triple of segments tried and where it stopped: first those the
   * image tests rejected (a three-finger hand's also lists every two segments out of
   * reach or facing away, as records of two), then every candidate of the geometry
   * stages, in candidate order; filled only with PlannerParams::record_candidates. */
  std::vector<CandidateRecord> candidates;
};

} // namespace edgegrasp
