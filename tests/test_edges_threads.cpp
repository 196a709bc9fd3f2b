// EdgeParams::threads: the labels are the same, word for word, for every thread count,
// on generated frames (always) and on every real mOSD frame (when ../shared/data is
// there), including frames so short that the bands are a few rows each.
#include "sample_scene.h"
#include "test_util.h"

#include <edgegrasp/filters/detail/bands.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/io/cloud_io.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

using namespace edgegrasp;
using namespace edgegrasp::filters;

namespace {

// Labels of `xyz` with one thread and with each of `counts`: every word equal.
void
expectSameForEveryThreadCount(const OrganizedXYZ& xyz, const EdgeParams& base,
                              const std::string& what)
{
  std::vector<std::uint32_t> one, many;
  std::string error;
  EdgeParams p = base;
  p.threads = 1;
  ASSERT_TRUE(labelEdges(xyz, p, one, error)) << what << ": " << error;
  std::size_t edges = 0;
  for (std::uint32_t l : one)
    edges += (l & EDGE_TYPE_MASK) != 0;
  for (int t : {2, 3, 4, 7, 0}) {
    p.threads = t;
    ASSERT_TRUE(labelEdges(xyz, p, many, error)) << what << ": " << error;
    ASSERT_EQ(many.size(), one.size()) << what;
    std::size_t differ = 0, first = one.size();
    for (std::size_t i = 0; i < one.size(); ++i)
      if (one[i] != many[i]) {
        ++differ;
        first = std::min(first, i);
      }
    EXPECT_EQ(differ, 0u) << what << ", " << t << " threads: " << differ
                          << " pixels differ, the first at " << first << " (of "
                          << edges << " edge pixels)";
  }
}

// Rows v0 .. v0 + rows - 1 of a frame, as a frame of their own.
OrganizedXYZ
rowsOf(const OrganizedXYZ& xyz, int v0, int rows)
{
  OrganizedXYZ out;
  out.resize(xyz.width, rows);
  const std::size_t from = static_cast<std::size_t>(v0) * xyz.width;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out.x[i] = xyz.x[from + i];
    out.y[i] = xyz.y[from + i];
    out.z[i] = xyz.z[from + i];
  }
  return out;
}

} // namespace

TEST(EdgesThreads, GeneratedScenesGiveTheSameLabelsOnAnyThreadCount)
{
  for (const char* scene : {"table_mixed.yaml", "cylinder.yaml", "box_oblique.yaml"}) {
    const synth::Rendering r = test::renderSample(scene);
    expectSameForEveryThreadCount(r.xyz, EdgeParams{}, scene);
  }
}

TEST(EdgesThreads, BandsOfAFewRowsAndHolesAcrossTheirBoundaries)
{
  synth::Rendering r = test::renderSample("table_mixed.yaml");
  // Missing depth in stripes across every band boundary of 2..7 bands, and a wide
  // hole: shadows, NaN boundaries and DD all meet the boundaries.
  const int w = r.xyz.width, h = r.xyz.height;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool stripe = (v % 40 == 39 || v % 40 == 0) && (u / 30) % 2 == 0;
      const bool hole = u > 300 && u < 380 && v > 200 && v < 260;
      if (stripe || hole)
        r.xyz.z[static_cast<std::size_t>(v) * w + u] =
            std::numeric_limits<float>::quiet_NaN();
    }
  expectSameForEveryThreadCount(r.xyz, EdgeParams{}, "table_mixed with holes");
  // Frames of 16 to 70 rows across the objects: one band, or bands of 16 to 23 rows.
  for (int rows : {16, 31, 32, 33, 47, 70})
    expectSameForEveryThreadCount(rowsOf(r.xyz, 200, rows), EdgeParams{},
                                  std::to_string(rows) + " rows");
  // Wider smoothing and crease steps than the default reach further across a boundary,
  // up to the largest the parameters allow.
  EdgeParams wide;
  wide.smooth_radius_px = 6;
  wide.crease_step_px = 12;
  expectSameForEveryThreadCount(r.xyz, wide, "wide windows");
  wide.smooth_radius_px = 20;
  wide.crease_step_px = 50;
  wide.shadow_search_px = 200;
  expectSameForEveryThreadCount(r.xyz, wide, "widest windows");
}

TEST(EdgesThreads, MosdFramesGiveTheSameLabelsOnAnyThreadCount)
{
  const std::vector<std::string> files = test::mosdSample(1, 8);
  if (files.empty())
    GTEST_SKIP() << test::kNoMosd;
  for (const std::string& file : files)
    expectSameForEveryThreadCount(io::loadFrame(file).xyz, EdgeParams{}, file);
}

TEST(EdgesThreads, ThreadCountOutOfRangeIsNamed)
{
  EdgeParams p;
  p.threads = -1;
  EXPECT_NE(p.validate().find("EdgeParams.threads"), std::string::npos) << p.validate();
  p.threads = 257;
  EXPECT_NE(p.validate().find("EdgeParams.threads"), std::string::npos);
  p.threads = 0;
  EXPECT_EQ(p.validate(), "");
}

TEST(EdgesThreads, EveryBandRunsOnceAndAllAreDoneOnReturn)
{
  // Sections of changing band and thread counts back to back (the pool's workers join
  // some and sit out others): each band must run exactly once, and none after
  // forEachBand returned.
  using filters::detail::Bands;
  const Bands shapes[] = {{8, 2}, {8, 3}, {5, 4}, {16, 2}, {3, 3}, {2, 1}};
  std::atomic<int> runs[16];
  for (auto& r : runs)
    r = 0;
  std::atomic<int> spin{0};
  for (int it = 0; it < 3000; ++it) {
    const Bands& b = shapes[it % 6];
    filters::detail::forEachBand(64, b, [&](int v0, int v1, int band) {
      for (int k = 0; k < (band * 37 + it) % 200; ++k)
        spin.fetch_add(1, std::memory_order_relaxed);
      EXPECT_EQ(v0, 64 * band / b.count);
      EXPECT_EQ(v1, 64 * (band + 1) / b.count);
      runs[band].fetch_add(1);
    });
    for (int k = 0; k < 16; ++k) {
      const int n = runs[k].exchange(0);
      ASSERT_EQ(n, k < b.count ? 1 : 0)
          << "section " << it << " (" << b.count << " bands, " << b.threads
          << " threads): band " << k;
    }
  }
}

TEST(EdgesThreads, AnExceptionInABandReachesTheCallerAfterTheOthersRan)
{
  std::atomic<int> ran{0};
  EXPECT_THROW(filters::detail::forEachBand(80, filters::detail::Bands{8, 2},
                                            [&](int, int, int band) {
                                              ran.fetch_add(1);
                                              if (band == 3)
                                                throw std::runtime_error("band 3");
                                            }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 8);
  // The pool still works afterwards.
  ran = 0;
  filters::detail::forEachBand(80, filters::detail::Bands{8, 2},
                               [&](int, int, int) { ran.fetch_add(1); });
  EXPECT_EQ(ran.load(), 8);
}

TEST(EdgesThreads, TwoCallersAtOnceGetTheirOwnLabels)
{
  // Two threads labelling different frames at the same time, each asking for 2
  // threads: the pool serves one section at a time, each caller has its own scratch.
  const synth::Rendering a = test::renderSample("table_mixed.yaml"),
                         b = test::renderSample("cylinder.yaml");
  std::vector<std::uint32_t> ref_a, ref_b;
  std::string error;
  ASSERT_TRUE(labelEdges(a.xyz, EdgeParams{}, ref_a, error)) << error;
  ASSERT_TRUE(labelEdges(b.xyz, EdgeParams{}, ref_b, error)) << error;
  std::atomic<int> wrong{0};
  auto caller = [&](const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& ref) {
    EdgeParams p;
    p.threads = 2;
    std::vector<std::uint32_t> labels;
    std::string e;
    for (int k = 0; k < 20; ++k)
      if (!labelEdges(xyz, p, labels, e) || labels != ref)
        wrong.fetch_add(1);
  };
  std::thread ta(caller, std::cref(a.xyz), std::cref(ref_a));
  std::thread tb(caller, std::cref(b.xyz), std::cref(ref_b));
  ta.join();
  tb.join();
  EXPECT_EQ(wrong.load(), 0);
}
