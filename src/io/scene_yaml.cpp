#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/io/strict_yaml.h>

#include <cmath>
#include <sstream>

namespace edgegrasp {
namespace io {

namespace {

Eigen::Vector3d
vec3(StrictMap& m, const std::string& key, double lim)
{
  const std::vector<double> v = m.numbers(key, 3);
  for (double x : v)
    if (std::fabs(x) > lim)
      throw InputError(m.where(key) + ": coordinates must be within ±" +
                       std::to_string(lim) + " m");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

} // namespace

CameraIntrinsics
readCameraMap(StrictMap& cam);
static CameraIntrinsics
readIntrinsicsMap(StrictMap& cam);

static SensorModel
readSensorMap(StrictMap& m)
{
  SensorModel s;
  if (m.has("preset")) {
    for (const char* k : {"kind", "baseline_m", "focal_px", "disparity_sigma_px",
                          "disparity_step_px", "correlation_px", "tof_sigma_m",
                          "tof_sigma_quad_m", "min_range_m", "max_range_m"})
      if (m.has(k))
        throw InputError(m.where("preset") + " and key '" + k +
                         "' conflict: give either preset or kind with its parameters");
    const std::string name = m.text("preset");
    m.done();
    if (!SensorModel::preset(name, s))
      throw InputError(m.where("preset") + ": expected one of " +
                       SensorModel::presetNames() + ", got '" + name + "'");
    return s;
  }
  const std::string kind = m.text("kind");
  if (!SensorModel::parseKind(kind, s.kind))
    throw InputError(m.where("kind") +
                     ": expected structured_light, active_stereo or time_of_flight, "
                     "got '" +
                     kind + "'");
  s.name = kind;
  if (s.kind == SensorModel::Kind::TimeOfFlight) {
    const double zero = 0.0;
    s.tof_sigma_m = m.number("tof_sigma_m", 0, 0.05, &zero);
    s.tof_sigma_quad_m = m.number("tof_sigma_quad_m", 0, 0.05, &zero);
  }
  else {
    const double zero = 0.0;
    s.baseline_m = m.number("baseline_m", 0.001, 1);
    s.focal_px = m.number("focal_px", 10, 1e5);
    s.disparity_sigma_px = m.number("disparity_sigma_px", 1e-6, 5);
    s.disparity_step_px = m.number("disparity_step_px", 0, 5, &zero);
    s.correlation_px = m.number("correlation_px", 0, 50, &zero);
  }
  s.min_range_m = m.number("min_range_m", 0, 100);
  s.max_range_m = m.number("max_range_m", 0, 100);
  m.done();
  const std::string bad = s.validate();
  if (!bad.empty())
    throw InputError(m.where("kind") + ": " + bad);
  return s;
}

CameraIntrinsics
readCameraMap(StrictMap& cam)
{
  const double unit0 = 0.001;
  const double unit = cam.number("depth_unit_m", 1e-6, 0.1, &unit0);
  SensorModel sensor;
  if (cam.has("sensor")) {
    StrictMap sm = cam.map("sensor");
    sensor = readSensorMap(sm);
  }
  CameraIntrinsics k = readIntrinsicsMap(cam);
  k.depth_unit_m = unit;
  k.sensor = sensor;
  return k;
}

static CameraIntrinsics
readIntrinsicsMap(StrictMap& cam)
{
  if (cam.has("preset")) {
    for (const char* k : {"width", "height", "fx", "fy", "cx", "cy"})
      if (cam.has(k))
        throw InputError(cam.where("preset") + " and key '" + k +
                         "' conflict: give either preset or all of width, height, fx, "
                         "fy, cx and cy");
    const std::string preset = cam.text("preset");
    cam.done();
    if (preset == "kinect_v1")
      return CameraIntrinsics::kinectV1();
    if (preset == "kinect_one")
      return CameraIntrinsics::kinectOne();
    throw InputError(cam.where("preset") + ": expected kinect_v1 or kinect_one, got '" +
                     preset + "'");
  }
  CameraIntrinsics k;
  k.width = cam.integer("width", 3, 16384);
  k.height = cam.integer("height", 3, 16384);
  k.fx = cam.number("fx", 1.0, 1e5);
  k.fy = cam.number("fy", 1.0, 1e5);
  k.cx = cam.number("cx", -1e5, 1e5);
  k.cy = cam.number("cy", -1e5, 1e5);
  cam.done();
  return k;
}

namespace {
synth::Scene
sceneFrom(const YAML::Node& node, const std::string& path)
{
  StrictMap root(node, path, "");
  synth::Scene s;
  {
    StrictMap cam = root.map("camera");
    s.camera = readCameraMap(cam);
  }
  {
    StrictMap pose = root.map("camera_pose");
    s.camera_position = vec3(pose, "position", 100.0);
    s.look_at = vec3(pose, "look_at", 100.0);
    pose.done();
  }
  {
    StrictMap t = root.map("table", true);
    const bool yes = true;
    s.table = t.boolean("enabled", &yes);
    const double h0 = 0.0;
    s.table_height_m = t.number("height_m", -100, 100, &h0);
    const std::vector<double> size0 = {1.2, 0.9};
    const std::vector<double> size = t.numbers("size_m", 2, &size0);
    if (!(size[0] > 0 && size[1] > 0))
      throw InputError(t.where("size_m") + ": both sizes must be > 0 m");
    s.table_size_m = Eigen::Vector2d(size[0], size[1]);
    t.done();
  }
  {
    StrictMap nm = root.map("noise", true);
    synth::Noise& n = s.noise;
    const synth::Noise d;
    n.enabled = nm.boolean("enabled", &d.enabled);
    const int seed0 = 1;
    n.seed = static_cast<std::uint32_t>(nm.integer("seed", 0, 2147483647, &seed0));
    n.axial_scale = nm.number("axial_scale", 0, 100, &d.axial_scale);
    n.inverse_depth_step = nm.number("inverse_depth_step", 0, 1, &d.inverse_depth_step);
    n.grazing_limit_deg = nm.number("grazing_limit_deg", 1, 90, &d.grazing_limit_deg);
    n.projector_baseline_m =
        nm.number("projector_baseline_m", 0, 1, &d.projector_baseline_m);
    n.dropout_probability =
        nm.number("dropout_probability", 0, 1, &d.dropout_probability);
    nm.done();
  }
  for (StrictMap& o : root.maps("objects")) {
    synth::Primitive p;
    const std::string type = o.text("type");
    p.center = vec3(o, "center", 100.0);
    const double zero = 0.0;
    p.yaw_rad = o.number("yaw_deg", -3600, 3600, &zero) * M_PI / 180.0;
    if (type == "box") {
      p.type = synth::Primitive::Type::Box;
      p.size = vec3(o, "size", 10.0);
      if ((p.size.array() <= 0).any())
        throw InputError(o.where("size") + ": box extents must be > 0 m");
    }
    else if (type == "cylinder") {
      p.type = synth::Primitive::Type::Cylinder;
      p.size = Eigen::Vector3d(o.number("radius", 1e-4, 10), 0,
                               o.number("height", 1e-4, 10));
    }
    else if (type == "sphere") {
      p.type = synth::Primitive::Type::Sphere;
      p.size = Eigen::Vector3d(o.number("radius", 1e-4, 10), 0, 0);
    }
    else
      throw InputError(o.where("type") + ": expected box, cylinder or sphere, got '" +
                       type + "'");
    const double no_mass = 0.0;
    p.mass_kg = o.number("mass_kg", 1e-3, 100, &no_mass);
    o.done();
    s.objects.push_back(p);
  }
  root.done();
  const std::string bad = s.validate();
  if (!bad.empty())
    throw InputError(path + ": " + bad);
  return s;
}
} // namespace

synth::Scene
loadScene(const std::string& path)
{
  return sceneFrom(loadYamlFile(path), path);
}

synth::Scene
parseScene(const std::string& name, const std::string& text)
{
  return sceneFrom(parseYamlText(name, text), name);
}

void
saveScene(const synth::Scene& s, const std::string& path, const std::string& comment,
          OutputSet& set)
{
  std::ostringstream y;
  y.precision(10);
  auto v3 = [&](const Eigen::Vector3d& v) {
    std::ostringstream t;
    t.precision(10);
    t << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    return t.str();
  };
  if (!comment.empty())
    y << "# " << comment << "\n";
  y << "camera: " << cameraFlowMap(s.camera) << "\n";
  y << "camera_pose: {position: " << v3(s.camera_position)
    << ", look_at: " << v3(s.look_at) << "}\n";
  y << "table: {enabled: " << (s.table ? "true" : "false")
    << ", height_m: " << s.table_height_m << ", size_m: [" << s.table_size_m.x() << ", "
    << s.table_size_m.y() << "]}\n";
  const synth::Noise& n = s.noise;
  y << "noise: {enabled: " << (n.enabled ? "true" : "false") << ", seed: " << n.seed
    << ", axial_scale: " << n.axial_scale
    << ", inverse_depth_step: " << n.inverse_depth_step
    << ", grazing_limit_deg: " << n.grazing_limit_deg
    << ", projector_baseline_m: " << n.projector_baseline_m
    << ", dropout_probability: " << n.dropout_probability << "}\n";
  y << "objects:\n";
  for (const synth::Primitive& p : s.objects) {
    std::ostringstream mass;
    mass.precision(10);
    if (p.mass_kg > 0)
      mass << ", mass_kg: " << p.mass_kg;
    y << "  - {type: ";
    if (p.type == synth::Primitive::Type::Box)
      y << "box, center: " << v3(p.center) << ", size: " << v3(p.size)
        << ", yaw_deg: " << p.yaw_rad * 180.0 / M_PI << mass.str() << "}\n";
    else if (p.type == synth::Primitive::Type::Cylinder)
      y << "cylinder, center: " << v3(p.center) << ", radius: " << p.size.x()
        << ", height: " << p.size.z() << ", yaw_deg: " << p.yaw_rad * 180.0 / M_PI
        << mass.str() << "}\n";
    else
      y << "sphere, center: " << v3(p.center) << ", radius: " << p.size.x()
        << ", yaw_deg: " << p.yaw_rad * 180.0 / M_PI << mass.str() << "}\n";
  }
  set.writeText(path, y.str());
}

void
saveScene(const synth::Scene& s, const std::string& path, const std::string& comment)
{
  OutputSet set;
  saveScene(s, path, comment, set);
  set.commit();
}

} // namespace io
} // namespace edgegrasp
