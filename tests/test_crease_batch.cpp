// The crease stage's batch kernels (bestBends, scaleBends) against the scalar tests
// they replace (detail::CreaseTests::OneByOne): the same labels, pixel for pixel, on
// generated scenes, with parameters that take every branch of the kernels, and on every
// real mOSD frame when ../shared/data is there (where some candidates lie next to a
// bound, and the scalar tests decide: without those, the mOSD test fails, and with the
// noise test's left out, the generated one too).
#include "edge_stage_util.h"
#include "sample_scene.h"
#include "test_util.h"

#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

using namespace edgegrasp;
using namespace edgegrasp::filters;
using namespace edgegrasp::filters::detail;

namespace {

// The labels after the crease stage, its candidates tested one way or the other, and
// the candidates that passed every test before the suppression (the sharpest bend,
// the noise and the scale tests; in row order).
std::vector<std::uint32_t>
creaseLabels(const OrganizedXYZ& f, const EdgeParams& p, CreaseTests tests,
             std::vector<std::size_t>* candidates = nullptr)
{
  Workspace ws;
  std::vector<std::uint32_t> labels;
  test::runDepthStages(f, p, ws, labels);
  labelCreases(f, p, ws.valid, labels, ws, tests);
  if (candidates)
    *candidates = ws.crease_px;
  return labels;
}

// Both ways alike, candidates and labels; returns the candidates, so that a caller can
// see there was something to compare.
std::size_t
expectBatchMatchesOneByOne(const OrganizedXYZ& f, const EdgeParams& p,
                           const std::string& what)
{
  std::vector<std::size_t> batch_px, one_px;
  const std::vector<std::uint32_t> batch =
      creaseLabels(f, p, CreaseTests::Batch, &batch_px);
  const std::vector<std::uint32_t> one =
      creaseLabels(f, p, CreaseTests::OneByOne, &one_px);
  EXPECT_EQ(batch_px, one_px) << what << ": " << batch_px.size() << " against "
                              << one_px.size() << " candidates";
  std::size_t differ = 0, first = one.size(), creases = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    creases += (one[i] & (EDGE_CD_CONVEX | EDGE_CD_CONCAVE)) != 0;
    if (one[i] != batch[i]) {
      ++differ;
      first = std::min(first, i);
    }
  }
  EXPECT_EQ(differ, 0u) << what << ": " << differ << " pixels differ, the first at "
                        << first << " (of " << creases << " crease pixels)";
  return one_px.size();
}

} // namespace

TEST(CreaseBatch, GeneratedScenesMatchTheScalarTests)
{
  for (const char* scene : {"table_mixed.yaml", "cylinder.yaml", "box_oblique.yaml"}) {
    const OrganizedXYZ f = test::renderSample(scene).xyz;
    // The defaults; no noise test; a step of 1 (no finer test); a tight scale ratio
    // (most candidates dropped by the wider test); low thresholds (many candidates,
    // and on table_mixed one next to the noise bound); wide windows; bands on
    // two threads.
    std::vector<std::pair<std::string, EdgeParams>> sets(7);
    sets[0].first = "defaults";
    sets[1].first = "noise test off";
    sets[1].second.crease_noise_sigmas = 0.0f;
    sets[2].first = "step 1";
    sets[2].second.crease_step_px = 1;
    sets[3].first = "scale ratio 1.05";
    sets[3].second.crease_scale_ratio_max = 1.05f;
    sets[4].first = "low thresholds";
    sets[4].second.crease_low_angle_deg = 5.0f;
    sets[4].second.crease_angle_deg = 10.0f;
    sets[5].first = "wide windows";
    sets[5].second.smooth_radius_px = 6;
    sets[5].second.crease_step_px = 12;
    sets[6].first = "two threads";
    sets[6].second.threads = 2;
    for (const auto& [name, p] : sets) {
      const std::string what = std::string(scene) + ", " + name;
      EXPECT_GT(expectBatchMatchesOneByOne(f, p, what), 0u)
          << what << ": no candidates";
    }
  }
}

// Frames whose creases reach the last tested columns of every row, at every width
// that leaves a different remainder after the kernels' 16-pixel spans: a fold along a
// jagged line across the frame, a different row at each column, so that a pixel whose
// span was not computed would keep another row's results (or none).
TEST(CreaseBatch, CreasesAtTheRowEndsMatchTheScalarTests)
{
  const EdgeParams p;
  for (int w = 30; w <= 62; ++w) {
    const int h = 40;
    OrganizedXYZ f;
    f.resize(w, h);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const int fold = h / 2 + (u / 4) % 3 - 1;
        const float z = 1.0f + 0.001f * static_cast<float>(std::abs(v - fold));
        f.x[i] = (static_cast<float>(u) - 0.5f * w) * z / 525.0f;
        f.y[i] = (static_cast<float>(v) - 0.5f * h) * z / 525.0f;
        f.z[i] = z;
      }
    const std::string what = "fold frame " + std::to_string(w) + " px wide";
    EXPECT_GT(expectBatchMatchesOneByOne(f, p, what), 0u) << what << ": no candidates";
  }
}

TEST(CreaseBatch, MosdFramesMatchTheScalarTests)
{
  const std::vector<std::string> files = test::mosdSample(1, 8);
  if (files.empty())
    GTEST_SKIP() << test::kNoMosd;
  for (const std::string& file : files)
    expectBatchMatchesOneByOne(io::loadFrame(file).xyz, EdgeParams{}, file);
}

namespace {

// The labelled pixels listed from the stages' own lists (listEdgePixels, which
// labelEdges uses instead of a scan) are those a scan of the frame finds, in order.
void
expectListedAsScanned(const OrganizedXYZ& f, const EdgeParams& p,
                      const std::string& what)
{
  Workspace ws;
  std::vector<std::uint32_t> labels;
  test::runDepthStages(f, p, ws, labels);
  labelCreases(f, p, ws.valid, labels, ws);
  std::vector<std::size_t> scanned;
  appendFlagged(labels.data(), 0, labels.size(),
                EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE, scanned);
  listEdgePixels(labels, ws);
  EXPECT_EQ(ws.edge_px, scanned) << what;
  std::size_t creases = 0;
  for (const std::size_t i : scanned)
    creases += (labels[i] & (EDGE_CD_CONVEX | EDGE_CD_CONCAVE)) != 0;
  EXPECT_GT(creases, 0u) << what << ": no crease to list";
  EXPECT_GT(scanned.size(), creases) << what << ": no depth edge to list";

  // labelEdges' own list, after the cleanup: the same labels as without it, and the
  // pixels a scan of them finds, in order.
  std::vector<std::uint32_t> plain, listed_labels;
  std::vector<std::size_t> listed{12345}, final_scan;
  std::string error;
  ASSERT_TRUE(labelEdges(f, p, plain, error)) << error;
  ASSERT_TRUE(labelEdges(f, p, listed_labels, listed, error)) << error;
  EXPECT_EQ(listed_labels, plain) << what;
  appendFlagged(plain.data(), 0, plain.size(),
                EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE, final_scan);
  EXPECT_EQ(listed, final_scan) << what;
  EXPECT_LT(final_scan.size(), scanned.size())
      << what << ": the cleanup removed nothing";
}

} // namespace

TEST(EdgeList, TheStagesListsGiveTheLabelledPixelsAScanFinds)
{
  EdgeParams two;
  two.threads = 2;
  for (const char* scene : {"table_mixed.yaml", "cylinder.yaml", "box_oblique.yaml"})
    for (const EdgeParams& p : {EdgeParams{}, two})
      expectListedAsScanned(test::renderSample(scene).xyz, p, scene);
  const std::vector<std::string> files = test::mosdSample(1, 8);
  if (files.empty())
    GTEST_SKIP() << test::kNoMosd;
  for (const std::string& file : files)
    expectListedAsScanned(io::loadFrame(file).xyz, EdgeParams{}, file);
}
