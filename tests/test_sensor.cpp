// Sensor noise models: the thresholds they give the edge labelling, the pre-filters for
// time-of-flight and stereo artefacts, profiles in YAML, and the renderer's
// per-sensor noise.
#include "test_util.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/sensor.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace edgegrasp;
using filters::EdgeParams;
using filters::OrganizedXYZ;

namespace {

// A fronto-parallel plane at depth z seen by a 525 px pinhole, with optional noise.
OrganizedXYZ
plane(int w, int h, float z, float sigma = 0.0f, unsigned seed = 1)
{
  OrganizedXYZ xyz;
  xyz.resize(w, h);
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float zz = z + sigma * g(rng);
      xyz.x[i] = (u - 0.5f * w) / 525.0f * zz;
      xyz.y[i] = (v - 0.5f * h) / 525.0f * zz;
      xyz.z[i] = zz;
    }
  return xyz;
}

void
setDepth(OrganizedXYZ& xyz, int u, int v, float z)
{
  const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
  xyz.x[i] = (u - 0.5f * xyz.width) / 525.0f * z;
  xyz.y[i] = (v - 0.5f * xyz.height) / 525.0f * z;
  xyz.z[i] = z;
}

std::size_t
countDd(const OrganizedXYZ& xyz, const EdgeParams& p)
{
  std::vector<std::uint32_t> labels;
  std::string error;
  EXPECT_TRUE(filters::labelEdges(xyz, p, labels, error)) << error;
  std::size_t n = 0;
  for (std::uint32_t l : labels)
    n += (l & filters::EDGE_DD) != 0;
  return n;
}

} // namespace

TEST(SensorModel, PresetsAreValidWithTheirDocumentedNoise)
{
  for (const char* name :
       {"kinect_v1", "kinect_one", "realsense_d415", "realsense_d435"}) {
    SensorModel s;
    ASSERT_TRUE(SensorModel::preset(name, s)) << name;
    EXPECT_EQ(s.validate(), "") << name;
    EXPECT_EQ(s.name, name);
  }
  EXPECT_NEAR(SensorModel::kinectV1().axialSigma(1.0), 0.0020, 1e-5);
  EXPECT_NEAR(SensorModel::kinectV1().depthStep(1.0), 0.00287, 1e-5);
  EXPECT_NEAR(SensorModel::kinectV1().axialSigma(2.0), 4 * 0.0020, 1e-5);
  EXPECT_NEAR(SensorModel::kinectOne().axialSigma(1.0), 0.0015, 1e-6);
  EXPECT_NEAR(SensorModel::realsenseD435().axialSigma(1.0), 0.00417, 1e-5);
  EXPECT_NEAR(SensorModel::realsenseD415().axialSigma(1.0), 0.00145, 1e-5);
  EXPECT_EQ(SensorModel().axialSigma(1.0), 0.0);
  SensorModel none;
  EXPECT_FALSE(SensorModel::preset("kinect_v3", none));
}

TEST(SensorModel, InvalidFieldsAreNamed)
{
  SensorModel s = SensorModel::realsenseD435();
  s.baseline_m = 0;
  EXPECT_NE(s.validate().find("baseline_m"), std::string::npos);
  s = SensorModel::kinectOne();
  s.tof_sigma_m = s.tof_sigma_quad_m = 0;
  EXPECT_NE(s.validate().find("tof_sigma_m"), std::string::npos);
  s = SensorModel::kinectV1();
  s.max_range_m = 0.2;
  EXPECT_NE(s.validate().find("max_range_m"), std::string::npos);
  PlannerParams p;
  p.sensor = s;
  EXPECT_NE(p.validate().find("max_range_m"), std::string::npos);
}

TEST(ApplySensor, UnspecifiedKeepsTheParametersAndNamedSensorsSetTheirNoise)
{
  const EdgeParams base;
  const EdgeParams same = applySensor(SensorModel{}, base);
  EXPECT_EQ(same.noise_sigma_quad_m, base.noise_sigma_quad_m);
  EXPECT_EQ(same.dd_noise_sigmas, 0.0f);
  EXPECT_EQ(same.max_depth_m, base.max_depth_m);
  for (float z : {0.5f, 1.0f, 3.0f, 7.0f})
    EXPECT_EQ(same.jumpThreshold(z), std::max(0.02f * z, 0.01f));

  // Kinect v1: the default crease noise (2 mm at 1 m), and a DD floor that only
  // matters beyond about 1.7 m, where the relative threshold is below the noise.
  const EdgeParams k1 = applySensor(SensorModel::kinectV1(), base);
  EXPECT_NEAR(k1.noise_sigma_quad_m, base.noise_sigma_quad_m, 1e-7);
  EXPECT_EQ(k1.dd_noise_sigmas, kDdNoiseSigmas);
  EXPECT_FLOAT_EQ(k1.jumpThreshold(1.0f), 0.02f);
  EXPECT_GT(k1.jumpThreshold(3.0f), 0.02f * 3.0f * 1.5f);
  EXPECT_FLOAT_EQ(k1.max_depth_m, 4.5f);
  EXPECT_FLOAT_EQ(k1.min_depth_m, base.min_depth_m);

  // The crease baseline: a Kinect v1 seen at 525 px keeps the default 5 px; a D435
  // aligned to a 613 px colour camera needs 13 px before its noise bends chords less
  // than the continuation angle; the ToF sensor's low noise keeps 5.
  EXPECT_EQ(applySensor(SensorModel::kinectV1(), base, 525.0).crease_step_px, 5);
  EXPECT_EQ(applySensor(SensorModel::realsenseD435(), base, 612.9).crease_step_px, 13);
  EXPECT_EQ(applySensor(SensorModel::kinectOne(), base, 365.5).crease_step_px, 5);
  EXPECT_EQ(applySensor(SensorModel{}, base, 612.9).crease_step_px,
            base.crease_step_px);

  // RealSense D435: twice the Kinect's noise; the floor takes over at about 1 m.
  const EdgeParams d435 = applySensor(SensorModel::realsenseD435(), base);
  EXPECT_NEAR(d435.noiseSigma(1.0f), 0.00417f, 1e-5f);
  EXPECT_GT(d435.jumpThreshold(2.5f), 0.10f); // 5 cm by the relative test
  EXPECT_FLOAT_EQ(d435.max_depth_m, 3.0f);

  // Time of flight: a constant term.
  const EdgeParams tof = applySensor(SensorModel::kinectOne(), base);
  EXPECT_NEAR(tof.noiseSigma(0.0f), 0.0012f, 1e-7f);
  EXPECT_NEAR(tof.noiseSigma(1.0f), 0.0015f, 1e-7f);
  EXPECT_EQ(tof.validate(), "");
}

TEST(ApplySensor, StereoNoiseAtRangeGivesNoDdWithTheModelAndManyWithout)
{
  // A plane at 2.5 m with a D435's noise there (26 mm): the relative 5 cm threshold
  // takes noise for jumps, the model's floor does not.
  const SensorModel d435 = SensorModel::realsenseD435();
  const OrganizedXYZ xyz =
      plane(160, 120, 2.5f, static_cast<float>(d435.axialSigma(2.5)), 7);
  EdgeParams base;
  base.noise_sigma_quad_m = 0.0f; // count the DD test alone
  EdgeParams modelled = applySensor(d435, base);
  modelled.crease_noise_sigmas = 0.0f;
  const std::size_t without = countDd(xyz, base);
  const std::size_t with = countDd(xyz, modelled);
  EXPECT_GT(without, 1000u);
  EXPECT_LT(with * 20, without) << with << " vs " << without;
}

TEST(Prefilter, FlyingPixelsBetweenTwoSurfacesAreRemoved)
{
  // Left half at 1.0 m, right half at 1.5 m, and a column of pixels at 1.25 m between:
  // what a time-of-flight pixel straddling the jump returns.
  OrganizedXYZ xyz = plane(40, 30, 1.0f);
  for (int v = 0; v < 30; ++v)
    for (int u = 21; u < 40; ++u)
      setDepth(xyz, u, v, 1.5f);
  for (int v = 0; v < 30; ++v)
    setDepth(xyz, 20, v, v % 2 ? 1.25f : 1.1f);
  const SensorModel tof = SensorModel::kinectOne();
  const EdgeParams e = applySensor(tof, EdgeParams{});
  OrganizedXYZ f = xyz;
  const PrefilterCounts c = prefilterDepth(tof, e, f);
  EXPECT_EQ(c.flying, 26u); // all but the 2-pixel frame border
  EXPECT_EQ(c.speckle, 0u);
  for (int v = 2; v < 28; ++v) {
    EXPECT_FALSE(f.finite(static_cast<std::size_t>(v) * 40 + 20)) << v;
    EXPECT_TRUE(f.finite(static_cast<std::size_t>(v) * 40 + 19)) << v;
    EXPECT_TRUE(f.finite(static_cast<std::size_t>(v) * 40 + 21)) << v;
  }
  // Stereo and structured light leave the column alone.
  OrganizedXYZ g = xyz;
  EXPECT_EQ(prefilterDepth(SensorModel::kinectV1(), e, g).flying, 0u);
  EXPECT_EQ(g.z, xyz.z);
}

TEST(Prefilter, NoisyPlaneAndSlantedPlaneLoseNoPixel)
{
  const SensorModel tof = SensorModel::kinectOne();
  const EdgeParams e = applySensor(tof, EdgeParams{});
  OrganizedXYZ f = plane(80, 60, 1.2f, static_cast<float>(tof.axialSigma(1.2)), 3);
  EXPECT_EQ(prefilterDepth(tof, e, f).flying, 0u);
  OrganizedXYZ slant = plane(80, 60, 1.0f);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u)
      setDepth(slant, u, v, 0.8f + 0.005f * u);
  const SensorModel d435 = SensorModel::realsenseD435();
  const EdgeParams es = applySensor(d435, EdgeParams{});
  OrganizedXYZ s2 = slant;
  EXPECT_EQ(prefilterDepth(tof, e, slant).flying, 0u);
  const PrefilterCounts c = prefilterDepth(d435, es, s2, 525.0);
  EXPECT_EQ(c.speckle, 0u);
  EXPECT_EQ(c.ramp, 0u);
  // Nor a stereo frame's noisy plane, a roof (convex crease) or a floor meeting a
  // steep wall (concave crease): no step there is a spread-out jump.
  OrganizedXYZ n = plane(80, 60, 1.2f, static_cast<float>(d435.axialSigma(1.2)), 4);
  OrganizedXYZ roof = plane(80, 60, 1.0f), wall = plane(80, 60, 1.0f);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      setDepth(roof, u, v, 0.8f + 0.005f * static_cast<float>(std::abs(u - 40)));
      setDepth(wall, u, v, 0.8f + 0.005f * static_cast<float>(std::max(0, u - 40)));
    }
  for (OrganizedXYZ* f : {&n, &roof, &wall})
    EXPECT_EQ(prefilterDepth(d435, es, *f, 525.0).ramp, 0u);
}

TEST(Prefilter, StereoRampsBecomeDepthJumps)
{
  // A box face 10 cm in front of a plane at 1 m whose right and lower sides the block
  // matcher spread over 5 px (the D435's half window at 525 px: 3.5·525/384): the
  // depth climbs 1/6 of the jump a pixel, under the jump threshold, so no DD there.
  const int w = 200, h = 120;
  OrganizedXYZ xyz = plane(w, h, 1.0f);
  for (int v = 30; v < 90; ++v)
    for (int u = 60; u < 120; ++u)
      setDepth(xyz, u, v, 0.9f);
  for (int d = 1; d <= 5; ++d) {
    const float z = 0.9f + 0.1f * static_cast<float>(d) / 6.0f;
    for (int v = 30; v < 90; ++v)
      setDepth(xyz, 119 + d, v, z);
    for (int u = 60; u < 120; ++u)
      setDepth(xyz, u, 89 + d, z);
  }
  const SensorModel d435 = SensorModel::realsenseD435();
  ASSERT_EQ(d435.rampPx(525.0), 5);
  const EdgeParams e = applySensor(d435, EdgeParams{}, 525.0);
  auto labels = [&](const OrganizedXYZ& f) {
    std::vector<std::uint32_t> l;
    std::string error;
    EXPECT_TRUE(filters::labelEdges(f, e, l, error)) << error;
    return l;
  };
  const auto at = [w](int u, int v) {
    return static_cast<std::size_t>(v) * w + u;
  };
  const std::vector<std::uint32_t> before = labels(xyz);
  for (int v = 40; v < 80; ++v)
    for (int u = 118; u <= 126; ++u)
      EXPECT_FALSE(before[at(u, v)] & filters::EDGE_DD) << u << ", " << v;
  OrganizedXYZ f = xyz;
  const PrefilterCounts c = prefilterDepth(d435, e, f, 525.0);
  // The ramps' middle half (pixels 2, 3, 4 of 5) goes, on both sides, and nothing
  // away from them.
  EXPECT_GE(c.ramp, 2u * 3u * 60u);
  EXPECT_LE(c.ramp, 2u * 3u * 60u + 20u);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool right = v >= 30 && v < 90 && u >= 121 && u <= 123;
      const bool below = u >= 60 && u < 120 && v >= 91 && v <= 93;
      const bool corner = u >= 115 && u <= 128 && v >= 85 && v <= 98;
      if (!corner)
        EXPECT_EQ(f.finite(at(u, v)), !right && !below) << u << ", " << v;
    }
  // The jump test now sees the jump across the gap: a shadowed DD on the ramp's first
  // pixel.
  const std::vector<std::uint32_t> after = labels(f);
  for (int v = 40; v < 80; ++v) {
    EXPECT_TRUE(after[at(120, v)] & filters::EDGE_DD) << v;
    EXPECT_TRUE(after[at(120, v)] & filters::EDGE_SHADOW) << v;
  }
  for (int u = 70; u < 110; ++u)
    EXPECT_TRUE(after[at(u, 90)] & filters::EDGE_DD) << u;
  // Other sensor kinds, and a stereo model without a matching window, keep the ramp.
  SensorModel no_window = d435;
  no_window.correlation_px = 0.0;
  for (const SensorModel& m :
       {SensorModel::kinectV1(), SensorModel::kinectOne(), no_window}) {
    OrganizedXYZ g = xyz;
    EXPECT_EQ(prefilterDepth(m, applySensor(m, EdgeParams{}, 525.0), g, 525.0).ramp, 0u)
        << m.name;
  }
}

TEST(Prefilter, StereoSpecklesGoAndObjectsStay)
{
  // A 3x3 island 10 cm in front of a plane at 1 m is a speckle; a 20x20 one is an
  // object (and so is anything joined to the plane without a jump).
  OrganizedXYZ xyz = plane(640, 480, 1.0f);
  for (int v = 10; v < 13; ++v)
    for (int u = 10; u < 13; ++u)
      setDepth(xyz, u, v, 0.9f);
  for (int v = 50; v < 70; ++v)
    for (int u = 80; u < 100; ++u)
      setDepth(xyz, u, v, 0.9f);
  const SensorModel d435 = SensorModel::realsenseD435();
  const EdgeParams e = applySensor(d435, EdgeParams{});
  const PrefilterCounts c = prefilterDepth(d435, e, xyz);
  EXPECT_EQ(c.speckle, 9u);
  EXPECT_FALSE(xyz.finite(11 * 640 + 11));
  EXPECT_TRUE(xyz.finite(60 * 640 + 90));
  EXPECT_TRUE(xyz.finite(100 * 640 + 100));
}

namespace {

// The speckle filter by its definition: a flood fill of every pixel of positive depth
// over the 4-neighbour joins (a step within the jump threshold of the nearer, from a
// pixel of positive depth), each region of fewer than max_px pixels cleared.
std::size_t
specklesByFloodFill(const EdgeParams& e, int max_px, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  const std::size_t n = xyz.size();
  std::vector<float> z(xyz.z);
  for (std::size_t i = 0; i < n; ++i)
    if (!xyz.finite(i))
      z[i] = std::numeric_limits<float>::quiet_NaN();
  auto joined = [&](std::size_t i, std::size_t j) {
    return z[i] > 0.0f &&
           std::fabs(z[j] - z[i]) <= e.jumpThreshold(std::min(z[i], z[j]));
  };
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> drop;
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s] || !(z[s] > 0.0f))
      continue;
    std::vector<std::size_t> region{s};
    seen[s] = 1;
    for (std::size_t k = 0; k < region.size(); ++k) {
      const std::size_t i = region[k];
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      const std::size_t wz = static_cast<std::size_t>(w);
      const bool links[4] = {u + 1 < w && joined(i, i + 1),
                             v + 1 < h && joined(i, i + wz), u > 0 && joined(i - 1, i),
                             v > 0 && joined(i - wz, i)};
      const std::size_t to[4] = {i + 1, i + wz, i - 1, i - wz};
      for (int d = 0; d < 4; ++d)
        if (links[d] && !seen[to[d]]) {
          seen[to[d]] = 1;
          region.push_back(to[d]);
        }
    }
    if (static_cast<int>(region.size()) < max_px)
      drop.insert(drop.end(), region.begin(), region.end());
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const std::size_t i : drop)
    xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
  return drop.size();
}

// The flying-pixel filter by its definition, pixel by pixel: positive depth, and along
// a row, column or diagonal, at one or at two pixels, one side nearer by more than the
// jump threshold of the nearer and the other farther by more than the pixel's (and both
// by more than the threshold's floor); the 2-pixel border left alone.
std::size_t
flyingByDefinition(const EdgeParams& e, OrganizedXYZ& xyz)
{
  const int w = xyz.width, h = xyz.height;
  std::vector<float> z(xyz.z);
  for (std::size_t i = 0; i < z.size(); ++i)
    if (!xyz.finite(i))
      z[i] = std::numeric_limits<float>::quiet_NaN();
  const std::ptrdiff_t axes[4] = {1, w, w + 1, w - 1};
  const float floor = std::max(e.depth_jump_min_m, 1e-6f);
  std::vector<std::size_t> drop;
  for (int v = 2; v < h - 2; ++v)
    for (int u = 2; u < w - 2; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!(z[i] > 0.0f))
        continue;
      bool fly = false;
      for (int k = 0; k < 4; ++k)
        for (std::ptrdiff_t r = 1; r <= 2; ++r) {
          const float a = z[i - r * axes[k]], b = z[i + r * axes[k]];
          const float lo = a < b ? a : b, hi = a < b ? b : a;
          fly = fly ||
                (z[i] - lo > floor && hi - z[i] > floor &&
                 z[i] - lo > e.jumpThreshold(lo) && hi - z[i] > e.jumpThreshold(z[i]));
        }
      if (fly)
        drop.push_back(i);
    }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const std::size_t i : drop)
    xyz.x[i] = xyz.y[i] = xyz.z[i] = nan;
  return drop.size();
}

} // namespace

// The flying-pixel filter against its definition on random frames: surfaces at several
// depths whose borders hold pixels between them, missing, zero and negative depth, a
// non-finite y, frames from 4 x 4 to 640 x 480.
TEST(Prefilter, FlyingPixelsAreThePixelByPixelTest)
{
  const SensorModel tof = SensorModel::kinectOne();
  const EdgeParams e = applySensor(tof, EdgeParams{});
  std::mt19937 rng(43);
  std::size_t removed = 0;
  for (const auto& [w, h] :
       {std::pair{640, 480}, {97, 33}, {5, 5}, {4, 4}, {6, 40}, {40, 6}}) {
    for (const int block : {2, 3, 7}) {
      OrganizedXYZ xyz = plane(w, h, 1.0f, 0.0005f, static_cast<unsigned>(rng()));
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * w + u;
          // Blocks at 0.8, 1.0 or 1.2 m.
          const unsigned level =
              static_cast<unsigned>((u / block) * 7 + (v / block) * 3) % 3;
          float z = 0.8f + 0.2f * static_cast<float>(level);
          // A pixel in three off its block's depth by up to ±10 cm, so that steps fall
          // on either side of the thresholds.
          if (rng() % 3 == 0)
            z += 0.1f * (static_cast<float>(rng() % 2001) / 1000.0f - 1.0f);
          const unsigned r = rng() % 200;
          xyz.z[i] = r < 6   ? std::numeric_limits<float>::quiet_NaN()
                     : r < 8 ? 0.0f
                     : r < 9 ? -0.3f
                             : z;
          if (r == 9)
            xyz.y[i] = std::numeric_limits<float>::infinity();
        }
      OrganizedXYZ want = xyz;
      const std::size_t n_want = flyingByDefinition(e, want);
      const PrefilterCounts c = prefilterDepth(tof, e, xyz);
      const std::string what = std::to_string(w) + " x " + std::to_string(h) +
                               ", blocks of " + std::to_string(block);
      EXPECT_EQ(c.flying, n_want) << what;
      bool same = true;
      for (std::size_t i = 0; i < xyz.size() && same; ++i)
        same = xyz.finite(i) == want.finite(i);
      EXPECT_TRUE(same) << what;
      removed += n_want;
    }
  }
  EXPECT_GT(removed, 10000u);
}

// The speckle filter against its definition on random frames: blocks of depth with and
// without jumps between them, single-pixel islands, missing, zero and negative depth, a
// non-finite x, frames from 1 px wide to 640 x 480 (so speckle sizes from 4 to 60 px).
TEST(Prefilter, StereoSpecklesAreTheFloodFillsSmallRegions)
{
  SensorModel d435 = SensorModel::realsenseD435();
  d435.correlation_px = 0.0; // no ramp filter: the speckles alone
  const EdgeParams e = applySensor(d435, EdgeParams{});
  std::mt19937 rng(41);
  std::size_t removed = 0, kept = 0;
  for (const auto& [w, h] : {std::pair{640, 480},
                             {320, 240},
                             {97, 33},
                             {64, 48},
                             {1, 50},
                             {50, 1},
                             {3, 3}}) {
    for (const int block : {1, 2, 3, 5, 9}) {
      OrganizedXYZ xyz = plane(w, h, 1.0f, 0.0005f, static_cast<unsigned>(rng()));
      std::vector<float> level(static_cast<std::size_t>(w / block + 1) *
                               static_cast<std::size_t>(h / block + 1));
      // One block in eight barely above zero: its zero-depth pixels are joined from
      // their positive neighbours (they count in the region and go with it).
      for (float& l : level)
        l = rng() % 8 == 0 ? 0.002f : 0.7f + 0.03f * static_cast<float>(rng() % 8);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * w + u;
          const float z = level[static_cast<std::size_t>(v / block) * (w / block + 1) +
                                static_cast<std::size_t>(u / block)] +
                          0.0005f * static_cast<float>(rng() % 5);
          const unsigned r = rng() % 200;
          xyz.z[i] = r < 8    ? std::numeric_limits<float>::quiet_NaN()
                     : r < 10 ? 0.0f
                     : r < 11 ? -0.2f
                              : z;
          if (r == 11)
            xyz.x[i] = std::numeric_limits<float>::quiet_NaN();
        }
      const double area = double(w) * h / (640.0 * 480.0);
      const int max_px =
          std::max(4, static_cast<int>(std::lround(kMaxSpecklePx * area)));
      OrganizedXYZ want = xyz;
      const std::size_t n_want = specklesByFloodFill(e, max_px, want);
      const PrefilterCounts c = prefilterDepth(d435, e, xyz);
      const std::string what = std::to_string(w) + " x " + std::to_string(h) +
                               ", blocks of " + std::to_string(block);
      EXPECT_EQ(c.speckle, n_want) << what;
      bool same = true;
      for (std::size_t i = 0; i < xyz.size() && same; ++i)
        same = xyz.finite(i) == want.finite(i) &&
               (!want.finite(i) || xyz.z[i] == want.z[i]);
      EXPECT_TRUE(same) << what;
      removed += n_want;
      kept += xyz.size() - n_want;
    }
  }
  EXPECT_GT(removed, 10000u);
  EXPECT_GT(kept, 100000u);
}

// The ramp filter against its definition, pixel by pixel, on random frames of blocks
// with ramps between them, missing depth, and frames narrower or lower than the test
// reaches (4k + 1 pixels), for several k (image focal lengths).
TEST(Prefilter, StereoRampsAreThePixelByPixelTest)
{
  const SensorModel d435 = SensorModel::realsenseD435();
  std::mt19937 rng(43);
  std::size_t removed = 0;
  for (const double focal : {150.0, 384.0, 613.0}) {
    const int k = d435.rampPx(focal);
    const EdgeParams e = applySensor(d435, EdgeParams{}, focal);
    for (const auto& [w, h] :
         {std::pair{160, 120}, {4 * k + 1, 30}, {4 * k, 4 * k}, {9, 1}}) {
      OrganizedXYZ xyz = plane(w, h, 1.0f);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const int bu = u / 12, bv = v / 10;
          const float base = 0.7f + 0.1f * static_cast<float>((bu * 7 + bv * 3) % 4);
          const float ramp = 0.02f * static_cast<float>(u % 12 + v % 10);
          setDepth(xyz, u, v, base + (rng() % 3 == 0 ? ramp : 0.0f));
          if (rng() % 50 == 0)
            xyz.z[static_cast<std::size_t>(v) * w + u] =
                std::numeric_limits<float>::quiet_NaN();
        }
      // The speckle pass runs first; the ramp test sees what it kept.
      SensorModel speckles_only = d435;
      speckles_only.correlation_px = 0.0;
      OrganizedXYZ g = xyz;
      prefilterDepth(speckles_only, e, g, focal);
      const std::vector<float> z = g.z;
      auto depth = [&](int u, int v) {
        return u < 0 || v < 0 || u >= w || v >= h
                   ? std::numeric_limits<float>::quiet_NaN()
                   : z[static_cast<std::size_t>(v) * w + u];
      };
      auto ramp = [&](int u, int v, int du, int dv) {
        const float a2 = depth(u - 2 * k * du, v - 2 * k * dv),
                    a = depth(u - k * du, v - k * dv);
        const float b = depth(u + k * du, v + k * dv),
                    b2 = depth(u + 2 * k * du, v + 2 * k * dv);
        const float c = depth(u, v), lo = std::min(a, b), hi = std::max(a, b),
                    j = hi - lo;
        if (!std::isfinite(a2) || !std::isfinite(a) || !std::isfinite(b) ||
            !std::isfinite(b2) || !std::isfinite(c))
          return false;
        return j > 2.0f * e.jumpThreshold(lo) && c - lo > 0.25f * j &&
               hi - c > 0.25f * j && std::fabs(a - a2) < 0.25f * j &&
               std::fabs(b2 - b) < 0.25f * j;
      };
      OrganizedXYZ f = xyz;
      const PrefilterCounts c = prefilterDepth(d435, e, f, focal);
      std::size_t want = 0;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const bool gone = ramp(u, v, 1, 0) || ramp(u, v, 0, 1);
          const std::size_t i = static_cast<std::size_t>(v) * w + u;
          want += gone;
          if (g.finite(i) && f.finite(i) == gone)
            ADD_FAILURE() << "k " << k << ", " << w << " x " << h << ", pixel " << u
                          << ", " << v << (gone ? " kept" : " removed");
        }
      EXPECT_EQ(c.ramp, want);
      removed += c.ramp;
    }
  }
  EXPECT_GT(removed, 150u);
}

TEST(SensorProfiles, SensorBlocksParseStrictly)
{
  const CameraIntrinsics k = io::parseCameraProfile(
      "cam.yaml", "name: c\npreset: kinect_one\nsensor: {preset: kinect_one}\n");
  EXPECT_EQ(k.sensor.kind, SensorModel::Kind::TimeOfFlight);
  EXPECT_EQ(k.width, 512);

  const CameraIntrinsics s = io::parseCameraProfile(
      "cam.yaml", "name: c\npreset: kinect_v1\nsensor: {kind: active_stereo, "
                  "baseline_m: 0.05, focal_px: 400, disparity_sigma_px: 0.1, "
                  "min_range_m: 0.2, max_range_m: 2.5}\n");
  EXPECT_EQ(s.sensor.kind, SensorModel::Kind::ActiveStereo);
  EXPECT_NEAR(s.sensor.axialSigma(1.0), 0.1 / (400 * 0.05), 1e-12);
  EXPECT_DOUBLE_EQ(s.sensor.max_range_m, 2.5);

  const std::pair<const char*, const char*> bad[] = {
      {"sensor: {preset: kinect_v3}", "kinect_v3"},
      {"sensor: {preset: kinect_v1, max_range_m: 3}", "conflict"},
      {"sensor: {kind: sonar, min_range_m: 0, max_range_m: 1}", "sonar"},
      {"sensor: {kind: time_of_flight, tof_sigma_m: 0.001, baseline_m: 0.05, "
       "min_range_m: 0.5, max_range_m: 4}",
       "baseline_m"},
      {"sensor: {kind: active_stereo, baseline_m: 0.05, focal_px: 400, "
       "disparity_sigma_px: 0.1, min_range_m: 2, max_range_m: 1}",
       "max_range_m"},
      {"sensor: {kind: active_stereo, focal_px: 400, disparity_sigma_px: 0.1, "
       "min_range_m: 0, max_range_m: 3}",
       "baseline_m"},
      {"sensor: 3", "sensor"}};
  for (const auto& b : bad) {
    try {
      io::parseCameraProfile("cam.yaml", std::string("name: c\npreset: kinect_v1\n") +
                                             b.first + "\n");
      ADD_FAILURE() << "accepted " << b.first;
    } catch (const io::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("cam.yaml"), std::string::npos) << m;
      EXPECT_NE(m.find(b.second), std::string::npos) << b.first << " -> " << m;
    }
  }
}

TEST(SensorProfiles, ShippedProfilesNameTheirSensors)
{
  const std::string dir = test::sourceDir() + "/samples/cameras/";
  const std::pair<const char*, SensorModel::Kind> want[] = {
      {"kinect_v1.yaml", SensorModel::Kind::StructuredLight},
      {"kinect_one.yaml", SensorModel::Kind::TimeOfFlight},
      {"realsense_d435_640x480.yaml", SensorModel::Kind::ActiveStereo},
      {"realsense_d415_1280x720.yaml", SensorModel::Kind::ActiveStereo},
      {"tum_rgbd_default.yaml", SensorModel::Kind::StructuredLight}};
  for (const auto& w : want)
    EXPECT_EQ(io::loadCameraProfile(dir + w.first).sensor.kind, w.second) << w.first;
}

namespace {

synth::Scene
boxScene(const SensorModel& sensor)
{
  synth::Scene s;
  s.camera_position = Eigen::Vector3d(0.0, -0.5, 0.6);
  s.look_at = Eigen::Vector3d(0.0, 0.0, 0.03);
  synth::Primitive box;
  box.center = Eigen::Vector3d(0.0, 0.0, 0.04);
  box.size = Eigen::Vector3d(0.06, 0.06, 0.08);
  s.objects.push_back(box);
  s.camera.sensor = sensor;
  s.noise.enabled = true;
  s.noise.seed = 5;
  return s;
}

// Pixels whose depth lies more than 1 cm from the exact render: between surfaces.
std::size_t
offSurface(const synth::Rendering& noisy, const synth::Rendering& exact)
{
  std::size_t n = 0;
  for (std::size_t i = 0; i < noisy.xyz.z.size(); ++i)
    if (noisy.xyz.finite(i) && exact.xyz.finite(i) &&
        std::fabs(noisy.xyz.z[i] - exact.xyz.z[i]) > 0.01f)
      ++n;
  return n;
}

} // namespace

TEST(SensorRendering, EachSensorRendersItsOwnArtefacts)
{
  synth::Scene clean = boxScene(SensorModel{});
  clean.noise.enabled = false;
  synth::Rendering exact, tof, stereo, sl;
  std::string error;
  ASSERT_TRUE(synth::render(clean, exact, error)) << error;
  ASSERT_TRUE(synth::render(boxScene(SensorModel::kinectOne()), tof, error)) << error;
  ASSERT_TRUE(synth::render(boxScene(SensorModel::realsenseD435()), stereo, error))
      << error;
  ASSERT_TRUE(synth::render(boxScene(SensorModel::kinectV1()), sl, error)) << error;
  // Time of flight: flying pixels along the silhouette, no shadow (no second
  // viewpoint).
  EXPECT_GT(offSurface(tof, exact), 30u);
  std::size_t valid_exact = 0, valid_tof = 0, valid_stereo = 0;
  for (std::size_t i = 0; i < exact.xyz.z.size(); ++i) {
    valid_exact += exact.xyz.finite(i);
    valid_tof += tof.xyz.finite(i);
    valid_stereo += stereo.xyz.finite(i);
  }
  // Only the random dropout (0.1 %) and grazing faces go missing.
  EXPECT_GT(valid_tof, valid_exact * 98 / 100);
  // Stereo: holes beside jumps and the second imager's occlusion.
  EXPECT_LT(valid_stereo + 200, valid_tof);
  // The planner's pre-filter takes the flying pixels back out.
  const EdgeParams e = applySensor(SensorModel::kinectOne(), EdgeParams{});
  OrganizedXYZ f = tof.xyz;
  const PrefilterCounts c = prefilterDepth(SensorModel::kinectOne(), e, f);
  EXPECT_GT(c.flying, offSurface(tof, exact) / 2);
  synth::Rendering filtered = tof;
  filtered.xyz = f;
  EXPECT_LT(offSurface(filtered, exact) * 3, offSurface(tof, exact));
  // Stereo: the jumps spread into ramps on the far side, and the structured light's
  // depth stays on its surfaces; the stereo pre-filter takes the ramps' middle out.
  const synth::Scene st = boxScene(SensorModel::realsenseD435());
  const int r = st.camera.sensor.rampPx(st.camera.fx);
  EXPECT_GE(r, 3);
  EXPECT_GT(offSurface(stereo, exact), 100u);
  EXPECT_LT(offSurface(sl, exact) * 10, offSurface(stereo, exact));
  const EdgeParams es = applySensor(st.camera.sensor, EdgeParams{}, st.camera.fx);
  OrganizedXYZ fs = stereo.xyz;
  const PrefilterCounts cs = prefilterDepth(st.camera.sensor, es, fs, st.camera.fx);
  synth::Rendering stereo_filtered = stereo;
  stereo_filtered.xyz = fs;
  EXPECT_GT(cs.ramp, 100u);
  EXPECT_LT(offSurface(stereo_filtered, exact) * 4, offSurface(stereo, exact) * 3);
}

TEST(SensorRendering, TriangulationNoiseIsCorrelatedOverTheMatchingWindow)
{
  // A plane facing the camera, noise only: neighbouring pixels' errors agree for a
  // block-matching sensor, not for time of flight.
  auto neighbourCorrelation = [](const SensorModel& sensor) {
    synth::Scene s;
    s.camera_position = Eigen::Vector3d(0.0, 0.0, 1.0);
    s.look_at = Eigen::Vector3d(0.0, 0.05, 0.0);
    s.camera.sensor = sensor;
    s.noise.enabled = true;
    s.noise.dropout_probability = 0.0;
    synth::Scene clean = s;
    clean.noise.enabled = false;
    synth::Rendering a, b;
    std::string error;
    EXPECT_TRUE(synth::render(s, a, error)) << error;
    EXPECT_TRUE(synth::render(clean, b, error)) << error;
    double sxy = 0, sxx = 0;
    for (int v = 100; v < 380; ++v)
      for (int u = 100; u < 540; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
        const double e0 = a.xyz.z[i] - b.xyz.z[i], e1 = a.xyz.z[i + 1] - b.xyz.z[i + 1];
        sxy += e0 * e1;
        sxx += e0 * e0;
      }
    return sxy / sxx;
  };
  SensorModel d435 = SensorModel::realsenseD435();
  d435.disparity_step_px = 0.0;
  EXPECT_GT(neighbourCorrelation(d435), 0.7);
  EXPECT_LT(std::fabs(neighbourCorrelation(SensorModel::kinectOne())), 0.1);
}

TEST(SensorRendering, UnspecifiedSensorKeepsTheKinectModelAndNamedOnesAreSeeded)
{
  // The unspecified sensor is the renderer's original Kinect model: the structured
  // light preset is close to it but not the same numbers.
  synth::Rendering a, b, c;
  std::string error;
  ASSERT_TRUE(synth::render(boxScene(SensorModel{}), a, error));
  ASSERT_TRUE(synth::render(boxScene(SensorModel::realsenseD435()), b, error));
  ASSERT_TRUE(synth::render(boxScene(SensorModel::realsenseD435()), c, error));
  EXPECT_NE(a.xyz.z, b.xyz.z);
  EXPECT_EQ(b.xyz.z.size(), c.xyz.z.size());
  for (std::size_t i = 0; i < b.xyz.z.size(); ++i)
    ASSERT_TRUE(b.xyz.z[i] == c.xyz.z[i] ||
                (std::isnan(b.xyz.z[i]) && std::isnan(c.xyz.z[i])))
        << i;
}

TEST(SensorPlanner, TheCameraSensorWinsAndTheStatsCountThePrefilter)
{
  synth::Rendering tof;
  std::string error;
  ASSERT_TRUE(synth::render(boxScene(SensorModel::kinectOne()), tof, error)) << error;
  const GripperProfile g = GripperProfile::unconstrained();
  PlanResult r;
  PlannerParams p;
  const CameraIntrinsics plain = CameraIntrinsics::kinectV1();
  ASSERT_TRUE(GraspPlanner(p, g).plan(tof.xyz, &plain, r, error)) << error;
  EXPECT_EQ(r.stats.flying_pixels, 0u);
  p.sensor = SensorModel::kinectOne();
  ASSERT_TRUE(GraspPlanner(p, g).plan(tof.xyz, &plain, r, error)) << error;
  EXPECT_GT(r.stats.flying_pixels, 30u);
  EXPECT_EQ(r.camera.sensor.name, "kinect_one");
  CameraIntrinsics stereo = plain;
  stereo.sensor = SensorModel::realsenseD435();
  ASSERT_TRUE(GraspPlanner(p, g).plan(tof.xyz, &stereo, r, error)) << error;
  EXPECT_EQ(r.stats.flying_pixels, 0u);
  EXPECT_EQ(r.camera.sensor.name, "realsense_d435");
  // A stereo render: the planner's ramp pass is the pre-filter's at the camera's focal
  // length (k = 5 at 525 px, not the depth imager's 4).
  synth::Rendering st;
  ASSERT_TRUE(synth::render(boxScene(SensorModel::realsenseD435()), st, error))
      << error;
  ASSERT_TRUE(GraspPlanner(p, g).plan(st.xyz, &stereo, r, error)) << error;
  const EdgeParams e = applySensor(stereo.sensor, p.edges, stereo.fx);
  OrganizedXYZ at_fx = st.xyz, at_sensor = st.xyz;
  const PrefilterCounts want = prefilterDepth(stereo.sensor, e, at_fx, stereo.fx);
  EXPECT_GT(want.ramp, 100u);
  EXPECT_EQ(r.stats.ramp_pixels, want.ramp);
  EXPECT_EQ(r.stats.speckle_pixels, want.speckle);
  EXPECT_NE(prefilterDepth(stereo.sensor, e, at_sensor, 0.0).ramp, want.ramp);
}

// The renderer's stereo ramps by their definition, noise and dropout off: beside each
// jump of the exact depth along a row, the far pixels d = 1 .. R keep d/(R + 1) of
// their difference from the near pixel's depth (those nearer another jump, or dropped
// as a hole beside the jump, aside), and pixels farther than R from every jump keep
// their depth.
TEST(SensorRendering, StereoRampsAreLinearOverHalfTheMatchingWindow)
{
  synth::Scene s = boxScene(SensorModel::realsenseD435());
  s.noise.axial_scale = 0.0;
  s.noise.dropout_probability = 0.0;
  synth::Scene clean = s;
  clean.noise.enabled = false;
  synth::Rendering st, exact;
  std::string error;
  ASSERT_TRUE(synth::render(s, st, error)) << error;
  ASSERT_TRUE(synth::render(clean, exact, error)) << error;
  const int w = s.camera.width, h = s.camera.height;
  const int r = s.camera.sensor.rampPx(s.camera.fx);
  ASSERT_EQ(r, 5);
  const auto z = [&](const synth::Rendering& x, int u, int v) {
    return x.xyz.z[static_cast<std::size_t>(v) * w + u];
  };
  std::size_t on_ramp = 0, off_ramp = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 1; u + r + 1 < w; ++u) {
      const float zn = z(exact, u - 1, v), zf = z(exact, u, v);
      if (!(zf - zn > std::max(0.02f * zn, 0.01f)) || !st.xyz.finite(v * w + u - 1))
        continue;
      for (int d = 1; d <= r; ++d) {
        const float e = z(exact, u + d - 1, v), got = z(st, u + d - 1, v);
        if (!std::isfinite(got) || std::fabs(e - zf) > 0.01f)
          break; // a hole, or the far surface ends
        const float want = zn + static_cast<float>(d) / (r + 1) * (e - zn);
        if (std::fabs(got - want) < 1e-3f)
          ++on_ramp;
        else
          ++off_ramp;
      }
    }
  EXPECT_GT(on_ramp, 100u);
  EXPECT_LT(off_ramp * 5, on_ramp);
  // Away from the jumps (more than R px from any change of the exact depth by a jump
  // along the row and the column), the stereo depth is the exact one, speckles aside.
  std::size_t same = 0, moved = 0;
  for (int v = r + 1; v + r + 1 < h; v += 3)
    for (int u = r + 1; u + r + 1 < w; u += 3) {
      bool near_jump = false;
      for (int d = -r - 1; d <= r && !near_jump; ++d) {
        const float a = z(exact, u + d, v), b = z(exact, u + d + 1, v);
        const float c = z(exact, u, v + d), e = z(exact, u, v + d + 1);
        near_jump = !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) ||
                    !std::isfinite(e) || std::fabs(a - b) > 0.01f ||
                    std::fabs(c - e) > 0.01f;
      }
      if (near_jump || !st.xyz.finite(v * w + u))
        continue;
      (std::fabs(z(st, u, v) - z(exact, u, v)) < 1e-4f ? same : moved) += 1;
    }
  EXPECT_GT(same, 1000u);
  EXPECT_LT(moved * 100, same);
}
