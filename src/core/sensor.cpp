#include <edgegrasp/sensor.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

namespace edgegrasp {

namespace {

bool
triangulating(SensorModel::Kind k)
{
  return k == SensorModel::Kind::StructuredLight ||
         k == SensorModel::Kind::ActiveStereo;
}

} // namespace

double
SensorModel::axialSigma(double z) const
{
  if (triangulating(kind))
    return z * z * disparity_sigma_px / (focal_px * baseline_m);
  if (kind == Kind::TimeOfFlight)
    return tof_sigma_m + tof_sigma_quad_m * z * z;
  return 0.0;
}

double
SensorModel::depthStep(double z) const
{
  if (triangulating(kind))
    return z * z * disparity_step_px / (focal_px * baseline_m);
  return 0.0;
}

std::string
SensorModel::validate() const
{
  std::ostringstream s;
  if (kind == Kind::Unspecified)
    return {};
  if (triangulating(kind)) {
    if (!(baseline_m > 0.001 && baseline_m <= 1.0))
      s << "sensor baseline_m must be in (0.001, 1] m, got " << baseline_m;
    else if (!(focal_px >= 10.0 && focal_px <= 1e5))
      s << "sensor focal_px must be in [10, 100000] px, got " << focal_px;
    else if (!(disparity_sigma_px > 0.0 && disparity_sigma_px <= 5.0))
      s << "sensor disparity_sigma_px must be in (0, 5] px, got " << disparity_sigma_px;
    else if (!(disparity_step_px >= 0.0 && disparity_step_px <= 5.0))
      s << "sensor disparity_step_px must be in [0, 5] px, got " << disparity_step_px;
  }
  else if (!(tof_sigma_m >= 0.0 && tof_sigma_m <= 0.05))
    s << "sensor tof_sigma_m must be in [0, 0.05] m, got " << tof_sigma_m;
  else if (!(tof_sigma_quad_m >= 0.0 && tof_sigma_quad_m <= 0.05))
    s << "sensor tof_sigma_quad_m must be in [0, 0.05] m, got " << tof_sigma_quad_m;
  else if (!(tof_sigma_m + tof_sigma_quad_m > 0.0))
    s << "sensor tof_sigma_m and tof_sigma_quad_m are both 0: a time-of-flight sensor "
         "needs a noise level";
  if (!s.str().empty())
    return s.str();
  if (!(min_range_m >= 0.0 && min_range_m < 100.0))
    s << "sensor min_range_m must be in [0, 100) m, got " << min_range_m;
  else if (!(max_range_m > min_range_m && max_range_m <= 100.0))
    s << "sensor max_range_m must be in (min_range_m, 100] m, got " << max_range_m;
  return s.str();
}

SensorModel
SensorModel::kinectV1()
{
  SensorModel s;
  s.kind = Kind::StructuredLight;
  s.name = "kinect_v1";
  s.baseline_m = 0.075;
  s.focal_px = 580.0;
  s.disparity_sigma_px = 0.087;
  s.disparity_step_px = 0.125;
  s.min_range_m = 0.5;
  s.max_range_m = 4.5;
  return s;
}

SensorModel
SensorModel::kinectOne()
{
  SensorModel s;
  s.kind = Kind::TimeOfFlight;
  s.name = "kinect_one";
  s.tof_sigma_m = 0.0012;
  s.tof_sigma_quad_m = 0.0003;
  s.min_range_m = 0.5;
  s.max_range_m = 4.5;
  return s;
}

SensorModel
SensorModel::realsenseD415()
{
  SensorModel s;
  s.kind = Kind::ActiveStereo;
  s.name = "realsense_d415";
  s.baseline_m = 0.055;
  s.focal_px = 1000.0;
  s.disparity_sigma_px = 0.08;
  s.min_range_m = 0.3;
  s.max_range_m = 3.0;
  return s;
}

SensorModel
SensorModel::realsenseD435()
{
  SensorModel s;
  s.kind = Kind::ActiveStereo;
  s.name = "realsense_d435";
  s.baseline_m = 0.050;
  s.focal_px = 384.0;
  s.disparity_sigma_px = 0.08;
  s.min_range_m = 0.3;
  s.max_range_m = 3.0;
  return s;
}

bool
SensorModel::preset(const std::string& name, SensorModel& out)
{
  if (name == "kinect_v1")
    out = kinectV1();
  else if (name == "kinect_one")
    out = kinectOne();
  else if (name == "realsense_d415")
    out = realsenseD415();
  else if (name == "realsense_d435")
    out = realsenseD435();
  else
    return false;
  return true;
}

const char*
SensorModel::presetNames()
{
  return "kinect_v1, kinect_one, realsense_d415, realsense_d435";
}

const char*
SensorModel::kindName(Kind kind)
{
  switch (kind) {
  case Kind::StructuredLight: return "structured_light";
  case Kind::ActiveStereo: return "active_stereo";
  case Kind::TimeOfFlight: return "time_of_flight";
  case Kind::Unspecified: break;
  }
  return "unspecified";
}

bool
SensorModel::parseKind(const std::string& text, Kind& kind)
{
  for (Kind k : {Kind::StructuredLight, Kind::ActiveStereo, Kind::TimeOfFlight})
    if (text == kindName(k)) {
      kind = k;
      return true;
    }
  return false;
}

filters::EdgeParams
applySensor(const SensorModel& sensor, filters::EdgeParams edges)
{
  if (sensor.kind == SensorModel::Kind::Unspecified)
    return edges;
  // σ(z) and the step in the form the labeller evaluates: const + quad·z².
  edges.noise_sigma_const_m =
      sensor.kind == SensorModel::Kind::TimeOfFlight ? float(sensor.tof_sigma_m) : 0.0f;
  edges.noise_sigma_quad_m = float(sensor.axialSigma(1.0) - edges.noise_sigma_const_m);
  edges.noise_step_quad_m = float(sensor.depthStep(1.0));
  edges.dd_noise_sigmas = kDdNoiseSigmas;
  // Beyond the range the noise outgrows any threshold (the far floor's false DD
  // stripes); nearer than the minimum a sensor returns nothing or real surfaces, so the
  // minimum stays the caller's.
  if (sensor.max_range_m > 0)
    edges.max_depth_m = std::min(edges.max_depth_m, float(sensor.max_range_m));
  return edges;
}

namespace {

using filters::EdgeParams;
using filters::OrganizedXYZ;

float
depthAt(const OrganizedXYZ& xyz, int u, int v)
{
  if (u < 0 || v < 0 || u >= xyz.width || v >= xyz.height)
    return std::numeric_limits<float>::quiet_NaN();
  const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
  return xyz.finite(i) ? xyz.z[i] : std::numeric_limits<float>::quiet_NaN();
}

// A pixel separated by a depth jump from both sides along one of 4 axes, with the sides
// at one or two pixels: the depth of a ToF pixel that saw both surfaces.
bool
flying(const OrganizedXYZ& xyz, const EdgeParams& edges, int u, int v, float z)
{
  static constexpr int kAxes[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (const auto& a : kAxes)
    for (int r = 1; r <= 2; ++r) {
      const float za = depthAt(xyz, u - r * a[0], v - r * a[1]);
      const float zb = depthAt(xyz, u + r * a[0], v + r * a[1]);
      if (!std::isfinite(za) || !std::isfinite(zb))
        continue;
      // A jump on both sides of the pixel: it belongs to neither surface.
      const float lo = std::min(za, zb), hi = std::max(za, zb);
      if (z - lo > edges.jumpThreshold(lo) && hi - z > edges.jumpThreshold(z))
        return true;
    }
  return false;
}

std::size_t
removeFlyingPixels(const EdgeParams& edges, OrganizedXYZ& xyz)
{
  std::vector<std::size_t> drop;
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (xyz.finite(i) && flying(xyz, edges, u, v, xyz.z[i]))
        drop.push_back(i);
    }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i : drop)
    xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
  return drop.size();
}

// 4-connected regions of valid pixels whose neighbour steps stay under the jump
// threshold; regions under max_px pixels are cleared.
std::size_t
removeSpeckles(const EdgeParams& edges, int max_px, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::size_t> stack, region;
  std::size_t removed = 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s] || !xyz.finite(s))
      continue;
    seen[s] = 1;
    stack.assign(1, s);
    region.clear();
    bool small = true;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      if (small) {
        region.push_back(i);
        small = static_cast<int>(region.size()) < max_px;
      }
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h)
          continue;
        const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
        if (seen[j] || !xyz.finite(j))
          continue;
        if (std::fabs(xyz.z[j] - xyz.z[i]) >
            edges.jumpThreshold(std::min(xyz.z[i], xyz.z[j])))
          continue;
        seen[j] = 1;
        stack.push_back(j);
      }
    }
    if (!small)
      continue;
    for (std::size_t i : region)
      xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
    removed += region.size();
  }
  return removed;
}

} // namespace

PrefilterCounts
prefilterDepth(const SensorModel& sensor, const EdgeParams& edges, OrganizedXYZ& xyz)
{
  PrefilterCounts c;
  if (sensor.kind == SensorModel::Kind::TimeOfFlight)
    c.flying = removeFlyingPixels(edges, xyz);
  else if (sensor.kind == SensorModel::Kind::ActiveStereo) {
    const double area = double(xyz.width) * xyz.height / (640.0 * 480.0);
    const int max_px = std::max(4, static_cast<int>(std::lround(kMaxSpecklePx * area)));
    c.speckle = removeSpeckles(edges, max_px, xyz);
  }
  return c;
}

} // namespace edgegrasp
