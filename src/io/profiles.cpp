#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/strict_yaml.h>

#include <sstream>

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
  g.min_opening_m = m.number("min_opening_m", 0, 1, &d.min_opening_m);
  g.max_opening_m = m.number("max_opening_m", 0.001, 1, &d.max_opening_m);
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

} // namespace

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
