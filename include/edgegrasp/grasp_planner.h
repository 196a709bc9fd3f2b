/**
 * \file grasp_planner.h
 * \brief Edge labels → segments → pairs → metric, plane and collision checks → ranked
 * 6D parallel-gripper grasps (METHOD.md steps 6–12).
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>
#include <edgegrasp/robot.h>

#include <functional>
#include <string>

namespace edgegrasp {

/** Step 6: edge chains → line segments. */
struct SegmentParams {
  /** Edge pixels up to this far apart (px, Chebyshev) are linked into one chain. */
  int link_gap_px = 3;
  /** A chain is split until every piece lies within this distance of its chord (px). */
  float line_tolerance_px = 7.0f;
  /** Chains with fewer pixels are dropped. */
  int min_chain_px = 8;
  /** Neighbouring collinear segments closer than this angle (deg) may merge. */
  float merge_angle_deg = 22.0f;
  /** Segments shorter than this (px) take no part in pairs (L_min). The authors use 20
   * px (OSD) and 12 px (Kinect v2); 12 px found 81.9 % instead of 73.7 % of the mOSD
   * objects at 97.7 % instead of 99.2 % precision (unconstrained gripper), see README.
   */
  float min_segment_px = 12.0f;
  /** DD segments whose pixels agree less than this on the object side are dropped. */
  float min_side_agreement = 0.6f;

  std::string
  validate() const;
};

/** Step 8: image-space pair tests (angle, overlap, relative position, distance,
 * friction). */
struct PairParams {
  enum class AngleTest {
    FrictionCone,  ///< the joining line lies inside both friction cones (atan mu)
    FixedTolerance ///< the authors' test: segments antiparallel within
                   ///< angle_tolerance_deg
  };
  AngleTest angle_test = AngleTest::FrictionCone;
  float angle_tolerance_deg = 25.0f;
  /** Each contact region (overlap) must be at least this long (px). */
  float min_overlap_px = 6.0f;
  /** Perpendicular image distance between the paired segments, exclusive window (px).
   * The authors' 10 px (1.9 cm at 1 m) left thin parts unpaired (a box seen edge-on);
   * the gripper's min_opening_m judges them in metres. 5 px, like 2 and 3, found 135
   * instead of 130 of the 232 mOSD objects with the Robotiq 2F-85 at 100 % precision
   * (unconstrained: 189 instead of 183, at 98.8 %), see README; below 5 px the interior
   * test, which skips two pixels at each end of its lines, has nothing left to test. */
  float min_pair_distance_px = 5.0f;
  /** 0 (default) derives the upper bound from the gripper: its max opening seen at the
   * nearer segment's depth, plus 25 %. The authors' fixed 100 px rejects every object
   * wider than about 13 cm at 0.7 m, which an unconstrained or wide gripper can take.
   */
  float max_pair_distance_px = 0.0f;

  std::string
  validate() const;
};

/** Step 9: contact regions and contact points. */
struct ContactParams {
  /** Mixed-pixel fix: search this far along the normal into the object (px). */
  int mixed_pixel_search_px = 5;
  /** Then step this many pixels further onto the object surface. */
  int contact_inset_px = 0;
  /** At least this fraction of a contact region's samples must give a valid 3D point.
   */
  float min_contact_valid_ratio = 0.5f;
  /** A contact region longer than this in 3D is rejected (authors: 20 cm). */
  double max_contact_length_m = 0.20;
  /** Two straight contact regions (each at least this long, nine in ten points within
   * max(3 mm, 5 % of the length) of its chord) must run parallel in 3D within twice
   * the friction cone half-angle, so that the closing axis, normal to their mean
   * direction, lies inside both contacts' cones. The image-space test checks the same
   * in 2D, where a vertical edge and a receding horizontal one can look parallel; their
   * grasps had widths 3–7 cm off. Arcs (rims) are exempt. 0 disables the test. */
  double min_straight_length_m = 0.01;
  /** Each region's edge direction (closingAxis) is a line fit: the principal axis of
   * the middle half of its points, fitted again to all those within this band, when
   * they are at least edge_line_min_share of them; else (bent more than that, as a
   * long arc) its first to last point. Two end points carry the sensor's noise and, on
   * a region that runs past a box's corner onto the next edge, lean toward that edge:
   * the closing axis left the face normal and the jaws touched the box elsewhere. On
   * the synthetic set the noisy boxes' 95th percentile of |width error| under the pads
   * fell from 8.5 to 5.5 mm (README, Evaluation). 0: first to last point. */
  double edge_line_band_m = 0.004;
  double edge_line_min_share = 0.8;

  std::string
  validate() const;
};

/** Step 10: the surface between the contacts and the approach plane through it. */
struct PlaneParams {
  /** RANSAC inlier distance of PCL's SAC plane model (m). */
  double inlier_m = 0.018;
  /** At least this fraction of the sampled points must be inliers. The authors' 0.8
   * dropped pairs across a box's top and side faces (69–78 % of the surface between the
   * contacts on the top); 0.6 found 11 more of the synthetic set's 519 graspable face
   * pairs at the same precision, and in simulation 19 more of 768 object poses got a
   * grasp at the same success (README, Evaluation). */
  double min_inlier_ratio = 0.6;
  int ransac_max_iterations = 200;
  /** Grid step (px) when sampling the region between the contact regions. */
  int interior_step_px = 3;
  /** Accept pairs whose interior is broken only by something in front of the face (an
   * object on top of or in front of the target; Interior::Occluded), leaving the
   * collision test to decide. Off: on the 62 mOSD scenes it found 79.3 % instead of
   * 78.0 % of the objects unconstrained at 96.9 % instead of 98.8 % precision, and no
   * more with the Robotiq 2F-85 or Baxter profiles (their palms meet the occluder). */
  bool accept_occluded_interior = false;
  /** A pair whose hand meets observed points along the approach plane's normal is
   * placed again from above, along the support's normal, on the points near the top of
   * its regions (stages::fromAbove), when its closing axis lies along the support and
   * the contacts lie lower over it than the camera: an upright can's silhouettes seen
   * from the side, whose front bulges into the palm. It must clear the observed points,
   * and keep its pads from beneath what rests on the support, with the boxes unshrunk
   * (collision margin 0). The first placement's stage stays the pair's when this one
   * fails too. */
  bool from_above = true;

  std::string
  validate() const;
};

/** Step 11: finger and palm boxes against the observed points; pre-grasp opening and
 * insertion searches. */
struct CollisionParams {
  /** Boxes are shrunk by this margin before testing observed points (m). */
  double margin_m = 0.003;
  /** This many observed points inside a box make a collision. */
  int min_points = 3;
  /** The pre-grasp opening is searched from max_opening_m down in these steps (m). */
  double pregrasp_opening_step_m = 0.0025;
  /** Finger insertion is searched from finger_length_m − insertion_palm_standoff_m
   * down to the profile's finger_insertion_m in these steps (m); 0 keeps the profile's
   * insertion. */
  double insertion_step_m = 0.005;
  /** The palm stays at least this far in front of the contacts (m). */
  double insertion_palm_standoff_m = 0.01;
  /** A three-finger hand whose best placement on a triple collides (or has a pad
   * beneath what rests on the support) is tried in up to
   * this many other placements on the same contacts (0 = none), best first, each in
   * force closure and with a finger apart from every placement tried before: turned by
   * retry_apart_deg or more, or its pad moved farther than that turn moves it (fingers
   * are compared, not rotations: a 120°-symmetric hand turned by 120° is the same
   * hand). A retried placement must clear the observed points with its boxes unshrunk
   * (margin_m = 0): a turn of a few degrees moves a pad about as far as the margin. */
  int three_finger_retries = 6;
  double retry_apart_deg = 5.0;
  /** What stands on the support rests on something: the space beneath an observed
   * point that stands on the support plane (farther from it than its inlier distance),
   * down to the plane, is taken as solid where the camera cannot see it. A pad lies
   * beneath what rests there when at least min_points such points stand within
   * beneath_search_m above it, their columns down to the support meeting the pad face
   * where it is hidden (behind an observed surface, without depth, or outside the
   * frame). The pad face is the finger box's, shrunk by margin_m like the collision
   * test's (unshrunk for a three-finger hand's retried placements). Such a finger
   * would press up from under an object that lies on the table or on another object (a
   * flat box pinched top to bottom, the upper of two stacked boxes). Only pads that
   * look up by beneath_min_tilt_deg or more are checked: columns graze a steeper pad
   * (points within the margin of it would count), and what stands beside it is left to
   * the collision test. When the
   * deepest insertion clear of the observed points puts a pad beneath, the profile's
   * finger_insertion_m is taken instead; the grasp is dropped when that one does too.
   * Needs the support plane; the rest of the hand and the approach path are checked
   * against the observed points only. */
  bool beneath_check = true;
  double beneath_search_m = 0.10;
  double beneath_min_tilt_deg = 20.0;

  std::string
  validate() const;
};

/** Rim pinches (jaws only): the jaws straddle the wall of an open container (a bowl, a
 * mug, a pot) at its rim where the camera sees the wall's inside below the rim: on a
 * depth edge whose object side drops into a cavity (stages::rimPinch). */
struct RimParams {
  bool enabled = true;
  /** The rim stands at least this far above the support (m). */
  double min_height_m = 0.03;
  /** The wall's inside is looked for within this distance inward of the rim (m): the
   * wall's thickness and how far it leans in over the depth the pads reach. */
  double wall_reach_m = 0.02;
  /** The container's other side (its near wall or rim, rising back to the pads' reach
   * below the rim) lies within this distance inward of the rim (m): the widest opening
   * taken for a container. */
  double max_opening_m = 0.3;
  /** Walls leaning farther than this from the support's normal are not pinched
   * (degrees); the hand leans with the wall, fingers along it. */
  double max_lean_deg = 45.0;
  /** The camera looks down on the rim at least this steeply (degrees above the
   * support): from beside it, the space behind an edge can be the object itself. */
  double min_view_elevation_deg = 20.0;

  std::string
  validate() const;
};

/** Step 12: the explained score, ordering and duplicate suppression. */
struct RankingParams {
  struct Weights {
    double plane_fit = 1.0, segment_length = 1.0, overlap = 1.0, friction_margin = 1.0,
           width_margin = 1.0, approach_angle = 1.0, jaw_margin = 1.0;
  } weights;
  /** A grasp within this distance (m) and 20° of closing axis of a better one is
   * dropped as a duplicate; 0 keeps all. */
  double suppress_radius_m = 0.01;
  /** Keep at most this many grasps; 0 = all. */
  int max_grasps = 0;

  std::string
  validate() const;
};

/** The support (the table under the objects) and the workspace: no grasp whose two
 * contacts both lie on the support, none outside the workspace. */
struct SceneParams {
  /** Find the support plane: PCL's SAC plane model (RANSAC) on a grid sample of the
   * frame, the largest plane, with something standing on it (1 % of the sample on the
   * camera's side) — or, when the points in front of it hold a plane of their own that
   * is parallel (10°), at least 10 cm nearer the camera and as large as
   * support_min_inlier_ratio, that one (a table standing on the floor). */
  bool support_plane = true;
  /** Grid step of the sample (px). */
  int support_sample_step_px = 10;
  /** RANSAC inlier distance (m) at 1 m depth (at the sample's median depth it is this
   * times z², as Kinect-class axial noise grows), never below support_min_distance_m.
   */
  double support_distance_m = 0.01;
  double support_min_distance_m = 0.008;
  /** The plane must hold at least this fraction of the sampled points. */
  double support_min_inlier_ratio = 0.15;
  int support_ransac_iterations = 200;
  /** A contact within this many inlier distances (at its depth) of the support plane
   * is on it. */
  double on_support_factor = 1.0;
  /** Workspace: grasp positions with depth outside [min, max] (m) are dropped; 0 = no
   * limit. Off by default, like GPD's workspace. */
  double workspace_min_depth_m = 0.0;
  double workspace_max_depth_m = 0.0;
  /** The robot cell (robot.h): with has_workspace, grasp positions outside its box
   * (robot base frame) are dropped too. */
  Extrinsics robot;

  std::string
  validate() const;
};

/** Every tunable of the planner, one slice per method stage, with units; defaults from
 * the authors' OSD set where they give one. */
struct PlannerParams {
  /** The sensor that made the frames, when the camera given to plan() names none: its
   * noise model sets the edge thresholds and pre-filters the depth (applySensor(),
   * prefilterDepth()). Unspecified (the default) uses `edges` as given. */
  SensorModel sensor;
  filters::EdgeParams edges;
  SceneParams scene;
  SegmentParams segments;
  PairParams pairs;
  ContactParams contacts;
  PlaneParams plane;
  CollisionParams collision;
  RimParams rims;
  RankingParams ranking;
  /** Threads for edge labelling and for the geometry of the candidate pairs or triples
   * (0 = one per hardware thread, at most 256); it replaces edges.threads. The grasps
   * are the same, in the same order, for any number. */
  int threads = 1;
  /** Record every candidate's stage in PlanResult::candidates (for miss analysis, e.g.
   * edgegrasp_eval's "why objects were missed"); off, nothing is recorded. */
  bool record_candidates = false;

  /** Empty when valid, otherwise one sentence naming the first bad field. */
  std::string
  validate() const;
};

/**
 * \brief Plans parallel-gripper grasps on one organized depth frame.
 *
 * Deterministic: the same frame and parameters give the same grasps in the same order
 * (the RANSAC of every pair uses PCL's fixed seed on a model of its own).
 */
class GraspPlanner {
public:
  GraspPlanner(const PlannerParams& params, const GripperProfile& gripper);

  /**
   * Plan on `xyz`. `camera` gives the intrinsics; when null they are recovered from the
   * cloud (estimateIntrinsics). Returns false with `error` set on bad input (too small
   * frame, inf coordinates, intrinsics that do not match the frame, invalid
   * parameters); a frame with no grasp is a success with an empty list and
   * PlanStats::reason().
   */
  bool
  plan(const filters::OrganizedXYZ& xyz, const CameraIntrinsics* camera,
       PlanResult& result, std::string& error) const;

  const PlannerParams&
  params() const
  {
    return params_;
  }
  const GripperProfile&
  gripper() const
  {
    return gripper_;
  }

  /** Test hook: called once per plan() before any work (e.g. to simulate a slow
   * planner). */
  void
  setPlanHook(std::function<void()> hook)
  {
    hook_ = std::move(hook);
  }

private:
  PlannerParams params_;
  GripperProfile gripper_;
  std::function<void()> hook_;
};

} // namespace edgegrasp
