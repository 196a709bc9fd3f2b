#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/strict_yaml.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace edgegrasp {
namespace io {

CameraIntrinsics
readCameraMap(StrictMap& cam); // scene_yaml.cpp

namespace {

GripperProfile
gripperFrom(const YAML::Node& root, const std::string& path)
{
  StrictMap m(root, path, "");
  GripperProfile g;
  const GripperProfile d;
  g.name = m.text("name");
  const std::string parallel = "parallel";
  const std::string kind = m.text("kind", &parallel);
  if (kind == "three_finger") {
    g.kind = GripperProfile::Kind::ThreeFinger;
    for (const char* key : {"min_opening_m", "max_opening_m"})
      if (m.has(key))
        throw InputError(m.where(key) +
                         ": a three_finger hand has no opening; give min_stroke_m and "
                         "max_stroke_m (each pad's distance from the hand axis)");
    ThreeFingerLayout& t = g.three;
    const std::string layout = m.text("layout");
    if (layout == "opposed")
      t.kind = ThreeFingerLayout::Kind::Opposed;
    else if (layout == "centric")
      t.kind = ThreeFingerLayout::Kind::Centric;
    else
      throw InputError(m.where("layout") + ": expected opposed or centric, got '" +
                       layout + "'");
    const ThreeFingerLayout dt;
    if (t.kind == ThreeFingerLayout::Kind::Opposed) {
      t.spread_deg = m.number("spread_deg", 0, 150, &dt.spread_deg);
      t.finger_spacing_m = m.number("finger_spacing_m", 0, 1, &dt.finger_spacing_m);
    }
    else
      for (const char* key : {"spread_deg", "finger_spacing_m"})
        if (m.has(key))
          throw InputError(m.where(key) +
                           ": a centric layout has its jaws at 0, 120 and 240 deg");
    t.min_stroke_m = m.number("min_stroke_m", 0, 0.5);
    t.max_stroke_m = m.number("max_stroke_m", 0.001, 0.5);
    const bool linked_default = t.kind == ThreeFingerLayout::Kind::Centric;
    t.linked = m.boolean("linked", &linked_default);
    t.friction_margin_deg =
        m.number("friction_margin_deg", 0, 90, &dt.friction_margin_deg);
    g.min_opening_m = 2 * t.min_stroke_m;
    g.max_opening_m = 2 * t.max_stroke_m;
  }
  else if (kind == parallel) {
    g.min_opening_m = m.number("min_opening_m", 0, 1, &d.min_opening_m);
    g.max_opening_m = m.number("max_opening_m", 0.001, 1, &d.max_opening_m);
  }
  else
    throw InputError(m.where("kind") + ": expected parallel or three_finger, got '" +
                     kind + "'");
  g.finger_width_m = m.number("finger_width_m", 0.001, 0.5, &d.finger_width_m);
  g.finger_thickness_m =
      m.number("finger_thickness_m", 0.001, 0.5, &d.finger_thickness_m);
  g.finger_length_m = m.number("finger_length_m", 0.001, 1, &d.finger_length_m);
  g.finger_insertion_m = m.number("finger_insertion_m", 0, 1, &d.finger_insertion_m);
  g.clearance_m = m.number("clearance_m", 0, 0.2, &d.clearance_m);
  g.palm_thickness_m = m.number("palm_thickness_m", 0, 1, &d.palm_thickness_m);
  g.friction_coefficient =
      m.number("friction_coefficient", 0.01, 5, &d.friction_coefficient);
  g.pregrasp_backoff_m = m.number("pregrasp_backoff_m", 0, 1, &d.pregrasp_backoff_m);
  g.grip_force_n = m.number("grip_force_n", 0.1, 1000, &d.grip_force_n);
  g.tcp_from_tip_m = m.number("tcp_from_tip_m", 0, 1, &d.tcp_from_tip_m);
  g.lift_m = m.number("lift_m", 0, 1, &d.lift_m);
  if (m.has("tcp_rotation_xyzw")) {
    const std::vector<double> q = m.numbers("tcp_rotation_xyzw", 4);
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(n - 1.0) <= 1e-3))
      throw InputError(m.where("tcp_rotation_xyzw") +
                       ": expected a unit quaternion [x, y, z, w], its norm is " +
                       std::to_string(n));
    for (int k = 0; k < 4; ++k)
      g.tcp_rotation_xyzw[k] = q[k] / n;
  }
  m.done();
  const std::string bad = g.validate();
  if (!bad.empty())
    throw InputError(path + ": " + bad);
  return g;
}

CameraIntrinsics
cameraFrom(const YAML::Node& root, const std::string& path)
{
  StrictMap m(root, path, "");
  m.text("name");
  // The remaining keys are the camera mapping itself; read them from a copy without
  // `name`.
  YAML::Node rest(YAML::NodeType::Map);
  for (const auto& kv : root)
    if (kv.first.Scalar() != "name")
      rest[kv.first] = kv.second;
  StrictMap cam(rest, path, "");
  const CameraIntrinsics k = readCameraMap(cam);
  const std::string bad = k.validate();
  if (!bad.empty())
    throw InputError(path + ": " + bad);
  return k;
}

Extrinsics
extrinsicsFrom(const YAML::Node& root, const std::string& path)
{
  StrictMap m(root, path, "");
  Extrinsics x;
  const Extrinsics d;
  x.parent_frame = m.text("parent_frame", &d.parent_frame);
  x.child_frame = m.text("child_frame", &d.child_frame);
  const std::vector<double> t = m.numbers("translation_m", 3);
  x.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  if (x.translation.norm() > 100.0)
    throw InputError(m.where("translation_m") + ": expected within 100 m of the base");
  const std::vector<double> q = m.numbers("rotation_xyzw", 4);
  const Eigen::Quaterniond r(q[3], q[0], q[1], q[2]);
  if (!(std::abs(r.norm() - 1.0) <= 1e-3))
    throw InputError(m.where("rotation_xyzw") +
                     ": expected a unit quaternion [x, y, z, w], its norm is " +
                     std::to_string(r.norm()));
  x.rotation = r.normalized();
  // `workspace: null` (as edgegrasp's JSON writes it) is no workspace.
  if (m.has("workspace") && !m.isNull("workspace")) {
    StrictMap w = m.map("workspace");
    const std::vector<double> lo = w.numbers("min", 3), hi = w.numbers("max", 3);
    w.done();
    x.has_workspace = true;
    x.workspace_min = Eigen::Vector3d(lo[0], lo[1], lo[2]);
    x.workspace_max = Eigen::Vector3d(hi[0], hi[1], hi[2]);
    if (!(x.workspace_max.array() > x.workspace_min.array()).all())
      throw InputError(m.where("workspace") + ": max must exceed min on every axis");
  }
  m.done();
  const std::string bad = x.validate();
  if (!bad.empty())
    throw InputError(path + ": " + bad);
  return x;
}

} // namespace

Extrinsics
loadExtrinsics(const std::string& path)
{
  return extrinsicsFrom(loadYamlFile(path), path);
}

Extrinsics
parseExtrinsics(const std::string& name, const std::string& text)
{
  return extrinsicsFrom(parseYamlText(name, text), name);
}

GripperProfile
loadGripperProfile(const std::string& path)
{
  return gripperFrom(loadYamlFile(path), path);
}

GripperProfile
parseGripperProfile(const std::string& name, const std::string& text)
{
  return gripperFrom(parseYamlText(name, text), name);
}

CameraIntrinsics
loadCameraProfile(const std::string& path)
{
  return cameraFrom(loadYamlFile(path), path);
}

CameraIntrinsics
parseCameraProfile(const std::string& name, const std::string& text)
{
  return cameraFrom(parseYamlText(name, text), name);
}

namespace {

bool
isPreset(const SensorModel& m)
{
  SensorModel p;
  if (m.kind == SensorModel::Kind::Unspecified || !SensorModel::preset(m.name, p))
    return false;
  return p.kind == m.kind && p.baseline_m == m.baseline_m && p.focal_px == m.focal_px &&
         p.disparity_sigma_px == m.disparity_sigma_px &&
         p.disparity_step_px == m.disparity_step_px &&
         p.correlation_px == m.correlation_px && p.tof_sigma_m == m.tof_sigma_m &&
         p.tof_sigma_quad_m == m.tof_sigma_quad_m && p.min_range_m == m.min_range_m &&
         p.max_range_m == m.max_range_m;
}

} // namespace

std::string
cameraFlowMap(const CameraIntrinsics& k)
{
  std::ostringstream y;
  y.precision(10);
  y << "{width: " << k.width << ", height: " << k.height << ", fx: " << k.fx
    << ", fy: " << k.fy << ", cx: " << k.cx << ", cy: " << k.cy;
  if (k.depth_unit_m != 0.001)
    y << ", depth_unit_m: " << k.depth_unit_m;
  const SensorModel& m = k.sensor;
  if (isPreset(m))
    y << ", sensor: {preset: " << m.name << "}";
  else if (m.kind == SensorModel::Kind::TimeOfFlight)
    y << ", sensor: {kind: " << SensorModel::kindName(m.kind)
      << ", tof_sigma_m: " << m.tof_sigma_m
      << ", tof_sigma_quad_m: " << m.tof_sigma_quad_m
      << ", min_range_m: " << m.min_range_m << ", max_range_m: " << m.max_range_m
      << "}";
  else if (m.kind != SensorModel::Kind::Unspecified)
    y << ", sensor: {kind: " << SensorModel::kindName(m.kind)
      << ", baseline_m: " << m.baseline_m << ", focal_px: " << m.focal_px
      << ", disparity_sigma_px: " << m.disparity_sigma_px
      << ", disparity_step_px: " << m.disparity_step_px
      << ", correlation_px: " << m.correlation_px << ", min_range_m: " << m.min_range_m
      << ", max_range_m: " << m.max_range_m << "}";
  y << "}";
  return y.str();
}

std::string
cameraProfileText(const CameraIntrinsics& camera, const std::string& name,
                  const std::string& comment)
{
  std::string flow = cameraFlowMap(camera);
  // The profile is the flow map's keys at the top level, one a line.
  flow = flow.substr(1, flow.size() - 2);
  std::ostringstream y;
  if (!comment.empty()) {
    std::string c = comment; // one comment line, whatever the text holds
    for (char& ch : c)
      if (ch == '\n' || ch == '\r')
        ch = ' ';
    y << "# " << c << "\n";
  }
  y << "name: " << name << "\n";
  std::size_t depth = 0, start = 0;
  for (std::size_t i = 0; i <= flow.size(); ++i) {
    const char c = i < flow.size() ? flow[i] : ',';
    if (c == '{')
      ++depth;
    else if (c == '}')
      --depth;
    else if (c == ',' && depth == 0) {
      std::string item = flow.substr(start, i - start);
      item.erase(0, item.find_first_not_of(' '));
      y << item << "\n";
      start = i + 1;
    }
  }
  return y.str();
}

} // namespace io
} // namespace edgegrasp
