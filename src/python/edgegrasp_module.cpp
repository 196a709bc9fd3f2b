// The Python module `edgegrasp`: numpy frames in, the JSON document's grasps out, the
// same core as the programs (no planning logic here).
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/shipped_profiles.h>
#include <edgegrasp/sensor.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <filesystem>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>

namespace py = pybind11;
using namespace edgegrasp;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// Channel c of point i of an interleaved x, y, z array, as a random-access iterator
// over i (an index, so that no pointer goes past the array's end).
class Strided {
public:
  using iterator_category = std::random_access_iterator_tag;
  using value_type = float;
  using difference_type = std::ptrdiff_t;
  using pointer = const float*;
  using reference = const float&;
  Strided(const float* base, difference_type i) : base_(base), i_(i) {}
  reference
  operator*() const
  {
    return base_[3 * i_];
  }
  reference
  operator[](difference_type k) const
  {
    return base_[3 * (i_ + k)];
  }
  Strided&
  operator++()
  {
    ++i_;
    return *this;
  }
  Strided&
  operator--()
  {
    --i_;
    return *this;
  }
  Strided&
  operator+=(difference_type k)
  {
    i_ += k;
    return *this;
  }
  Strided
  operator+(difference_type k) const
  {
    return Strided(base_, i_ + k);
  }
  difference_type
  operator-(const Strided& o) const
  {
    return i_ - o.i_;
  }
  bool
  operator==(const Strided& o) const
  {
    return i_ == o.i_;
  }
  bool
  operator!=(const Strided& o) const
  {
    return i_ != o.i_;
  }
  bool
  operator<(const Strided& o) const
  {
    return i_ < o.i_;
  }

private:
  const float* base_;
  difference_type i_;
};

// An HxWx3 array as the planner's structure of arrays. A C-contiguous float32 array is
// read in place (ensure() returns it as it is); anything else is converted once.
filters::OrganizedXYZ
toXyz(const py::handle& points)
{
  if (!py::isinstance<py::array>(points))
    throw py::value_error("points: expected a numpy array of shape (H, W, 3), got " +
                          std::string(py::str(py::type::of(points))));
  const FloatArray a = FloatArray::ensure(points);
  if (!a)
    throw py::value_error("points: expected numbers convertible to float32");
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw py::value_error("points: expected shape (H, W, 3), got " +
                          std::string(py::str(py::getattr(points, "shape"))));
  if (a.shape(0) < 1 || a.shape(1) < 1 || a.shape(0) > 16384 || a.shape(1) > 16384)
    throw py::value_error("points: expected 1..16384 rows and columns, got " +
                          std::string(py::str(py::getattr(points, "shape"))));
  filters::OrganizedXYZ xyz;
  xyz.width = static_cast<int>(a.shape(1));
  xyz.height = static_cast<int>(a.shape(0));
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(xyz.size());
  // Each channel constructed straight from the interleaved data: no zero fill first.
  const float* p = a.data();
  xyz.x.assign(Strided(p, 0), Strided(p, n));
  xyz.y.assign(Strided(p + 1, 0), Strided(p + 1, n));
  xyz.z.assign(Strided(p + 2, 0), Strided(p + 2, n));
  return xyz;
}

// A dict as the JSON text of a profile (JSON is YAML): the strict readers then check
// every key and value as they do for files. `named`: the profile format has a `name`
// key, filled with `what` when the dict has none.
std::string
dictText(const py::dict& d, const std::string& what, bool named = true)
{
  py::dict copy;
  for (const auto& kv : d) {
    if (!py::isinstance<py::str>(kv.first))
      throw py::value_error(what + ": keys must be strings, got " +
                            std::string(py::str(kv.first)));
    copy[kv.first] = kv.second;
  }
  if (named && !copy.contains("name"))
    copy["name"] = what;
  try {
    // numpy arrays and scalars (a document's own blocks, T[:3, 3]) as plain lists and
    // numbers; text as UTF-8, not as \u escapes.
    py::dict kw;
    kw["default"] = py::cpp_function([](const py::handle& o) -> py::object {
      if (py::hasattr(o, "tolist"))
        return o.attr("tolist")();
      throw py::type_error("not a number, string or list: " + std::string(py::repr(o)));
    });
    kw["ensure_ascii"] = false;
    return py::module_::import("json").attr("dumps")(copy, **kw).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw py::value_error(what + ": values must be numbers, strings or lists (" +
                          std::string(e.what()) + ")");
  }
}

// str or os.PathLike as a path string; anything else is not a path.
bool
pathText(const py::handle& o, std::string& out)
{
  if (py::isinstance<py::str>(o)) {
    out = o.cast<std::string>();
    return true;
  }
  if (py::hasattr(o, "__fspath__")) {
    out = py::str(py::module_::import("os").attr("fspath")(o)).cast<std::string>();
    return true;
  }
  return false;
}

// A shipped profile parsed once per process (the GIL serializes the cache); files are
// read each call, as they may change.
template <typename T>
T
shipped(const std::string& s, const std::map<std::string, std::string>& names,
        T (*load)(const std::string&))
{
  if (!names.count(s))
    return load(s);
  static std::map<std::string, T> cache;
  auto it = cache.find(s);
  if (it == cache.end())
    it = cache.emplace(s, load(s)).first;
  return it->second;
}

GripperProfile
gripperFrom(const py::handle& g)
{
  if (g.is_none())
    return GripperProfile{};
  if (py::isinstance<py::dict>(g))
    return io::parseGripperProfile("gripper dict",
                                   dictText(g.cast<py::dict>(), "gripper"));
  std::string s;
  if (!pathText(g, s))
    throw py::value_error(
        "gripper: expected None, a profile name, a YAML path or a dict");
  return shipped(s, io::shippedGrippers(), io::gripperByNameOrPath);
}

// None → intrinsics recovered from the frame.
std::unique_ptr<CameraIntrinsics>
cameraFrom(const py::handle& c)
{
  if (c.is_none())
    return nullptr;
  if (py::isinstance<py::dict>(c))
    return std::make_unique<CameraIntrinsics>(
        io::parseCameraProfile("camera dict", dictText(c.cast<py::dict>(), "camera")));
  std::string s;
  if (!pathText(c, s))
    throw py::value_error(
        "camera: expected None, a profile name, a YAML path or a dict");
  return std::make_unique<CameraIntrinsics>(
      shipped(s, io::shippedCameras(), io::cameraByNameOrPath));
}

std::unique_ptr<Extrinsics>
extrinsicsFrom(const py::handle& x)
{
  if (x.is_none())
    return nullptr;
  if (py::isinstance<py::dict>(x)) {
    return std::make_unique<Extrinsics>(io::parseExtrinsics(
        "extrinsics dict", dictText(x.cast<py::dict>(), "extrinsics", false)));
  }
  std::string path;
  if (pathText(x, path))
    return std::make_unique<Extrinsics>(io::loadExtrinsics(path));
  throw py::value_error("extrinsics: expected None, a YAML path or a dict");
}

// The --sensor rule of the programs: a camera profile that names its sensor and a
// sensor argument conflict.
SensorModel
sensorFrom(const py::handle& s, const CameraIntrinsics* camera)
{
  SensorModel m;
  if (s.is_none())
    return m;
  if (!py::isinstance<py::str>(s))
    throw py::value_error("sensor: expected None or a preset name (" +
                          std::string(SensorModel::presetNames()) + ")");
  const std::string name = s.cast<std::string>();
  if (camera && camera->sensor.kind != SensorModel::Kind::Unspecified)
    throw py::value_error("sensor '" + name + "' conflicts with the camera profile's " +
                          "sensor '" + camera->sensor.name + "': give one of them");
  if (!SensorModel::preset(name, m))
    throw py::key_error("sensor '" + name + "': expected one of " +
                        SensorModel::presetNames());
  return m;
}

// The JSON document as Python objects: lists of numbers become float64 numpy arrays.
py::object
toPython(const nlohmann::json& j)
{
  switch (j.type()) {
  case nlohmann::json::value_t::null: return py::none();
  case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
  case nlohmann::json::value_t::number_integer:
  case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<long long>());
  case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
  case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
  case nlohmann::json::value_t::array: {
    bool numbers = !j.empty();
    for (const auto& e : j)
      numbers = numbers && e.is_number();
    if (numbers) {
      py::array_t<double> a(static_cast<py::ssize_t>(j.size()));
      auto w = a.mutable_unchecked<1>();
      for (std::size_t k = 0; k < j.size(); ++k)
        w(static_cast<py::ssize_t>(k)) = j[k].get<double>();
      return std::move(a);
    }
    py::list l;
    for (const auto& e : j)
      l.append(toPython(e));
    return std::move(l);
  }
  case nlohmann::json::value_t::object: {
    py::dict d;
    for (auto it = j.begin(); it != j.end(); ++it)
      d[py::str(it.key())] = toPython(it.value());
    return std::move(d);
  }
  default: return py::none();
  }
}

py::object
plan(const py::handle& points, const py::handle& camera, const py::handle& gripper,
     const py::handle& sensor, const py::handle& extrinsics, int top, bool full,
     bool open_gaps)
{
  if (top < 0)
    throw py::value_error("top: expected >= 0 (0 = every grasp), got " +
                          std::to_string(top));
  const filters::OrganizedXYZ xyz = toXyz(points);
  const GripperProfile g = gripperFrom(gripper);
  const auto cam = cameraFrom(camera);
  const auto ext = extrinsicsFrom(extrinsics);
  PlannerParams params;
  params.sensor = sensorFrom(sensor, cam.get());
  params.edges.open_gaps_are_dd = open_gaps;
  if (ext)
    params.scene.robot = *ext;
  const GraspPlanner planner(params, g);
  PlanResult r;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release free; // the planner touches no Python object
    ok = planner.plan(xyz, cam.get(), r, error);
  }
  if (!ok)
    throw py::value_error(error);
  const nlohmann::json doc = io::planToJson(r, g, "<numpy>", top, ext.get());
  return full ? toPython(doc) : toPython(doc.at("grasps"));
}

py::array_t<std::uint32_t>
labelEdges(const py::handle& points, const py::handle& camera, const py::handle& sensor,
           bool open_gaps)
{
  filters::OrganizedXYZ xyz = toXyz(points);
  const auto cam = cameraFrom(camera);
  // As edgegrasp_edges: the camera's own sensor, else the one named; the frame's focal
  // length (the camera's, else the cloud's) scales the sensor's thresholds.
  const SensorModel m = cam && cam->sensor.kind != SensorModel::Kind::Unspecified
                            ? cam->sensor
                            : sensorFrom(sensor, cam.get());
  filters::EdgeParams base;
  base.open_gaps_are_dd = open_gaps;
  const double focal =
      m.kind == SensorModel::Kind::Unspecified ? 0.0 : frameFocalPx(xyz, cam.get());
  const filters::EdgeParams p = applySensor(m, base, focal);
  std::vector<std::uint32_t> labels;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release free;
    prefilterDepth(m, p, xyz, focal);
    ok = filters::labelEdges(xyz, p, labels, error);
  }
  if (!ok)
    throw py::value_error(error);
  py::array_t<std::uint32_t> out({xyz.height, xyz.width});
  std::copy(labels.begin(), labels.end(), out.mutable_data());
  return out;
}

py::array_t<float>
pointsOf(const io::Frame& f)
{
  py::array_t<float> out({f.xyz.height, f.xyz.width, 3});
  float* o = out.mutable_data();
  for (std::size_t i = 0; i < f.xyz.size(); ++i) {
    o[3 * i] = f.xyz.x[i];
    o[3 * i + 1] = f.xyz.y[i];
    o[3 * i + 2] = f.xyz.z[i];
  }
  return out;
}

py::array_t<float>
loadPcd(const py::handle& p)
{
  std::string path;
  if (!pathText(p, path))
    throw py::value_error("load_pcd: expected a path (str or os.PathLike)");
  return pointsOf(io::loadFrame(path));
}

py::array_t<float>
loadDepthImage(const py::handle& p, const py::handle& camera)
{
  std::string path;
  if (!pathText(p, path))
    throw py::value_error("load_depth_image: expected a path (str or os.PathLike)");
  const auto cam = cameraFrom(camera);
  if (!cam)
    throw py::value_error(path + ": a depth image needs a camera (a shipped name, a "
                                 "YAML path or a dict with its intrinsics)");
  return pointsOf(io::loadDepthImage(path, *cam));
}

} // namespace

PYBIND11_MODULE(edgegrasp, m)
{
  m.doc() =
      "edgegrasp: ranked 6D parallel-gripper grasps from one organized depth "
      "frame (depth-edge method of Jabalameli et al. 2019), the same core as the "
      "edgegrasp_* programs. Units: metres; camera optical frame (x right, y down, "
      "z forward).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p)
        std::rethrow_exception(p);
    } catch (const io::UnknownProfileError& e) {
      PyErr_SetString(PyExc_KeyError, e.what());
    } catch (const io::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("plan", &plan, py::arg("points"), py::arg("camera") = py::none(),
        py::arg("gripper") = py::none(), py::arg("sensor") = py::none(),
        py::arg("extrinsics") = py::none(), py::arg("top") = 0, py::arg("full") = false,
        py::arg("open_gaps") = true,
        R"doc(Plan grasps on one organized frame.

points: numpy array (H, W, 3) of x, y, z in metres, NaN = no depth; a C-contiguous
  float32 array is read directly into the planner's own layout, any other dtype or
  order is converted to it first (one more copy).
camera: None (intrinsics recovered from the points), a shipped profile name
  (profile_names()["cameras"]), a YAML path, or a dict of the profile's keys
  (width, height, fx, fy, cx, cy[, sensor]).
gripper: None (Baxter 2-7 cm), a shipped profile name (profile_names()["grippers"]),
  a YAML path, or a dict of the profile's keys.
sensor: None or a sensor preset name (sensor_names()); a camera profile with its own
  sensor block and a sensor argument conflict (ValueError).
extrinsics: None, a YAML path or a dict (translation_m, rotation_xyzw[, parent_frame,
  child_frame, workspace]): every TCP pose also in the robot base frame.
top: keep the best `top` grasps (0 = all). full: return the whole document (camera,
  gripper, stats, reason, support plane, timing) instead of the grasp list.
open_gaps: a valid pixel beside missing depth that stays missing out to the frame's
  edge is a depth edge toward it (True, as the programs by default), or a NaN boundary
  (False, the programs' --no-open-gaps: for clouds cropped through an object).

Returns the grasps best first, each a dict of the JSON document's fields (README,
"Output JSON") with vectors as float64 numpy arrays. Raises ValueError (bad input, with
the reason) or KeyError (an unknown profile or sensor name). The GIL is released while
planning.)doc");
  m.def("label_edges", &labelEdges, py::arg("points"), py::arg("camera") = py::none(),
        py::arg("sensor") = py::none(), py::arg("open_gaps") = true,
        R"doc(Edge labels of an organized frame: an (H, W) uint32 array of EDGE_* bits
(EDGE_DD on the object side of depth discontinuities, EDGE_DD_OCCLUDED, EDGE_CD_CONVEX,
EDGE_CD_CONCAVE, EDGE_NAN_BOUNDARY; with EDGE_DD, EDGE_SHADOW across a shadow and
EDGE_OPEN beside missing depth open to the frame's edge; EDGE_SIDE_VALID marks a
measured object side). camera and sensor as for plan(); open_gaps False labels those
open pixels NaN boundaries instead (edgegrasp_edges --no-open-gaps).)doc");
  m.def("load_pcd", &loadPcd, py::arg("path"),
        "An organized PCD file as an (H, W, 3) float32 array (edgegrasp's strict "
        "reader; ValueError naming the file and field when it is not readable).");
  m.def(
      "load_depth_image", &loadDepthImage, py::arg("path"), py::arg("camera"),
      "A 16-bit depth image (PNG or TIFF, 0 = no depth) as an (H, W, 3) float32 "
      "array, back-projected with `camera` (a shipped name, a YAML path or a dict; its "
      "intrinsics and depth_unit_m); ValueError naming the file when it is no depth "
      "image or not the camera's size.");
  m.def(
      "profile_names",
      [] {
        py::dict d;
        py::list g, c;
        for (const auto& kv : io::shippedGrippers())
          g.append(kv.first);
        for (const auto& kv : io::shippedCameras())
          c.append(kv.first);
        d["grippers"] = g;
        d["cameras"] = c;
        return d;
      },
      "The profiles shipped with edgegrasp (samples/), usable by name.");
  m.def(
      "sensor_names", [] { return std::string(SensorModel::presetNames()); },
      "The sensor presets, comma-separated.");
  m.attr("EDGE_DD") = py::int_(static_cast<std::uint32_t>(filters::EDGE_DD));
  m.attr("EDGE_DD_OCCLUDED") =
      py::int_(static_cast<std::uint32_t>(filters::EDGE_DD_OCCLUDED));
  m.attr("EDGE_CD_CONVEX") =
      py::int_(static_cast<std::uint32_t>(filters::EDGE_CD_CONVEX));
  m.attr("EDGE_CD_CONCAVE") =
      py::int_(static_cast<std::uint32_t>(filters::EDGE_CD_CONCAVE));
  m.attr("EDGE_NAN_BOUNDARY") =
      py::int_(static_cast<std::uint32_t>(filters::EDGE_NAN_BOUNDARY));
  m.attr("EDGE_SHADOW") = py::int_(static_cast<std::uint32_t>(filters::EDGE_SHADOW));
  m.attr("EDGE_OPEN") = py::int_(static_cast<std::uint32_t>(filters::EDGE_OPEN));
  m.attr("EDGE_TYPE_MASK") =
      py::int_(static_cast<std::uint32_t>(filters::EDGE_TYPE_MASK));
  m.attr("EDGE_SIDE_VALID") =
      py::int_(static_cast<std::uint32_t>(filters::EDGE_SIDE_VALID));
  m.attr("__version__") = EDGEGRASP_VERSION;
}
