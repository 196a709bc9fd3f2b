#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/strict_yaml.h>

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

} // namespace io
} // namespace edgegrasp
