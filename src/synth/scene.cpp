#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/synth/scene.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

namespace edgegrasp {
namespace synth {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Hit {
  double t = kInf;
  int surface = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

// Ray o + t d against an axis-aligned box [-h, h] (local frame); face = 2·axis + (sign
// > 0).
void
hitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
       int id, Hit& best, double t_min)
{
  double t0 = -kInf, t1 = kInf;
  int axis0 = -1;
  double sign0 = 0;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-15) {
      if (o[a] < -h[a] || o[a] > h[a])
        return;
      continue;
    }
    double ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
    double s = -1;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1;
    }
    if (ta > t0) {
      t0 = ta;
      axis0 = a;
      sign0 = s;
    }
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t0 < t_min || t0 >= best.t || axis0 < 0)
    return;
  best.t = t0;
  best.surface = id * 8 + 2 * axis0 + (sign0 > 0 ? 1 : 0);
  best.normal = Eigen::Vector3d::Zero();
  best.normal[axis0] = sign0;
}

void
hitCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hh,
            int id, Hit& best, double t_min)
{
  // Side.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double z = o.z() + t * d.z();
      if (t >= t_min && t < best.t && std::fabs(z) <= hh) {
        best.t = t;
        best.surface = id * 8 + 0;
        best.normal =
            Eigen::Vector3d(o.x() + t * d.x(), o.y() + t * d.y(), 0).normalized();
      }
    }
  }
  // Caps.
  if (std::fabs(d.z()) > 1e-15)
    for (int s = -1; s <= 1; s += 2) {
      const double t = (s * hh - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (t >= t_min && t < best.t && p.x() * p.x() + p.y() * p.y() <= r * r &&
          d.z() * s < 0) {
        best.t = t;
        best.surface = id * 8 + (s > 0 ? 1 : 2);
        best.normal = Eigen::Vector3d(0, 0, s);
      }
    }
}

void
hitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, int id,
          Hit& best, double t_min)
{
  const double b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = b * b - c * d.squaredNorm();
  if (disc < 0)
    return;
  const double t = (-b - std::sqrt(disc)) / d.squaredNorm();
  if (t >= t_min && t < best.t) {
    best.t = t;
    best.surface = id * 8;
    best.normal = (o + t * d).normalized();
  }
}

// World-frame ray against the whole scene.
Hit
castRay(const Scene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
        double t_min)
{
  Hit best;
  if (s.table && std::fabs(d.z()) > 1e-15) {
    const double t = (s.table_height_m - o.z()) / d.z();
    const Eigen::Vector3d p = o + t * d;
    if (t >= t_min && d.z() < 0 && std::fabs(p.x()) <= 0.5 * s.table_size_m.x() &&
        std::fabs(p.y()) <= 0.5 * s.table_size_m.y()) {
      best.t = t;
      best.surface = 0;
      best.normal = Eigen::Vector3d::UnitZ();
    }
  }
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const Primitive& pr = s.objects[k];
    const int id = static_cast<int>(k) + 1;
    const Eigen::Matrix3d r_inv =
        Eigen::AngleAxisd(-pr.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d lo = r_inv * (o - pr.center), ld = r_inv * d;
    Hit local = best;
    switch (pr.type) {
    case Primitive::Type::Box: hitBox(lo, ld, 0.5 * pr.size, id, local, t_min); break;
    case Primitive::Type::Cylinder:
      hitCylinder(lo, ld, pr.size.x(), 0.5 * pr.size.z(), id, local, t_min);
      break;
    case Primitive::Type::Sphere:
      hitSphere(lo, ld, pr.size.x(), id, local, t_min);
      break;
    }
    if (local.surface != best.surface || local.t != best.t) {
      best = local;
      best.normal = r_inv.transpose() * local.normal;
    }
  }
  return best;
}

} // namespace

std::string
Scene::validate() const
{
  std::ostringstream e;
  const std::string cam = camera.validate();
  if (!cam.empty())
    return cam;
  if ((camera_position - look_at).norm() < 1e-6)
    return "camera position and look_at coincide";
  const Eigen::Vector3d fwd = (look_at - camera_position).normalized();
  if (std::fabs(fwd.z()) > 0.999999)
    return "camera must not look straight along the world z axis (image up is "
           "undefined); "
           "tilt it slightly";
  if (table && !(table_size_m.x() > 0 && table_size_m.y() > 0))
    return "table size must be > 0 m";
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const Primitive& p = objects[k];
    const bool ok = p.type == Primitive::Type::Box ? (p.size.array() > 0).all()
                    : p.type == Primitive::Type::Cylinder
                        ? (p.size.x() > 0 && p.size.z() > 0)
                        : p.size.x() > 0;
    if (!ok || !p.center.allFinite() || !std::isfinite(p.yaw_rad)) {
      e << "object " << k + 1 << " has a non-positive size or a non-finite pose";
      return e.str();
    }
  }
  if (noise.enabled &&
      (noise.axial_scale < 0 || noise.inverse_depth_step < 0 ||
       noise.dropout_probability < 0 || noise.dropout_probability > 1 ||
       !(noise.grazing_limit_deg > 0 && noise.grazing_limit_deg <= 90)))
    return "noise parameters out of range (axial_scale >= 0, inverse_depth_step >= 0, "
           "dropout_probability in [0, 1], grazing_limit_deg in (0, 90])";
  return {};
}

Eigen::Matrix3d
cameraRotation(const Scene& s)
{
  const Eigen::Vector3d zc = (s.look_at - s.camera_position).normalized();
  const Eigen::Vector3d xc = zc.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d yc = zc.cross(xc);
  Eigen::Matrix3d r;
  r.col(0) = xc;
  r.col(1) = yc;
  r.col(2) = zc;
  return r;
}

bool
render(const Scene& s, Rendering& out, std::string& error)
{
  return renderWith(
      s,
      [&s](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
        const Hit h = castRay(s, o, d, 1e-6);
        RayHit r;
        r.t = h.t;
        r.surface = h.surface;
        r.normal = h.normal;
        return r;
      },
      out, error);
}

namespace {

// Unit-variance Gaussian noise per pixel from its own seeded stream, averaged over
// the sensor's matching window (correlation_px at the depth imager's focal length, in
// this camera's pixels) and rescaled: neighbouring pixels share most of their noise, as
// block matching gives it. Independent pixels when the window is under 2 px.
std::vector<double>
correlatedNoise(const Scene& s)
{
  const CameraIntrinsics& k = s.camera;
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::mt19937 rng(s.noise.seed * 2246822519u + 13u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> g(n);
  for (double& x : g)
    x = gauss(rng);
  const SensorModel& m = k.sensor;
  const double scale = m.focal_px > 0 ? k.fx / m.focal_px : 1.0;
  const int r = static_cast<int>(std::lround(0.5 * (m.correlation_px * scale - 1.0)));
  if (r < 1)
    return g;
  // Box sums of side 2r+1 over the root of their count (variance 1): rows, then
  // columns.
  auto boxPass = [&](const std::vector<double>& in, int stride, int len, int along) {
    std::vector<double> res(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const int pos = static_cast<int>(along == 0 ? i % w : i / w);
      double sum = 0;
      int cnt = 0;
      for (int d = std::max(-r, -pos); d <= std::min(r, len - 1 - pos); ++d, ++cnt)
        sum +=
            in[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + d * stride)];
      res[i] = sum / std::sqrt(double(cnt));
    }
    return res;
  };
  return boxPass(boxPass(g, 1, w, 0), w, h, 1);
}

void
setDepth(const CameraIntrinsics& k, std::size_t i, double z, Rendering& out)
{
  const int u = static_cast<int>(i % k.width), v = static_cast<int>(i / k.width);
  out.xyz.x[i] = static_cast<float>((u - k.cx) / k.fx * z);
  out.xyz.y[i] = static_cast<float>((v - k.cy) / k.fy * z);
  out.xyz.z[i] = static_cast<float>(z);
}

void
dropPixel(std::size_t i, Rendering& out)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.xyz.x[i] = out.xyz.y[i] = out.xyz.z[i] = nan;
  out.labels[i] = 0;
}

// The ground truth's depth jump between neighbours, nearer depth z: more than 2 % of
// it, or 1 cm.
double
exactJump(double z)
{
  return std::max(0.02 * z, 0.01);
}

// Active stereo spreads a depth jump onto the farther surface: the window of the block
// matcher straddles the jump and the nearer, more textured surface wins. A pixel on the
// far side, d ≤ R px (R = SensorModel::rampPx at the image's focal length) along its
// row or column from the near pixel of a jump of the exact depth between neighbours
// (exactJump), every pixel on the way rendered and none of them a step up onto a
// farther surface, is moved from the near pixel's depth toward its own: it keeps
// d/(R + 1) of their difference. A pixel that keeps less than half of it takes the near
// pixel's label. The nearest such jump of the four ways counts.
void
stereoRamps(const CameraIntrinsics& k, const std::vector<double>& exact_z,
            Rendering& out)
{
  const int r = k.sensor.rampPx(k.fx);
  if (r <= 0)
    return;
  const int w = k.width, h = k.height;
  // Depths and labels as rendered: the ramps read these, not each other's.
  const std::vector<float> z(out.xyz.z.begin(), out.xyz.z.end());
  const std::vector<std::uint32_t> labels = out.labels;
  const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!std::isfinite(z[i]) || !std::isfinite(exact_z[i]))
        continue;
      // The nearest near side of a jump that way: d and the near pixel's depth.
      int best = r + 1;
      float near = z[i];
      std::uint32_t near_label = 0;
      for (int q = 0; q < 4; ++q)
        for (int d = 1; d < best; ++d) {
          const int uu = u + d * du[q], vv = v + d * dv[q];
          if (uu < 0 || vv < 0 || uu >= w || vv >= h)
            break;
          const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
          const std::size_t prev = j - static_cast<std::size_t>(du[q] + dv[q] * w);
          const double zj = exact_z[j];
          if (!std::isfinite(zj) || !std::isfinite(z[j]))
            break;
          // Onto a farther surface first: pixel i is not beside this way's jump.
          if (zj - exact_z[prev] > exactJump(exact_z[prev]))
            break;
          if (exact_z[prev] - zj > exactJump(zj) && exact_z[i] - zj > exactJump(zj)) {
            best = d;
            near = z[j];
            near_label = labels[j];
            break;
          }
        }
      if (best <= r) {
        const double a = double(best) / (r + 1);
        setDepth(k, i, near + a * (z[i] - near), out);
        if (a < 0.5) // nearer the near depth: labelled as what it shows
          out.labels[i] = near_label;
      }
    }
}

// What a named sensor adds beyond per-pixel noise, from its own seeded stream:
// time of flight — flying pixels (the pixel beside a jump, on the far side, returns a
// blend of both depths) and multipath (depth lengthened by up to 4 mm within 6 px of a
// concave crease); active stereo — ramps (stereoRamps), then holes beside jumps (half
// the far-side pixels) and speckles (3x3 islands of wrong depth, 8 σ off, on 1 pixel in
// 5000).
void
sensorArtefacts(const Scene& s, const std::vector<double>& exact_z, Rendering& out)
{
  using filters::EDGE_CD_CONCAVE;
  const CameraIntrinsics& k = s.camera;
  const SensorModel& sensor = k.sensor;
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::mt19937 rng(s.noise.seed * 2654435761u + 97u);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto valid = [&](std::size_t i) {
    return std::isfinite(out.xyz.z[i]);
  };
  // Far-side pixels beside a jump of the exact depth, 4-neighbourhood.
  std::vector<std::size_t> far_side;
  std::vector<double> near_z;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!std::isfinite(exact_z[i]))
        continue;
      double nearest = exact_z[i];
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int q = 0; q < 4; ++q) {
        const int uu = u + du[q], vv = v + dv[q];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h)
          continue;
        const double zj = exact_z[static_cast<std::size_t>(vv) * w + uu];
        if (std::isfinite(zj) && exact_z[i] - zj > exactJump(zj))
          nearest = std::min(nearest, zj);
      }
      if (nearest < exact_z[i]) {
        far_side.push_back(i);
        near_z.push_back(nearest);
      }
    }
  if (sensor.kind == SensorModel::Kind::TimeOfFlight) {
    for (std::size_t m = 0; m < far_side.size(); ++m) {
      const std::size_t i = far_side[m];
      const double a = uni(rng), p = uni(rng);
      if (p < 0.6 && valid(i))
        setDepth(k, i, near_z[m] + (0.1 + 0.8 * a) * (exact_z[i] - near_z[m]), out);
    }
    constexpr int kReach = 6;
    constexpr double kBias = 0.004;
    std::vector<double> bias(n, 0.0);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        if (!(out.gt_edges[static_cast<std::size_t>(v) * w + u] & EDGE_CD_CONCAVE))
          continue;
        for (int dv = -kReach; dv <= kReach; ++dv)
          for (int du = -kReach; du <= kReach; ++du) {
            const int uu = u + du, vv = v + dv;
            if (uu < 0 || vv < 0 || uu >= w || vv >= h)
              continue;
            const double d = std::sqrt(double(du * du + dv * dv));
            if (d > kReach)
              continue;
            double& b = bias[static_cast<std::size_t>(vv) * w + uu];
            b = std::max(b, kBias * (1.0 - d / kReach));
          }
      }
    for (std::size_t i = 0; i < n; ++i)
      if (bias[i] > 0 && valid(i))
        setDepth(k, i, out.xyz.z[i] + bias[i], out);
    return;
  }
  if (sensor.kind != SensorModel::Kind::ActiveStereo)
    return;
  stereoRamps(k, exact_z, out);
  for (std::size_t i : far_side)
    if (uni(rng) < 0.5)
      dropPixel(i, out);
  for (int v = 1; v + 1 < h; ++v)
    for (int u = 1; u + 1 < w; ++u) {
      if (uni(rng) >= 2e-4)
        continue;
      const std::size_t c = static_cast<std::size_t>(v) * w + u;
      if (!valid(c))
        continue;
      const double off = 8.0 * sensor.axialSigma(out.xyz.z[c]) * gauss(rng);
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const std::size_t i = static_cast<std::size_t>(v + dv) * w + (u + du);
          if (valid(i))
            setDepth(k, i, out.xyz.z[i] + off, out);
        }
    }
}

// Ground-truth edges (out.gt_edges) from the exact geometry (exact_z, out.surface): a
// change of surface between 4-neighbours with a depth gap larger than exactJump is DD
// on the nearer pixel, and so is a surface beside a ray that hits nothing (seen against
// nothing); a change of surface without a gap is a crease, convex within one solid,
// concave between solids.
void
groundTruthEdges(int w, int h, const std::vector<double>& exact_z, Rendering& out)
{
  using namespace edgegrasp::filters;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> su(n, 0.0f), sv(n, 0.0f);
  const int du4[2] = {1, 0}, dv4[2] = {0, 1};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      for (int q = 0; q < 2; ++q) {
        const int uu = u + du4[q], vv = v + dv4[q];
        if (uu >= w || vv >= h)
          continue;
        const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
        if ((out.surface[i] < 0 && out.surface[j] < 0) ||
            out.surface[j] == out.surface[i])
          continue;
        const double inf = std::numeric_limits<double>::infinity();
        const double zi = out.surface[i] < 0 ? inf : exact_z[i],
                     zj = out.surface[j] < 0 ? inf : exact_z[j];
        const double t = exactJump(std::min(zi, zj));
        if (std::fabs(zi - zj) > t) {
          const std::size_t near = zi < zj ? i : j;
          out.gt_edges[near] |= EDGE_DD;
          const float sign =
              near == i ? -1.0f : 1.0f; // object side points away from far
          su[near] += sign * du4[q];
          sv[near] += sign * dv4[q];
        }
        else {
          const std::uint32_t type = out.surface[i] / 8 == out.surface[j] / 8
                                         ? EDGE_CD_CONVEX
                                         : EDGE_CD_CONCAVE;
          out.gt_edges[i] |= type;
          out.gt_edges[j] |= type;
        }
      }
    }
  for (std::size_t i = 0; i < n; ++i)
    if (out.gt_edges[i] & EDGE_DD)
      out.gt_edges[i] = withObjectSide(EDGE_DD, su[i], sv[i]);
}

} // namespace

bool
renderWith(const Scene& s, const RayCaster& cast, Rendering& out, std::string& error)
{
  error = s.validate();
  if (!error.empty())
    return false;
  const CameraIntrinsics& k = s.camera;
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  out.xyz.resize(w, h);
  out.labels.assign(n, 0);
  out.gt_edges.assign(n, 0);
  out.surface.assign(n, -1);
  const Eigen::Matrix3d r = cameraRotation(s);
  // Unspecified sensor: the Kinect v1 model of `noise`. A named one: its own σ(z) and
  // steps; triangulating sensors' second viewpoint (projector or second imager) at
  // their baseline, none for time of flight.
  const SensorModel& sensor = k.sensor;
  const bool modelled = sensor.kind != SensorModel::Kind::Unspecified;
  const double baseline = !modelled ? s.noise.projector_baseline_m
                          : sensor.kind == SensorModel::Kind::TimeOfFlight
                              ? 0.0
                              : sensor.baseline_m;
  const Eigen::Vector3d projector = s.camera_position + baseline * r.col(0);
  std::mt19937 rng(s.noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double cos_graze = std::cos(s.noise.grazing_limit_deg * M_PI / 180.0);
  std::vector<double> exact_z(n, std::numeric_limits<double>::quiet_NaN());
  const std::vector<double> field =
      modelled && s.noise.enabled ? correlatedNoise(s) : std::vector<double>();

  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Eigen::Vector3d ray_c((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d d = r * ray_c;
      const RayHit hit = cast(s.camera_position, d);
      // Random draws happen for every pixel so that noise is a pure function of the
      // seed.
      const double g = gauss(rng), drop = uni(rng);
      if (hit.surface < 0)
        continue;
      double z = hit.t; // ray_c has z = 1, so t is the optical-axis depth
      exact_z[i] = z;
      out.surface[i] = hit.surface;
      const int prim = hit.surface / 8;
      out.labels[i] = prim == 0 ? 1u : static_cast<std::uint32_t>(10 * (prim + 1));
      if (s.noise.enabled) {
        const Eigen::Vector3d p = s.camera_position + hit.t * d;
        bool missing = drop < s.noise.dropout_probability;
        if (std::fabs(hit.normal.dot(d.normalized())) < cos_graze)
          missing = true;
        if (!missing && baseline > 0) {
          const Eigen::Vector3d to_p = p - projector;
          const double len = to_p.norm();
          const RayHit blocker = cast(projector, to_p / len);
          if (blocker.t < len - 1e-4)
            missing = true;
        }
        if (missing) {
          out.labels[i] = 0;
          continue;
        }
        if (!modelled) {
          const double sigma =
              s.noise.axial_scale * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4));
          z += sigma * g;
          if (s.noise.inverse_depth_step > 0) {
            const double q = s.noise.inverse_depth_step;
            z = 1.0 / (std::round(1.0 / (z * q)) * q);
          }
        }
        else {
          z += s.noise.axial_scale * sensor.axialSigma(z) * field[i];
          // Disparity steps: inverse depth quantized in steps of δd/(f·b).
          const double q = sensor.depthStep(1.0);
          if (q > 0)
            z = 1.0 / (std::round(1.0 / (z * q)) * q);
        }
      }
      out.xyz.x[i] = static_cast<float>(ray_c.x() * z);
      out.xyz.y[i] = static_cast<float>(ray_c.y() * z);
      out.xyz.z[i] = static_cast<float>(z);
    }

  groundTruthEdges(w, h, exact_z, out);
  if (s.noise.enabled && modelled)
    sensorArtefacts(s, exact_z, out);
  return true;
}

} // namespace synth
} // namespace edgegrasp
