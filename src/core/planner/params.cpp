// Validation of the planner parameters, slice by slice.
#include <edgegrasp/grasp_planner.h>

#include <string>

namespace edgegrasp {

namespace {

std::string
bad(const char* slice, const char* field, const std::string& expected)
{
  return std::string("PlannerParams.") + slice + "." + field + " must be " + expected;
}

} // namespace

std::string
SceneParams::validate() const
{
  if (support_sample_step_px < 1 || support_sample_step_px > 64)
    return bad("scene", "support_sample_step_px", "in [1, 64] px");
  if (!(support_distance_m > 0 && support_distance_m < 0.5) ||
      !(support_min_distance_m >= 0 && support_min_distance_m < 0.5))
    return bad("scene", "support_distance_m/support_min_distance_m", "in (0, 0.5) m");
  if (!(support_min_inlier_ratio > 0 && support_min_inlier_ratio <= 1))
    return bad("scene", "support_min_inlier_ratio", "in (0, 1]");
  if (support_ransac_iterations < 1 || support_ransac_iterations > 100000)
    return bad("scene", "support_ransac_iterations", "in [1, 100000]");
  if (!(on_support_factor > 0 && on_support_factor < 10))
    return bad("scene", "on_support_factor", "in (0, 10)");
  if (!robot.validate().empty())
    return "PlannerParams.scene.robot: " + robot.validate();
  if (!(workspace_min_depth_m >= 0 && workspace_max_depth_m >= 0) ||
      (workspace_max_depth_m > 0 && !(workspace_max_depth_m > workspace_min_depth_m)))
    return bad("scene", "workspace_min_depth_m/workspace_max_depth_m",
               ">= 0 m with max > min (0 = no limit)");
  return {};
}

std::string
SegmentParams::validate() const
{
  if (link_gap_px < 1 || link_gap_px > 20)
    return bad("segments", "link_gap_px", "in [1, 20] px");
  if (!(line_tolerance_px > 0 && line_tolerance_px <= 50))
    return bad("segments", "line_tolerance_px", "in (0, 50] px");
  if (min_chain_px < 2)
    return bad("segments", "min_chain_px", ">= 2 px");
  if (!(merge_angle_deg >= 0 && merge_angle_deg < 90))
    return bad("segments", "merge_angle_deg", "in [0, 90) deg");
  if (!(min_segment_px >= 2))
    return bad("segments", "min_segment_px", ">= 2 px");
  if (!(min_side_agreement >= 0 && min_side_agreement <= 1))
    return bad("segments", "min_side_agreement", "in [0, 1]");
  return {};
}

std::string
PairParams::validate() const
{
  if (!(angle_tolerance_deg > 0 && angle_tolerance_deg < 90))
    return bad("pairs", "angle_tolerance_deg", "in (0, 90) deg");
  if (!(min_overlap_px >= 1))
    return bad("pairs", "min_overlap_px", ">= 1 px");
  if (!(min_pair_distance_px >= 0 &&
        (max_pair_distance_px == 0 || max_pair_distance_px > min_pair_distance_px)))
    return bad("pairs", "min/max_pair_distance_px",
               "0 <= min < max (max 0 = from the gripper)");
  return {};
}

std::string
ContactParams::validate() const
{
  if (mixed_pixel_search_px < 0 || mixed_pixel_search_px > 30 || contact_inset_px < 0 ||
      contact_inset_px > 10)
    return bad("contacts", "mixed_pixel_search_px/contact_inset_px",
               "in [0, 30] / [0, 10] px");
  if (!(min_contact_valid_ratio > 0 && min_contact_valid_ratio <= 1))
    return bad("contacts", "min_contact_valid_ratio", "in (0, 1]");
  if (!(max_contact_length_m > 0))
    return bad("contacts", "max_contact_length_m", "> 0 m");
  if (!(min_straight_length_m >= 0))
    return bad("contacts", "min_straight_length_m", ">= 0 m");
  if (!(edge_line_band_m >= 0 && edge_line_band_m < 1))
    return bad("contacts", "edge_line_band_m", "in [0, 1) m");
  if (!(edge_line_min_share > 0 && edge_line_min_share <= 1))
    return bad("contacts", "edge_line_min_share", "in (0, 1]");
  return {};
}

std::string
PlaneParams::validate() const
{
  if (!(inlier_m > 0 && inlier_m < 1))
    return bad("plane", "inlier_m", "in (0, 1) m");
  if (!(min_inlier_ratio > 0 && min_inlier_ratio <= 1))
    return bad("plane", "min_inlier_ratio", "in (0, 1]");
  if (ransac_max_iterations < 1 || ransac_max_iterations > 100000)
    return bad("plane", "ransac_max_iterations", "in [1, 100000]");
  if (interior_step_px < 1 || interior_step_px > 50)
    return bad("plane", "interior_step_px", "in [1, 50] px");
  return {};
}

std::string
CollisionParams::validate() const
{
  if (!(margin_m >= 0) || min_points < 1)
    return bad("collision", "margin_m/min_points", ">= 0 m / >= 1");
  if (!(pregrasp_opening_step_m >= 1e-4 && pregrasp_opening_step_m <= 0.1))
    return bad("collision", "pregrasp_opening_step_m", "in [0.0001, 0.1] m");
  if (!(insertion_step_m == 0 || (insertion_step_m >= 1e-4 && insertion_step_m <= 0.1)))
    return bad("collision", "insertion_step_m", "0 or in [0.0001, 0.1] m");
  if (!(insertion_palm_standoff_m >= 0 && insertion_palm_standoff_m < 1))
    return bad("collision", "insertion_palm_standoff_m", "in [0, 1) m");
  if (three_finger_retries < 0 || three_finger_retries > 100)
    return bad("collision", "three_finger_retries", "in [0, 100]");
  if (!(retry_apart_deg >= 0.5 && retry_apart_deg <= 120))
    return bad("collision", "retry_apart_deg", "in [0.5, 120] degrees");
  if (!(beneath_search_m > 0 && beneath_search_m <= 5))
    return bad("collision", "beneath_search_m", "in (0, 5] m");
  if (!(beneath_min_tilt_deg >= 0 && beneath_min_tilt_deg < 90))
    return bad("collision", "beneath_min_tilt_deg", "in [0, 90) degrees");
  return {};
}

std::string
RimParams::validate() const
{
  if (!(min_height_m > 0 && min_height_m < 1))
    return bad("rims", "min_height_m", "in (0, 1) m");
  if (!(wall_reach_m > 0 && wall_reach_m <= 0.1))
    return bad("rims", "wall_reach_m", "in (0, 0.1] m");
  if (!(max_opening_m > wall_reach_m && max_opening_m <= 2))
    return bad("rims", "max_opening_m", "in (wall_reach_m, 2] m");
  if (!(max_lean_deg >= 0 && max_lean_deg < 90))
    return bad("rims", "max_lean_deg", "in [0, 90) degrees");
  if (!(min_view_elevation_deg >= 0 && min_view_elevation_deg < 90))
    return bad("rims", "min_view_elevation_deg", "in [0, 90) degrees");
  return {};
}

std::string
RankingParams::validate() const
{
  const Weights& w = weights;
  if (w.plane_fit < 0 || w.segment_length < 0 || w.overlap < 0 ||
      w.friction_margin < 0 || w.width_margin < 0 || w.approach_angle < 0 ||
      w.jaw_margin < 0 ||
      w.plane_fit + w.segment_length + w.overlap + w.friction_margin + w.width_margin +
              w.approach_angle + w.jaw_margin <=
          0)
    return bad("ranking", "weights", ">= 0 with a positive sum");
  if (!(suppress_radius_m >= 0) || max_grasps < 0)
    return bad("ranking", "suppress_radius_m/max_grasps", ">= 0");
  return {};
}

std::string
PlannerParams::validate() const
{
  for (const std::string& e :
       {sensor.validate(), edges.validate(), scene.validate(), segments.validate(),
        pairs.validate(), contacts.validate(), plane.validate(), collision.validate(),
        rims.validate(), ranking.validate()})
    if (!e.empty())
      return e;
  if (threads < 0 || threads > 256)
    return "PlannerParams.threads must be in [0, 256] (0 = one per hardware thread), "
           "got " +
           std::to_string(threads);
  return {};
}

} // namespace edgegrasp
