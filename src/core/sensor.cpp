#include <edgegrasp/filters/detail/simd.h>
#include <edgegrasp/sensor.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

int
SensorModel::rampPx(double image_focal_px) const
{
  if (kind != Kind::ActiveStereo || !(correlation_px > 0) || !(focal_px > 0))
    return 0;
  const double f = image_focal_px > 0 ? image_focal_px : focal_px;
  return static_cast<int>(
      std::lround(std::min(50.0, 0.5 * correlation_px * f / focal_px)));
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

// out[u] = z[u] where x, y and z are finite, else NaN (OrganizedXYZ::finite): x·0 +
// y·0 + z·0 is 0 exactly when all three are finite. Branch-free, so it vectorizes.
EDGEGRASP_ROW_KERNEL void
depthOrNanRow(const float* __restrict x, const float* __restrict y,
              const float* __restrict z, float* __restrict out, int w)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int u = 0; u < w; ++u) {
    const float finite = x[u] * 0.0f + y[u] * 0.0f + z[u] * 0.0f;
    out[u] = finite == 0.0f ? z[u] : nan;
  }
}

// Depths with every invalid pixel as NaN (x or y not finite counts as invalid too).
std::vector<float>
validDepths(const OrganizedXYZ& xyz)
{
  std::vector<float> z(xyz.z.size());
  const std::size_t wz = static_cast<std::size_t>(xyz.width);
  for (int v = 0; v < xyz.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * wz;
    depthOrNanRow(xyz.x.data() + row, xyz.y.data() + row, xyz.z.data() + row,
                  z.data() + row, xyz.width);
  }
  return z;
}

// The flying-pixel test of row c's pixels 2 .. w − 3 (see removeFlyingPixels), rows
// m2, m1, p1, p2 two and one above and below it: out[u] 1 when the pixel has positive
// depth and, along a row, column or diagonal, its two neighbours at one or at two
// pixels lie one nearer and one farther than it by more than the jump threshold (of the
// nearer of the two for the step down, of the pixel for the step up) and than min_jump.
// Every pair is tested (the per-pixel loop stopped at the first that held: the same
// answer), one pair at a time across the row, without a branch, so that the loops
// vectorize along u; the same floats. t_up is scratch of w floats.
EDGEGRASP_ROW_KERNEL void
flyingRow(const float* __restrict m2, const float* __restrict m1,
          const float* __restrict c, const float* __restrict p1,
          const float* __restrict p2, std::uint8_t* __restrict out,
          float* __restrict t_up, int w, const EdgeParams p, float min_jump)
{
  for (int u = 2; u + 2 < w; ++u) {
    t_up[u] = p.jumpThreshold(c[u]);
    out[u] = 0;
  }
  // Pair k: a at row ra shifted by da, b at row rb shifted by db (indexed from the
  // row's start: u + da >= 0 for every u tested).
  const float* const ra[8] = {c, c, m1, m2, m1, m2, m1, m2};
  const float* const rb[8] = {c, c, p1, p2, p1, p2, p1, p2};
  constexpr int da[8] = {-1, -2, 0, 0, -1, -2, 1, 2};
  constexpr int db[8] = {1, 2, 0, 0, 1, 2, -1, -2};
  for (int k = 0; k < 8; ++k) {
    const float* __restrict a = ra[k];
    const float* __restrict b = rb[k];
    const int sa = da[k], sb = db[k];
    for (int u = 2; u + 2 < w; ++u) {
      const float zi = c[u], za = a[u + sa], zb = b[u + sb];
      const float lo = za < zb ? za : zb;
      const float hi = za < zb ? zb : za;
      // NaN on either side fails every comparison.
      out[u] |= static_cast<std::uint8_t>(
          static_cast<unsigned>(zi - lo > min_jump) &
          static_cast<unsigned>(hi - zi > min_jump) &
          static_cast<unsigned>(zi - lo > p.jumpThreshold(lo)) &
          static_cast<unsigned>(hi - zi > t_up[u]));
    }
  }
  for (int u = 2; u + 2 < w; ++u)
    out[u] = static_cast<std::uint8_t>(out[u] & static_cast<unsigned>(c[u] > 0.0f));
}

// Flying pixels: a pixel separated by a depth jump from both sides along a row, column
// or diagonal, with the sides at one or two pixels — the depth of a ToF pixel that saw
// both surfaces. The 2-pixel frame border is left as it is.
std::size_t
removeFlyingPixels(const EdgeParams& edges, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  if (w < 5 || h < 5)
    return 0;
  const std::vector<float> z = validDepths(xyz);
  const std::size_t wz = static_cast<std::size_t>(w);
  // Both steps exceed the jump threshold, which is never below depth_jump_min_m nor
  // depth_jump_ratio·z: a cheap first test.
  const float min_jump = std::max(edges.depth_jump_min_m, 1e-6f);
  std::vector<std::uint8_t> fly(wz, 0);
  std::vector<float> t_up(wz);
  std::vector<std::size_t> drop;
  for (int v = 2; v < h - 2; ++v) {
    const float* c = z.data() + static_cast<std::size_t>(v) * wz;
    flyingRow(c - 2 * wz, c - wz, c, c + wz, c + 2 * wz, fly.data(), t_up.data(), w,
              edges, min_jump);
    for (int u = 2; u < w - 2; ++u)
      if (fly[static_cast<std::size_t>(u)])
        drop.push_back(static_cast<std::size_t>(v) * wz + u);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i : drop)
    xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
  return drop.size();
}

// The ramp test of one line of n pixels (see removeRampPixels): c the pixels tested, a
// and b those k pixels before and after each, a2 and b2 those 2k before and after.
// out[u] |= 1 when a and b differ by more than twice the jump threshold of the nearer
// (a table's own slope and ripple over 2k pixels reach one threshold), c lies in the
// middle half of that step, and the steps a2 → a and b → b2 beside it are each under a
// quarter of it (on a slanted plane they are half of it). NaN fails every test.
// Branch-free, so it vectorizes.
EDGEGRASP_ROW_KERNEL void
rampRow(const float* __restrict a2, const float* __restrict a,
        const float* __restrict c, const float* __restrict b,
        const float* __restrict b2, std::uint8_t* __restrict out, int n,
        const EdgeParams p)
{
  // p.jumpThreshold(lo) with its noise floor switched by a factor, not a branch (the
  // same floats; with the branch this loop does not vectorize).
  const float floor_on = p.dd_noise_sigmas > 0.0f ? 1.0f : 0.0f;
  for (int u = 0; u < n; ++u) {
    const float za = a[u], zb = b[u], zi = c[u];
    const float lo = za < zb ? za : zb;
    const float hi = za < zb ? zb : za;
    const float j = hi - lo, q = 0.25f * j;
    const float oa = za - a2[u], ob = b2[u] - zb;
    const float r = p.depth_jump_ratio * lo;
    const float t_ratio = r < p.depth_jump_min_m ? p.depth_jump_min_m : r;
    const float t_floor =
        floor_on * (p.dd_noise_sigmas * 1.41421356f * p.noiseSigma(lo) +
                    p.noise_step_quad_m * lo * lo);
    const float t = t_ratio < t_floor ? t_floor : t_ratio;
    out[u] |= static_cast<std::uint8_t>(
        static_cast<unsigned>(j > 2.0f * t) & static_cast<unsigned>(zi - lo > q) &
        static_cast<unsigned>(hi - zi > q) & static_cast<unsigned>(oa < q) &
        static_cast<unsigned>(-oa < q) & static_cast<unsigned>(ob < q) &
        static_cast<unsigned>(-ob < q));
  }
}

// Stereo ramps: a depth jump that block matching (and the depth's registration to a
// colour camera) spread over several pixels. The pixels inside the ramp, between two
// flat-ish sides k pixels away along a row or a column, are removed, so that the jump
// test sees the jump across them (a shadow DD). k = 0: nothing.
std::size_t
removeRampPixels(const EdgeParams& edges, int k, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  if (k <= 0)
    return 0;
  // The tests read this copy, so pixels can go from xyz as each row is done.
  const std::vector<float> z = validDepths(xyz);
  const std::size_t wz = static_cast<std::size_t>(w);
  const std::size_t kw = static_cast<std::size_t>(k) * wz;
  std::vector<std::uint8_t> ramp(wz, 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t removed = 0;
  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * wz;
    const float* c = z.data() + row;
    std::fill(ramp.begin(), ramp.end(), std::uint8_t(0));
    if (w > 4 * k)
      rampRow(c, c + k, c + 2 * k, c + 3 * k, c + 4 * k, ramp.data() + 2 * k, w - 4 * k,
              edges);
    if (v >= 2 * k && v + 2 * k < h)
      rampRow(c - 2 * kw, c - kw, c, c + kw, c + 2 * kw, ramp.data(), w, edges);
    for (int u = 0; u < w; u += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, ramp.data() + u, static_cast<std::size_t>(std::min(8, w - u)));
      if (!word)
        continue;
      for (int q = u; q < std::min(w, u + 8); ++q)
        if (ramp[static_cast<std::size_t>(q)]) {
          const std::size_t i = row + static_cast<std::size_t>(q);
          xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
          ++removed;
        }
    }
  }
  return removed;
}

// One row's joins (see removeSpeckles): bit 0 when pixel u is joined to u + 1, bit 1
// when it is joined to the pixel below; z and below are the rows' depths (NaN where
// invalid; below null for the last row). Branch-free on plain values, so it
// vectorizes; the same floats as the per-pixel test (a select for std::min).
EDGEGRASP_ROW_KERNEL void
joinRow(const float* __restrict z, const float* __restrict below,
        std::uint8_t* __restrict join, int w, const EdgeParams p)
{
  for (int u = 0; u + 1 < w; ++u) {
    const float zi = z[u], zj = z[u + 1];
    const float t = p.jumpThreshold(zj < zi ? zj : zi); // std::min(zi, zj)
    join[u] = static_cast<std::uint8_t>((zi > 0.0f) & (std::fabs(zj - zi) <= t));
  }
  join[w - 1] = 0;
  if (!below)
    return;
  for (int u = 0; u < w; ++u) {
    const float zi = z[u], zj = below[u];
    const float t = p.jumpThreshold(zj < zi ? zj : zi);
    join[u] = static_cast<std::uint8_t>(
        join[u] | (((zi > 0.0f) & (std::fabs(zj - zi) <= t)) << 1));
  }
}

// starts[u] 1 where pixel u of a row is joined to the one above it (bit 1 of the row
// above's join) and u − 1 is not, or is but with another run above or here: the first
// pixel of each stretch whose two runs are the same. Every byte is 0 or 1, so a word of
// eight is zero exactly when none starts. Branch-free, so it vectorizes.
EDGEGRASP_ROW_KERNEL void
unionStarts(const std::uint8_t* __restrict join_up, const int* __restrict run_up,
            const int* __restrict run_cur, std::uint8_t* __restrict starts, int w)
{
  starts[0] = static_cast<std::uint8_t>((join_up[0] >> 1) & 1u);
  for (int u = 1; u < w; ++u) {
    const unsigned here = (join_up[u] >> 1) & 1u, before = (join_up[u - 1] >> 1) & 1u;
    const unsigned other = static_cast<unsigned>(run_up[u] != run_up[u - 1]) |
                           static_cast<unsigned>(run_cur[u] != run_cur[u - 1]);
    starts[u] = static_cast<std::uint8_t>(here & ((before ^ 1u) | other));
  }
}

// Disjoint sets of row runs, joined by size with path halving.
struct RunSets {
  std::vector<int> parent, size;
  std::vector<std::uint8_t> positive;

  int
  add(int length, bool pos)
  {
    parent.push_back(static_cast<int>(parent.size()));
    size.push_back(length);
    positive.push_back(pos ? 1 : 0);
    return parent.back();
  }
  int
  root(int a)
  {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void
  join(int a, int b)
  {
    a = root(a);
    b = root(b);
    if (a == b)
      return;
    if (size[a] < size[b])
      std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
    positive[a] |= positive[b];
  }
};

// The regions of the graph whose edges join 4-neighbours without a jump (a step within
// the jump threshold of the nearer, from a pixel of positive depth); a region holding a
// pixel of positive depth and under max_px pixels is cleared. The regions are unions of
// row runs (pixels joined along the row): one set per run, runs joined where a pixel is
// joined to the one below it. The same regions as a flood fill of the pixels, in any
// order, with a set operation per run instead of a stack operation per pixel.
std::size_t
removeSpeckles(const EdgeParams& edges, int max_px, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  if (w <= 0 || h <= 0)
    return 0;
  const std::size_t wz = static_cast<std::size_t>(w);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Two rows of depths (NaN where the pixel is invalid) and of run ids (−1 at NaN),
  // and the joins of the row above.
  std::vector<float> z_cur(wz), z_next(wz);
  std::vector<int> run_up(wz, -1), run_cur(wz, -1);
  std::vector<std::uint8_t> join_up(wz, 0), join_cur(wz, 0), starts(wz + 8, 0);
  struct Run {
    int v, u0, u1; // [u0, u1)
  };
  std::vector<Run> runs;
  RunSets sets;
  auto loadRow = [&](int v, std::vector<float>& out) {
    const std::size_t row = static_cast<std::size_t>(v) * wz;
    depthOrNanRow(xyz.x.data() + row, xyz.y.data() + row, xyz.z.data() + row,
                  out.data(), w);
  };
  loadRow(0, z_cur);
  for (int v = 0; v < h; ++v) {
    if (v + 1 < h)
      loadRow(v + 1, z_next);
    joinRow(z_cur.data(), v + 1 < h ? z_next.data() : nullptr, join_cur.data(), w,
            edges);
    // The row's runs: a pixel starts one unless it is joined from its left (NaN pixels
    // are in none: nothing joins them).
    for (int u = 0; u < w;) {
      const float zu = z_cur[static_cast<std::size_t>(u)];
      if (std::isnan(zu)) {
        run_cur[static_cast<std::size_t>(u)] = -1;
        ++u;
        continue;
      }
      int e = u;
      bool pos = false;
      while (true) {
        pos = pos || z_cur[static_cast<std::size_t>(e)] > 0.0f;
        if (!(join_cur[static_cast<std::size_t>(e)] & 1u))
          break;
        ++e;
      }
      const int id = sets.add(e + 1 - u, pos);
      runs.push_back({v, u, e + 1});
      for (int k = u; k <= e; ++k)
        run_cur[static_cast<std::size_t>(k)] = id;
      u = e + 1;
    }
    if (v > 0) {
      // One union for each stretch of pixels joined to the row above with the same two
      // runs (unionStarts marks where a stretch starts), eight pixels a word.
      unionStarts(join_up.data(), run_up.data(), run_cur.data(), starts.data(), w);
      for (int u = 0; u < w; u += 8) {
        std::uint64_t word;
        std::memcpy(&word, starts.data() + u, 8); // starts has 8 zero bytes past w
        if (!word)
          continue;
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
        for (; word; word &= word - 1) { // the lowest address is the lowest byte
          const std::size_t k = static_cast<std::size_t>(u) +
                                (static_cast<unsigned>(__builtin_ctzll(word)) >> 3);
          sets.join(run_up[k], run_cur[k]);
        }
#else
        for (int k = u; k < std::min(w, u + 8); ++k)
          if (starts[static_cast<std::size_t>(k)])
            sets.join(run_up[static_cast<std::size_t>(k)],
                      run_cur[static_cast<std::size_t>(k)]);
#endif
      }
    }
    std::swap(run_up, run_cur);
    std::swap(join_up, join_cur);
    std::swap(z_cur, z_next);
  }
  std::size_t removed = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const int root = sets.root(static_cast<int>(r));
    if (!sets.positive[static_cast<std::size_t>(root)] ||
        sets.size[static_cast<std::size_t>(root)] >= max_px)
      continue;
    const std::size_t row = static_cast<std::size_t>(runs[r].v) * wz;
    for (int u = runs[r].u0; u < runs[r].u1; ++u)
      xyz.x[row + u] = xyz.y[row + u] = xyz.z[row + u] = nan;
    removed += static_cast<std::size_t>(runs[r].u1 - runs[r].u0);
  }
  return removed;
}

} // namespace

PrefilterCounts
prefilterDepth(const SensorModel& sensor, const EdgeParams& edges, OrganizedXYZ& xyz,
               double image_focal_px)
{
  PrefilterCounts c;
  if (sensor.kind == SensorModel::Kind::TimeOfFlight)
    c.flying = removeFlyingPixels(edges, xyz);
  else if (sensor.kind == SensorModel::Kind::ActiveStereo) {
    const double area = double(xyz.width) * xyz.height / (640.0 * 480.0);
    const int max_px = std::max(4, static_cast<int>(std::lround(kMaxSpecklePx * area)));
    c.speckle = removeSpeckles(edges, max_px, xyz);
    c.ramp = removeRampPixels(edges, sensor.rampPx(image_focal_px), xyz);
  }
  return c;
}

} // namespace edgegrasp
