#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/grasp_json.h>

#include <cmath>

namespace edgegrasp {
namespace io {

namespace {

template <typename V>
nlohmann::json
arr(const V& v)
{
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i)
    a.push_back(v[i]);
  return a;
}

} // namespace

nlohmann::json
graspToJson(const Grasp& g, int rank)
{
  // nlohmann::json sorts keys; that is stable, which is what byte-identical output
  // needs.
  nlohmann::json j;
  j["rank"] = rank;
  j["score"] = g.score;
  j["terms"] = {{"plane_fit", g.terms.plane_fit},
                {"segment_length", g.terms.segment_length},
                {"overlap", g.terms.overlap},
                {"friction_margin", g.terms.friction_margin},
                {"width_margin", g.terms.width_margin},
                {"approach_angle", g.terms.approach_angle},
                {"jaw_margin", g.terms.jaw_margin}};
  j["position"] = arr(g.position);
  j["orientation_xyzw"] = {g.orientation.x(), g.orientation.y(), g.orientation.z(),
                           g.orientation.w()};
  j["approach"] = arr(g.approach);
  j["closing"] = arr(g.closing);
  j["third"] = arr(g.third);
  j["width_m"] = g.width_m;
  j["pregrasp_position"] = arr(g.pregrasp_position);
  j["pregrasp_opening_m"] = g.pregrasp_opening_m;
  j["insertion_m"] = g.insertion_m;
  nlohmann::json contacts = nlohmann::json::array();
  for (const Contact& c : g.contacts)
    contacts.push_back({{"point", arr(c.point)},
                        {"pixel", arr(c.pixel)},
                        {"pixel_segment", arr(c.pixel_segment)},
                        {"edge_type", filters::edgeTypeName(c.edge_type)},
                        {"segment_id", c.segment_id}});
  j["contacts"] = contacts;
  j["plane_rms_m"] = g.plane_rms_m;
  j["plane_inlier_ratio"] = g.plane_inlier_ratio;
  j["friction_angle_deg"] = g.friction_angle_deg;
  j["approach_angle_deg"] = g.approach_angle_deg;
  j["segment_length_m"] = {g.segment_length_m[0], g.segment_length_m[1]};
  j["overlap_m"] = g.overlap_m;
  return j;
}

nlohmann::json
planToJson(const PlanResult& r, const GripperProfile& gripper, const std::string& input,
           int top)
{
  nlohmann::json j;
  j["schema"] = "edgegrasp.grasps/1";
  j["input"] = input;
  j["camera"] = {{"width", r.camera.width},
                 {"height", r.camera.height},
                 {"fx", r.camera.fx},
                 {"fy", r.camera.fy},
                 {"cx", r.camera.cx},
                 {"cy", r.camera.cy},
                 {"source", r.camera_source},
                 {"rms_px", std::isfinite(r.camera_rms_px)
                                ? nlohmann::json(r.camera_rms_px)
                                : nlohmann::json(nullptr)},
                 {"sensor", r.camera.sensor.kind == SensorModel::Kind::Unspecified
                                ? nlohmann::json(nullptr)
                                : nlohmann::json(r.camera.sensor.name)}};
  j["gripper"] = {{"name", gripper.name},
                  {"min_opening_m", gripper.min_opening_m},
                  {"max_opening_m", gripper.max_opening_m},
                  {"friction_coefficient", gripper.friction_coefficient},
                  {"grip_force_n", gripper.grip_force_n}};
  nlohmann::json gs = nlohmann::json::array();
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    if (top > 0 && static_cast<int>(k) >= top)
      break;
    gs.push_back(graspToJson(r.grasps[k], static_cast<int>(k) + 1));
  }
  j["grasps"] = gs;
  const PlanStats& s = r.stats;
  j["stats"] = {{"dd_pixels", s.dd_pixels},
                {"cd_convex_pixels", s.cd_convex_pixels},
                {"cd_concave_pixels", s.cd_concave_pixels},
                {"chains", s.chains},
                {"segments", s.segments},
                {"long_segments", s.long_segments},
                {"pairs_tried", s.pairs_tried},
                {"pass_angle", s.pass_angle},
                {"pass_overlap", s.pass_overlap},
                {"pass_relative", s.pass_relative},
                {"pass_image_distance", s.pass_image_distance},
                {"pass_friction", s.pass_friction},
                {"pass_contacts", s.pass_contacts},
                {"pass_closing", s.pass_closing},
                {"pass_width", s.pass_width},
                {"pass_interior", s.pass_interior},
                {"pass_plane", s.pass_plane},
                {"pass_collision", s.pass_collision},
                {"pass_support", s.pass_support},
                {"pass_workspace", s.pass_workspace},
                {"flying_pixels", s.flying_pixels},
                {"speckle_pixels", s.speckle_pixels},
                {"suppressed", s.suppressed},
                {"grasps", s.grasps}};
  j["reason"] = s.reason();
  if (r.support.found)
    j["support_plane"] = {
        {"normal", {r.support.normal.x(), r.support.normal.y(), r.support.normal.z()}},
        {"offset_m", r.support.offset},
        {"inlier_ratio", r.support.inlier_ratio}};
  else
    j["support_plane"] = nullptr;
  j["timing_ms"] = {
      {"edges", r.timing.edges_ms},     {"segments", r.timing.segments_ms},
      {"pairs", r.timing.pairs_ms},     {"geometry", r.timing.geometry_ms},
      {"ranking", r.timing.ranking_ms}, {"total", r.timing.total_ms}};
  return j;
}

std::string
dumpJson(const nlohmann::json& j)
{
  return j.dump(2) + "\n";
}

} // namespace io
} // namespace edgegrasp
