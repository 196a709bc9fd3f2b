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

nlohmann::json
poseJson(const Pose& p)
{
  return {
      {"position", arr(p.position)},
      {"orientation_xyzw",
       {p.orientation.x(), p.orientation.y(), p.orientation.z(), p.orientation.w()}}};
}

nlohmann::json
posesJson(const RobotPoses& r)
{
  return {{"pregrasp", poseJson(r.pregrasp)},
          {"grasp", poseJson(r.grasp)},
          {"lift", poseJson(r.lift)}};
}

} // namespace

nlohmann::json
robotToJson(const Grasp& g, const PlanResult& r, const GripperProfile& gripper,
            const Extrinsics* extrinsics)
{
  const Eigen::Vector3d up = liftDirection(g, r.support, extrinsics);
  const RobotPoses cam = robotPoses(g, gripper, up);
  nlohmann::json j;
  j["pregrasp_opening_m"] = g.pregrasp_opening_m;
  // Jaws close to the width; three fingers to twice their largest stroke at contact.
  double close_to = g.width_m;
  if (!g.fingers.empty()) {
    close_to = 0;
    for (const Finger& f : g.fingers)
      close_to = std::max(close_to, 2 * f.stroke_m);
  }
  j["close_to_width_m"] = close_to;
  j["grip_force_n"] = gripper.grip_force_n;
  j["lift_direction_camera"] = arr(up);
  j["camera"] = posesJson(cam);
  if (extrinsics) {
    RobotPoses base;
    base.pregrasp = extrinsics->toBase(cam.pregrasp);
    base.grasp = extrinsics->toBase(cam.grasp);
    base.lift = extrinsics->toBase(cam.lift);
    nlohmann::json b = posesJson(base);
    b["frame"] = extrinsics->parent_frame;
    nlohmann::json contacts = nlohmann::json::array();
    for (const Contact& c : g.contacts)
      contacts.push_back(arr(extrinsics->pointToBase(c.point)));
    b["contacts"] = contacts;
    if (!g.fingers.empty()) {
      nlohmann::json closing = nlohmann::json::array();
      for (const Finger& f : g.fingers)
        closing.push_back(arr(extrinsics->directionToBase(f.closing)));
      b["finger_closing"] = closing;
    }
    b["approach"] = arr(extrinsics->directionToBase(g.approach));
    b["closing"] = arr(extrinsics->directionToBase(g.closing));
    j["base"] = b;
  }
  else
    j["base"] = nullptr;
  return j;
}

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
  j["segment_length_m"] = g.segment_length_m;
  j["overlap_m"] = g.overlap_m;
  if (!g.fingers.empty()) {
    nlohmann::json fingers = nlohmann::json::array();
    for (const Finger& f : g.fingers)
      fingers.push_back({{"tip", arr(f.tip)},
                         {"closing", arr(f.closing)},
                         {"stroke_m", f.stroke_m},
                         {"pregrasp_stroke_m", f.pregrasp_stroke_m}});
    j["fingers"] = fingers;
    j["focus_point"] = g.has_focus ? arr(g.focus) : nlohmann::json(nullptr);
  }
  return j;
}

namespace {

// Every profile value a controller (or a re-run) needs.
nlohmann::json
gripperToJson(const GripperProfile& gripper)
{
  nlohmann::json jg = {{"name", gripper.name},
                       {"min_opening_m", gripper.min_opening_m},
                       {"max_opening_m", gripper.max_opening_m},
                       {"finger_width_m", gripper.finger_width_m},
                       {"finger_thickness_m", gripper.finger_thickness_m},
                       {"finger_length_m", gripper.finger_length_m},
                       {"finger_insertion_m", gripper.finger_insertion_m},
                       {"clearance_m", gripper.clearance_m},
                       {"palm_thickness_m", gripper.palm_thickness_m},
                       {"friction_coefficient", gripper.friction_coefficient},
                       {"pregrasp_backoff_m", gripper.pregrasp_backoff_m},
                       {"grip_force_n", gripper.grip_force_n},
                       {"tcp_from_tip_m", gripper.tcp_from_tip_m},
                       {"tcp_rotation_xyzw",
                        {gripper.tcp_rotation_xyzw[0], gripper.tcp_rotation_xyzw[1],
                         gripper.tcp_rotation_xyzw[2], gripper.tcp_rotation_xyzw[3]}},
                       {"lift_m", gripper.lift_m},
                       {"kind", gripper.threeFinger() ? "three_finger" : "parallel"}};
  if (gripper.threeFinger()) {
    const ThreeFingerLayout& t = gripper.three;
    jg["layout"] = t.kind == ThreeFingerLayout::Kind::Centric ? "centric" : "opposed";
    jg["spread_deg"] = t.spread_deg;
    jg["finger_spacing_m"] = t.finger_spacing_m;
    jg["min_stroke_m"] = t.min_stroke_m;
    jg["max_stroke_m"] = t.max_stroke_m;
    jg["linked"] = t.linked;
    jg["friction_margin_deg"] = t.friction_margin_deg;
    nlohmann::json angles = nlohmann::json::array();
    for (int k = 0; k < 3; ++k)
      angles.push_back(t.angleDeg(k));
    jg["finger_angles_deg"] = angles;
  }
  return jg;
}

} // namespace

nlohmann::json
planToJson(const PlanResult& r, const GripperProfile& gripper, const std::string& input,
           int top, const Extrinsics* extrinsics)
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
  j["gripper"] = gripperToJson(gripper);
  if (extrinsics) {
    const Extrinsics& x = *extrinsics;
    j["extrinsics"] = {
        {"parent_frame", x.parent_frame},
        {"child_frame", x.child_frame},
        {"translation_m", arr(x.translation)},
        {"rotation_xyzw",
         {x.rotation.x(), x.rotation.y(), x.rotation.z(), x.rotation.w()}},
        {"workspace", x.has_workspace ? nlohmann::json({{"min", arr(x.workspace_min)},
                                                        {"max", arr(x.workspace_max)}})
                                      : nlohmann::json(nullptr)}};
  }
  else
    j["extrinsics"] = nullptr;
  nlohmann::json gs = nlohmann::json::array();
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    if (top > 0 && static_cast<int>(k) >= top)
      break;
    nlohmann::json g = graspToJson(r.grasps[k], static_cast<int>(k) + 1);
    g["robot"] = robotToJson(r.grasps[k], r, gripper, extrinsics);
    gs.push_back(g);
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
                {"pass_beneath", s.pass_beneath},
                {"flying_pixels", s.flying_pixels},
                {"speckle_pixels", s.speckle_pixels},
                {"ramp_pixels", s.ramp_pixels},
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
  // Names from outside (file paths, a ROS frame_id) may not be UTF-8: invalid bytes
  // become U+FFFD instead of an exception.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

} // namespace io
} // namespace edgegrasp
