#include <edgegrasp/synth/benchmark_set.h>

#include <Eigen/Geometry>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace edgegrasp {
namespace synth {

namespace {

enum class Kind { Boxes, Cylinders, Spheres, Mixed, Stacked, Touching };

const char*
kindName(Kind k)
{
  switch (k) {
  case Kind::Boxes: return "boxes";
  case Kind::Cylinders: return "cylinders";
  case Kind::Spheres: return "spheres";
  case Kind::Mixed: return "mixed";
  case Kind::Stacked: return "stacked";
  case Kind::Touching: return "touching";
  }
  return "?";
}

Primitive
randomObject(Primitive::Type type, std::mt19937& rng)
{
  std::uniform_real_distribution<double> side(0.035, 0.09), tall(0.05, 0.15),
      rad(0.022, 0.045), yaw(-M_PI, M_PI);
  Primitive p;
  p.type = type;
  if (type == Primitive::Type::Box) {
    p.size = Eigen::Vector3d(side(rng), side(rng), tall(rng));
    p.yaw_rad = yaw(rng);
  }
  else if (type == Primitive::Type::Cylinder)
    p.size = Eigen::Vector3d(rad(rng), 0, tall(rng));
  else
    p.size = Eigen::Vector3d(rad(rng), 0, 0);
  return p;
}

// Horizontal footprint radius of an object.
double
footprint(const Primitive& p)
{
  return p.type == Primitive::Type::Box ? 0.5 * std::hypot(p.size.x(), p.size.y())
                                        : p.size.x();
}

double
height(const Primitive& p)
{
  return p.type == Primitive::Type::Box        ? p.size.z()
         : p.type == Primitive::Type::Cylinder ? p.size.z()
                                               : 2 * p.size.x();
}

} // namespace

std::vector<NamedScene>
benchmarkSet()
{
  std::vector<NamedScene> out;
  const Kind kinds[] = {Kind::Boxes, Kind::Cylinders, Kind::Spheres,
                        Kind::Mixed, Kind::Stacked,   Kind::Touching};
  const int counts[] = {2, 5, 9, 16};
  int index = 0;
  for (Kind kind : kinds)
    for (int count : counts)
      for (int noisy = 0; noisy < 2; ++noisy, ++index) {
        std::mt19937 rng(1000 + index);
        Scene s;
        s.camera =
            index % 2 ? CameraIntrinsics::kinectOne() : CameraIntrinsics::kinectV1();
        std::uniform_real_distribution<double> az(-0.5, 0.5), elev(0.75, 1.05),
            dist(0.75, 0.95);
        const double a = az(rng), e = elev(rng), d = dist(rng);
        s.camera_position =
            Eigen::Vector3d(d * std::cos(e) * std::sin(a),
                            -d * std::cos(e) * std::cos(a), d * std::sin(e));
        s.look_at = Eigen::Vector3d(0, 0, 0.04);
        s.noise.enabled = noisy != 0;
        s.noise.seed = static_cast<std::uint32_t>(index + 1);
        const double spread = 0.10 + 0.025 * count;
        std::uniform_real_distribution<double> pos(-spread, spread);
        std::uniform_int_distribution<int> pick(0, 2);
        int attempts = 0;
        while (static_cast<int>(s.objects.size()) < count && attempts++ < 5000) {
          Primitive::Type type = Primitive::Type::Box;
          if (kind == Kind::Cylinders)
            type = Primitive::Type::Cylinder;
          else if (kind == Kind::Spheres)
            type = Primitive::Type::Sphere;
          else if (kind == Kind::Mixed || kind == Kind::Touching)
            type = static_cast<Primitive::Type>(pick(rng));
          Primitive p = randomObject(type, rng);
          if (kind == Kind::Stacked && s.objects.size() % 2 == 1 &&
              s.objects.back().type == Primitive::Type::Box) {
            // A box on top of the previous box, smaller and turned.
            const Primitive& base = s.objects.back();
            p = randomObject(Primitive::Type::Box, rng);
            p.size.x() = std::min(p.size.x(), 0.9 * base.size.x());
            p.size.y() = std::min(p.size.y(), 0.9 * base.size.y());
            p.center = Eigen::Vector3d(base.center.x(), base.center.y(),
                                       base.size.z() + 0.5 * p.size.z());
            s.objects.push_back(p);
            continue;
          }
          Eigen::Vector3d c(pos(rng), pos(rng), 0);
          if (kind == Kind::Touching && !s.objects.empty()) {
            // Right next to the previous object (1 mm apart), along a random direction.
            const Primitive& prev = s.objects.back();
            std::uniform_real_distribution<double> ang(0, 2 * M_PI);
            const double t = ang(rng);
            const double r = footprint(prev) + footprint(p) + 0.001;
            c = Eigen::Vector3d(prev.center.x() + r * std::cos(t),
                                prev.center.y() + r * std::sin(t), 0);
          }
          bool clash = false;
          for (const Primitive& q : s.objects)
            if (std::hypot(q.center.x() - c.x(), q.center.y() - c.y()) <
                footprint(q) + footprint(p) + (kind == Kind::Touching ? 0.0 : 0.02))
              clash = true;
          if (clash || std::fabs(c.x()) > 0.5 || std::fabs(c.y()) > 0.4)
            continue;
          c.z() = p.type == Primitive::Type::Sphere ? p.size.x() : 0.5 * height(p);
          p.center = c;
          s.objects.push_back(p);
        }
        char name[96];
        std::snprintf(name, sizeof(name), "bench_%02d_%s_%02d_%s_%s", index,
                      kindName(kind), count, noisy ? "noisy" : "clean",
                      index % 2 ? "kinect_one" : "kinect_v1");
        out.push_back({name, s});
      }
  return out;
}

std::vector<FacePair>
graspableFacePairs(const Scene& scene, const std::vector<std::uint32_t>& labels,
                   const GripperProfile& gripper)
{
  std::map<int, int> pixels;
  for (std::uint32_t l : labels)
    if (l >= 20)
      ++pixels[static_cast<int>(l / 10)];
  std::vector<FacePair> out;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const int id = static_cast<int>(k) + 2;
    if (pixels[id] < 200)
      continue;
    const Primitive& p = scene.objects[k];
    std::vector<FacePair> cand;
    if (p.type == Primitive::Type::Box) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      cand.push_back({id, R.col(0), p.size.x()});
      cand.push_back({id, R.col(1), p.size.y()});
    }
    else // a diameter, any horizontal direction
      cand.push_back({id, Eigen::Vector3d::Zero(), 2 * p.size.x()});
    for (const FacePair& f : cand)
      if (f.separation_m >= gripper.min_opening_m &&
          f.separation_m <= gripper.maxObjectWidth())
        out.push_back(f);
  }
  return out;
}

std::size_t
facePairsFound(const Scene& scene, const std::vector<FacePair>& pairs,
               const std::vector<Grasp>& grasps, const std::vector<int>& grasp_objects)
{
  const Eigen::Matrix3d R = cameraRotation(scene);
  std::size_t found = 0;
  for (const FacePair& f : pairs)
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      if (grasp_objects[g] != f.object ||
          std::fabs(grasps[g].width_m - f.separation_m) > 0.01)
        continue;
      const Eigen::Vector3d closing = R * grasps[g].closing;
      const bool along =
          f.axis.isZero() ? std::fabs(closing.z()) < std::sin(20 * M_PI / 180)
                          : std::fabs(closing.dot(f.axis)) > std::cos(20 * M_PI / 180);
      if (along) {
        ++found;
        break;
      }
    }
  return found;
}

double
extentAlong(const Primitive& p, const Eigen::Vector3d& d)
{
  switch (p.type) {
  case Primitive::Type::Box: {
    const Eigen::Matrix3d B =
        Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    double e = 0;
    for (int a = 0; a < 3; ++a)
      e += std::fabs(d.dot(B.col(a))) * p.size[a];
    return e;
  }
  case Primitive::Type::Cylinder: {
    const double dz = std::min(1.0, std::fabs(d.z()));
    return 2 * p.size.x() * std::sqrt(1 - dz * dz) + p.size.z() * dz;
  }
  default: return 2 * p.size.x();
  }
}

double
surfaceDistance(const Primitive& p, const Eigen::Vector3d& q)
{
  // Box and cylinder: distance outside (a positive part) or the nearest face inside.
  auto solid = [](const Eigen::Vector2d& out) {
    const Eigen::Vector2d pos = out.cwiseMax(0.0);
    return pos.norm() > 0 ? pos.norm() : -std::max(out.x(), out.y());
  };
  const Eigen::Vector3d l = q - p.center;
  switch (p.type) {
  case Primitive::Type::Box: {
    const Eigen::Vector3d b =
        Eigen::AngleAxisd(-p.yaw_rad, Eigen::Vector3d::UnitZ()) * l;
    const Eigen::Vector3d out = b.cwiseAbs() - 0.5 * p.size;
    const Eigen::Vector3d pos = out.cwiseMax(0.0);
    return pos.norm() > 0 ? pos.norm() : -out.maxCoeff();
  }
  case Primitive::Type::Cylinder: {
    const Eigen::Vector2d out(l.head<2>().norm() - p.size.x(),
                              std::fabs(l.z()) - 0.5 * p.size.z());
    return std::fabs(solid(out));
  }
  default: return std::fabs(l.norm() - p.size.x());
  }
}

namespace {

// The chord of the line o + t·d (local frame of the primitive, d unit) through the
// solid: [t0, t1], or false when the line misses it.
bool
chord(const Primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
      double& t0, double& t1)
{
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  // Slabs: a box's three, a cylinder's axial one.
  auto slab = [&](double oa, double da, double h) {
    if (std::fabs(da) < 1e-15)
      return std::fabs(oa) <= h;
    double a = (-h - oa) / da, b = (h - oa) / da;
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  // Round: |o + t d|² ≤ r² over the first n coordinates.
  auto round = [&](int n, double r) {
    double a = 0, b = 0, c = -r * r;
    for (int i = 0; i < n; ++i) {
      a += d[i] * d[i];
      b += o[i] * d[i];
      c += o[i] * o[i];
    }
    if (a < 1e-15)
      return c <= 0;
    const double disc = b * b - a * c;
    if (disc < 0)
      return false;
    const double s = std::sqrt(disc);
    t0 = std::max(t0, (-b - s) / a);
    t1 = std::min(t1, (-b + s) / a);
    return t0 <= t1;
  };
  switch (p.type) {
  case Primitive::Type::Box:
    return slab(o.x(), d.x(), 0.5 * p.size.x()) &&
           slab(o.y(), d.y(), 0.5 * p.size.y()) && slab(o.z(), d.z(), 0.5 * p.size.z());
  case Primitive::Type::Cylinder:
    return slab(o.z(), d.z(), 0.5 * p.size.z()) && round(2, p.size.x());
  default: return round(3, p.size.x());
  }
}

} // namespace

double
jawSpan(const Primitive& p, const Eigen::Vector3d& centre,
        const Eigen::Vector3d& closing, const Eigen::Vector3d& third,
        const Eigen::Vector3d& approach, double pad_width_m, double pad_from_m,
        double pad_to_m)
{
  const Eigen::Matrix3d to_local =
      Eigen::AngleAxisd(-p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d d = to_local * closing.normalized();
  // Lines along the closing axis through the pad face, 0.5 mm apart.
  const int nx = std::max(1, static_cast<int>(std::ceil(pad_width_m / 0.0005)));
  const int nz =
      std::max(1, static_cast<int>(std::ceil((pad_to_m - pad_from_m) / 0.0005)));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i <= nx; ++i)
    for (int k = 0; k <= nz; ++k) {
      const double x = pad_width_m * (static_cast<double>(i) / nx - 0.5);
      const double z =
          pad_from_m + (pad_to_m - pad_from_m) * static_cast<double>(k) / nz;
      const Eigen::Vector3d o =
          to_local * (centre + x * third + z * approach - p.center);
      double t0, t1;
      if (chord(p, o, d, t0, t1)) {
        lo = std::min(lo, t0);
        hi = std::max(hi, t1);
      }
    }
  return hi >= lo ? hi - lo : 0.0;
}

double
padSpan(const Scene& scene, const Grasp& grasp, int object,
        const GripperProfile& gripper)
{
  const Eigen::Matrix3d R = cameraRotation(scene);
  const Primitive& p = scene.objects.at(static_cast<std::size_t>(object - 2));
  return jawSpan(p, scene.camera_position + R * grasp.position,
                 (R * grasp.closing).normalized(), R * grasp.third, R * grasp.approach,
                 gripper.finger_width_m, grasp.insertion_m - gripper.finger_length_m,
                 grasp.insertion_m);
}

void
judgeTrueWidths(const Scene& scene, const std::vector<Grasp>& grasps,
                const GripperProfile& gripper, eval::SceneScore& s)
{
  if (gripper.threeFinger())
    return;
  std::set<int> detected;
  s.valid = 0;
  for (std::size_t g = 0; g < grasps.size() && g < s.verdicts.size(); ++g) {
    eval::Verdict& v = s.verdicts[g];
    if (v.valid && v.object[0] >= 2 &&
        v.object[0] - 2 < static_cast<int>(scene.objects.size())) {
      const double span = padSpan(scene, grasps[g], v.object[0], gripper);
      if (!(span > 0)) {
        v.valid = false;
        v.why = "the pads miss the object";
      }
      else if (span > gripper.max_opening_m || span < gripper.min_opening_m) {
        v.valid = false;
        std::ostringstream why;
        why << "true width under the pads " << std::fixed << std::setprecision(1)
            << 100 * span << " cm outside the gripper range";
        v.why = why.str();
      }
    }
    if (v.valid) {
      ++s.valid;
      detected.insert(v.object[0]);
    }
  }
  s.detected.assign(detected.begin(), detected.end());
}

std::vector<WidthError>
widthErrors(const Scene& scene, const std::vector<Grasp>& grasps,
            const std::vector<int>& grasp_objects, const GripperProfile& gripper)
{
  const Eigen::Matrix3d R = cameraRotation(scene);
  std::vector<WidthError> out;
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const int id = grasp_objects[g];
    if (id < 2 || id - 2 >= static_cast<int>(scene.objects.size()))
      continue;
    const Primitive& p = scene.objects[static_cast<std::size_t>(id - 2)];
    const Eigen::Vector3d closing = (R * grasps[g].closing).normalized();
    const Grasp& gr = grasps[g];
    const double span = padSpan(scene, gr, id, gripper);
    out.push_back(
        {g, id, p.type, gr.width_m - extentAlong(p, closing), gr.width_m - span});
  }
  return out;
}

} // namespace synth
} // namespace edgegrasp
