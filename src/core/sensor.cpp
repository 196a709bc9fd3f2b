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
    else if (!(correlation_px >= 0.0 && correlation_px <= 50.0))
      s << "sensor correlation_px must be in [0, 50] px, got " << correlation_px;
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
  s.correlation_px = 9.0;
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
  s.correlation_px = 7.0;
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
  s.correlation_px = 7.0;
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
applySensor(const SensorModel& sensor, filters::EdgeParams edges, double image_focal_px)
{
  if (sensor.kind == SensorModel::Kind::Unspecified)
    return edges;
  // σ(z) and the step in the form the labeller evaluates: const + quad·z².
  edges.noise_sigma_const_m =
      sensor.kind == SensorModel::Kind::TimeOfFlight ? float(sensor.tof_sigma_m) : 0.0f;
  edges.noise_sigma_quad_m = float(sensor.axialSigma(1.0) - edges.noise_sigma_const_m);
  edges.noise_step_quad_m = float(sensor.depthStep(1.0));
  edges.dd_noise_sigmas = kDdNoiseSigmas;
  // Chord at 1 m: step·(1 m)/f. Noise σ(1 m) bends it by 2·atan(σ/chord).
  const double f = image_focal_px > 0    ? image_focal_px
                   : sensor.focal_px > 0 ? sensor.focal_px
                                         : 525.0;
  const double half_low = 0.5 * edges.crease_low_angle_deg * M_PI / 180.0;
  const double step = sensor.axialSigma(1.0) * f / std::tan(half_low);
  if (std::isfinite(step))
    edges.crease_step_px = std::max(
        edges.crease_step_px, static_cast<int>(std::lround(std::min(step, 50.0))));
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

// Depths with every invalid pixel as NaN (x or y not finite counts as invalid too).
std::vector<float>
validDepths(const OrganizedXYZ& xyz)
{
  std::vector<float> z(xyz.z);
  for (std::size_t i = 0; i < z.size(); ++i)
    if (!xyz.finite(i))
      z[i] = std::numeric_limits<float>::quiet_NaN();
  return z;
}

// Flying pixels: a pixel separated by a depth jump from both sides along a row, column
// or diagonal, with the sides at one or two pixels — the depth of a ToF pixel that saw
// both surfaces. The 2-pixel frame border is left as it is.
std::size_t
removeFlyingPixels(const EdgeParams& edges, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  const std::vector<float> z = validDepths(xyz);
  const std::ptrdiff_t axes[4] = {1, w, w + 1, w - 1};
  // Both steps exceed the jump threshold, which is never below depth_jump_min_m nor
  // depth_jump_ratio·z: a cheap first test.
  const float min_jump = std::max(edges.depth_jump_min_m, 1e-6f);
  std::vector<std::size_t> drop;
  for (int v = 2; v < h - 2; ++v)
    for (int u = 2; u < w - 2; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float zi = z[i];
      if (!(zi > 0.0f))
        continue;
      bool fly = false;
      for (int k = 0; k < 4 && !fly; ++k)
        for (std::ptrdiff_t r = 1; r <= 2 && !fly; ++r) {
          const float za = z[i - r * axes[k]], zb = z[i + r * axes[k]];
          const float lo = za < zb ? za : zb, hi = za < zb ? zb : za;
          // NaN on either side fails both comparisons.
          if (!(zi - lo > min_jump && hi - zi > min_jump))
            continue;
          fly = zi - lo > edges.jumpThreshold(lo) && hi - zi > edges.jumpThreshold(zi);
        }
      if (fly)
        drop.push_back(i);
    }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i : drop)
    xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
  return drop.size();
}

// 4-connected regions of valid pixels whose neighbour steps stay within the jump
// threshold; regions under max_px pixels are cleared.
std::size_t
removeSpeckles(const EdgeParams& edges, int max_px, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const std::vector<float> z = validDepths(xyz);
  // Joined to the right / below: no jump between the two (both valid).
  std::vector<std::uint8_t> join(n, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float zi = z[i];
      if (!(zi > 0.0f))
        continue;
      std::uint8_t j = 0;
      if (u + 1 < w &&
          std::fabs(z[i + 1] - zi) <= edges.jumpThreshold(std::min(zi, z[i + 1])))
        j |= 1;
      if (v + 1 < h &&
          std::fabs(z[i + w] - zi) <= edges.jumpThreshold(std::min(zi, z[i + w])))
        j |= 2;
      join[i] = j;
    }
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::size_t> stack, region;
  std::size_t removed = 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s] || !(z[s] > 0.0f))
      continue;
    seen[s] = 1;
    stack.assign(1, s);
    region.clear();
    std::size_t size = 0;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      if (++size < static_cast<std::size_t>(max_px))
        region.push_back(i);
      auto visit = [&](std::size_t j) {
        if (!seen[j]) {
          seen[j] = 1;
          stack.push_back(j);
        }
      };
      if (join[i] & 1)
        visit(i + 1);
      if (join[i] & 2)
        visit(i + w);
      const int u = static_cast<int>(i % w);
      if (u > 0 && (join[i - 1] & 1))
        visit(i - 1);
      if (i >= static_cast<std::size_t>(w) && (join[i - w] & 2))
        visit(i - w);
    }
    if (size >= static_cast<std::size_t>(max_px))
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
