// Edge labelling on real Kinect frames (mOSD, skipped without ../shared/data) and
// golden regressions on two stored clouds.
#include "test_util.h"

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/scene_yaml.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

using namespace edgegrasp;
using namespace edgegrasp::filters;

namespace {

struct SilhouetteStats {
  std::size_t silhouette = 0, silhouette_hit = 0, dd = 0, dd_off_boundary = 0;
  std::size_t beside_gap = 0, beside_gap_hit = 0;
};

// mOSD labels sit on geometric object boundaries. Silhouette pixel: an object pixel
// whose 4-neighbour belongs to another object id and is > 1 cm farther. It is hit when
// a DD pixel within 2 px lies on the same object, or its object side (2 px along) does.
// Object pixels beside missing depth are counted apart: mOSD cropped walls and floor to
// NaN, so many of them border nothing, which the labeller reports as NaN boundary, not
// DD.
SilhouetteStats
silhouetteStats(const io::Frame& f, const std::vector<std::uint32_t>& det)
{
  SilhouetteStats s;
  const int w = f.xyz.width, h = f.xyz.height;
  auto obj = [&](int u, int v) {
    return eval::objectId(f.labels[static_cast<std::size_t>(v) * w + u]);
  };
  const int du4[4] = {1, 0, -1, 0}, dv4[4] = {0, 1, 0, -1};
  for (int v = 8; v < h - 8; ++v)
    for (int u = 8; u < w - 8; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const int o = obj(u, v);
      if (det[i] & EDGE_DD) {
        ++s.dd;
        bool boundary = false;
        for (int dv = -2; dv <= 2 && !boundary; ++dv)
          for (int du = -2; du <= 2 && !boundary; ++du)
            boundary = obj(u + du, v + dv) != o;
        if (!boundary)
          ++s.dd_off_boundary;
      }
      if (o < 2)
        continue;
      bool sil = false, gap = false;
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du4[k], vv = v + dv4[k];
        const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
        if (!std::isfinite(f.xyz.z[j]))
          gap = true;
        else if (obj(uu, vv) != o && f.xyz.z[j] - f.xyz.z[i] > 0.01f)
          sil = true;
      }
      if (!sil && !gap)
        continue;
      bool hit = false;
      for (int dv = -2; dv <= 2 && !hit; ++dv)
        for (int du = -2; du <= 2 && !hit; ++du) {
          const int uu = u + du, vv = v + dv;
          const std::uint32_t l = det[static_cast<std::size_t>(vv) * w + uu];
          if (!(l & EDGE_DD))
            continue;
          float su, sv;
          if (obj(uu, vv) == o)
            hit = true;
          else if (objectSide(l, su, sv)) {
            const int tu = uu + static_cast<int>(std::lround(2 * su));
            const int tv = vv + static_cast<int>(std::lround(2 * sv));
            hit = tu >= 0 && tv >= 0 && tu < w && tv < h && obj(tu, tv) == o;
          }
        }
      if (sil) {
        ++s.silhouette;
        s.silhouette_hit += hit;
      }
      else {
        ++s.beside_gap;
        s.beside_gap_hit += hit;
      }
    }
  return s;
}

} // namespace

TEST(EdgesRealData, MosdSilhouettesAreDepthEdgesWithObjectSideOnTheObject)
{
  const std::vector<std::string> files = test::mosdFiles();
  if (files.empty())
    GTEST_SKIP()
        << "../shared/data/mosd not found (set EDGEGRASP_DATA): real-data edge "
           "test skipped";
  SilhouetteStats total;
  double worst_recall = 1.0;
  std::string worst;
  for (const std::string& path : files) {
    const io::Frame f = io::loadFrame(path);
    ASSERT_TRUE(f.has_labels) << path;
    std::vector<std::uint32_t> labels;
    std::string error;
    ASSERT_TRUE(labelEdges(f.xyz, EdgeParams{}, labels, error))
        << path << ": " << error;
    const SilhouetteStats s = silhouetteStats(f, labels);
    total.silhouette += s.silhouette;
    total.silhouette_hit += s.silhouette_hit;
    total.dd += s.dd;
    total.dd_off_boundary += s.dd_off_boundary;
    total.beside_gap += s.beside_gap;
    total.beside_gap_hit += s.beside_gap_hit;
    const double r = s.silhouette ? double(s.silhouette_hit) / s.silhouette : 1.0;
    if (r < worst_recall) {
      worst_recall = r;
      worst = path;
    }
  }
  const double recall = double(total.silhouette_hit) / total.silhouette;
  const double off = double(total.dd_off_boundary) / total.dd;
  std::printf(
      "[ metric   ] mOSD %zu scenes: silhouette px %zu, within 2 px of DD on the "
      "object %.2f %% (worst %.2f %% in %s); DD px %zu, on no label boundary %.2f %%\n",
      files.size(), total.silhouette, 100 * recall, 100 * worst_recall, worst.c_str(),
      total.dd, 100 * off);
  std::printf(
      "[ metric   ] object px beside missing depth %zu, within 2 px of DD %.2f %%\n",
      total.beside_gap,
      100.0 * total.beside_gap_hit / std::max<std::size_t>(1, total.beside_gap));
  // Measured at commit time: 98.9 %, worst 89.6 %, 4.3 % off boundary, 75.6 % beside
  // gaps.
  EXPECT_GE(recall, 0.97);
  EXPECT_GE(worst_recall, 0.85);
  EXPECT_LE(off, 0.06);
  EXPECT_GE(double(total.beside_gap_hit) / total.beside_gap, 0.65);
}

// --- Golden regressions --------------------------------------------------------------
// A golden file stores the edge-type byte of every pixel, run-length coded. It is
// rewritten only when EDGEGRASP_REGENERATE_GOLDEN=1; a missing golden is a failure.
// Metric: at most 1 % of the golden's edge pixels may differ (type bits),
// OpenCV-Canny-test style.

namespace {

std::string
goldenPath(const std::string& name)
{
  return test::sourceDir() + "/tests/golden/" + name + ".rle";
}

void
writeGolden(const std::string& path, int w, int h,
            const std::vector<std::uint32_t>& labels)
{
  std::ostringstream s;
  s << "edgegrasp-golden 1 " << w << " " << h << "\n";
  std::size_t i = 0;
  while (i < labels.size()) {
    const std::uint32_t t = labels[i] & EDGE_TYPE_MASK;
    std::size_t run = 1;
    while (i + run < labels.size() && (labels[i + run] & EDGE_TYPE_MASK) == t)
      ++run;
    s << t << " " << run << "\n";
    i += run;
  }
  io::writeFileAtomic(path, s.str());
}

bool
readGolden(const std::string& path, int& w, int& h, std::vector<std::uint32_t>& labels)
{
  std::ifstream in(path);
  std::string magic;
  int version = 0;
  if (!(in >> magic >> version >> w >> h) || magic != "edgegrasp-golden" ||
      version != 1)
    return false;
  labels.clear();
  std::uint32_t t;
  std::size_t run;
  while (in >> t >> run)
    labels.insert(labels.end(), run, t);
  return labels.size() == static_cast<std::size_t>(w) * h;
}

double
goldenDifference(const std::vector<std::uint32_t>& golden,
                 const std::vector<std::uint32_t>& now)
{
  std::size_t edge = 0, diff = 0;
  for (std::size_t i = 0; i < golden.size(); ++i) {
    const std::uint32_t a = golden[i] & EDGE_TYPE_MASK, b = now[i] & EDGE_TYPE_MASK;
    edge += a != 0;
    diff += a != b;
  }
  return edge ? double(diff) / edge : (diff ? 1.0 : 0.0);
}

void
checkGolden(const std::string& name, const OrganizedXYZ& xyz)
{
  std::vector<std::uint32_t> labels;
  std::string error;
  ASSERT_TRUE(labelEdges(xyz, EdgeParams{}, labels, error)) << error;
  const std::string path = goldenPath(name);
  const char* regen = std::getenv("EDGEGRASP_REGENERATE_GOLDEN");
  if (regen && std::string(regen) == "1") {
    writeGolden(path, xyz.width, xyz.height, labels);
    std::printf("[ golden   ] rewrote %s\n", path.c_str());
  }
  int w = 0, h = 0;
  std::vector<std::uint32_t> golden;
  ASSERT_TRUE(readGolden(path, w, h, golden))
      << "missing or unreadable golden " << path
      << " (regenerate with EDGEGRASP_REGENERATE_GOLDEN=1 after checking the change)";
  ASSERT_EQ(w, xyz.width);
  ASSERT_EQ(h, xyz.height);
  const double d = goldenDifference(golden, labels);
  std::printf("[ metric   ] golden %s: %.3f %% of edge pixels differ\n", name.c_str(),
              100 * d);
  EXPECT_LE(d, 0.01);

  // A mutated parameter must break the comparison, or the golden proves nothing.
  EdgeParams mutated;
  mutated.depth_jump_ratio = 0.04f;
  mutated.crease_angle_deg = 50.0f;
  ASSERT_TRUE(labelEdges(xyz, mutated, labels, error)) << error;
  const double dm = goldenDifference(golden, labels);
  std::printf("[ metric   ] golden %s with mutated parameters: %.3f %% differ\n",
              name.c_str(), 100 * dm);
  EXPECT_GT(dm, 0.01);
}

} // namespace

TEST(EdgesGolden, GeneratedNoisySceneMatchesGolden)
{
  const synth::Scene scene =
      io::loadScene(test::sourceDir() + "/samples/scenes/table_mixed.yaml");
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(scene, r, error)) << error;
  checkGolden("table_mixed", r.xyz);
}

TEST(EdgesGolden, MosdLearn0MatchesGolden)
{
  const std::string d = test::sharedDataDir();
  if (d.empty())
    GTEST_SKIP()
        << "../shared/data not found (set EDGEGRASP_DATA): mOSD golden skipped";
  checkGolden("mosd_learn0", io::loadFrame(d + "/mosd/learn/learn0.pcd").xyz);
}
