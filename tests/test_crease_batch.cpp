// The crease stage's batch kernels (bestBendsSpan, scaleBends) against the scalar tests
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

#include <cmath>
#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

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
// that leaves a different remainder after the kernels' 16-pixel spans (rows shorter
// than a span among them): a fold along a jagged line across the frame, its row
// changing every four columns, so that a pixel whose span was not computed would keep
// another row's results (or none). Each frame must have a candidate among the columns
// only the row's short last span covers.
TEST(CreaseBatch, CreasesAtTheRowEndsMatchTheScalarTests)
{
  const EdgeParams p;
  const int s = p.crease_step_px;
  for (int w = 20; w <= 62; ++w) {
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
    // The columns past the last whole span: [u_end − rest, u_end), the whole row when
    // it is shorter than a span.
    const int u_end = w - s, rest = (w - 2 * s) % 16;
    if (rest == 0)
      continue;
    std::vector<std::size_t> batch_px;
    creaseLabels(f, p, CreaseTests::Batch, &batch_px);
    std::size_t in_rest = 0;
    for (const std::size_t i : batch_px) {
      const int u = static_cast<int>(i % static_cast<std::size_t>(w));
      in_rest += u >= u_end - rest && u < u_end;
    }
    EXPECT_GT(in_rest, 0u) << what << ": no candidate in the last " << rest
                           << " tested columns";
  }
}

// Creases along lines close to the frame's edges, where the wider chord's ends leave
// the frame (the wider test is then unusable), with and without the smoothing window's
// border (near_smooth, which at radius 0 blocks no column or row: only then do the
// bounds of the wider test decide alone); the two ways agree. At radius 0 some
// candidates lie in the columns just outside those bounds, 2s − 1 and w − 2s.
TEST(CreaseBatch, CreasesBesideTheFrameEdgesMatchTheScalarTests)
{
  const int w = 64, h = 48;
  for (const int r : {0, 2}) {
    EdgeParams p;
    p.smooth_radius_px = r;
    const int s = p.crease_step_px;
    std::size_t at_bounds = 0;
    for (const int d : {1, 2, s - 1, s, s + 1, 2 * s - 1, 2 * s}) {
      // Folds d pixels inside the first tested column and row and the last ones (and
      // where the folds' slopes meet, mid-frame), of about 40 degrees: a wider chord
      // used where its end lies past a column bound reaches a pixel of the row before
      // or after, and drops them.
      OrganizedXYZ f;
      f.resize(w, h);
      const int ua = s + d, ub = w - 1 - s - d, va = s + d, vb = h - 1 - s - d;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * w + u;
          const float fu =
              static_cast<float>(std::min(std::abs(u - ua), std::abs(u - ub)));
          const float fv =
              static_cast<float>(std::min(std::abs(v - va), std::abs(v - vb)));
          const float z = 1.0f + 0.0007f * fu + 0.0006f * fv;
          f.x[i] = (static_cast<float>(u) - 0.5f * w) * z / 525.0f;
          f.y[i] = (static_cast<float>(v) - 0.5f * h) * z / 525.0f;
          f.z[i] = z;
        }
      const std::string what = "folds " + std::to_string(d) +
                               " px inside, smoothing radius " + std::to_string(r);
      EXPECT_GT(expectBatchMatchesOneByOne(f, p, what), 0u)
          << what << ": no candidates";
      std::vector<std::size_t> px;
      creaseLabels(f, p, CreaseTests::Batch, &px);
      for (const std::size_t i : px) {
        const int u = static_cast<int>(i % static_cast<std::size_t>(w));
        at_bounds += u == 2 * s - 1 || u == w - 2 * s;
      }
    }
    if (r == 0) {
      EXPECT_GT(at_bounds, 0u) << "no candidate beside the wider test's column bounds";
    }
  }
}

// One workspace through frames of other sizes and band counts, two of which give the
// crease buffers the same length (the frame's pixels plus 64 a band, for the sinks:
// 64 × 32 on two threads, two bands, and 66 × 32 on one): each frame's labels are a
// fresh workspace's.
TEST(CreaseBatch, AWorkspaceReusedAcrossFrameSizesAndBandCountsGivesTheSameLabels)
{
  Workspace reused;
  for (const auto& [w, h, threads] :
       {std::tuple{64, 32, 2}, {66, 32, 1}, {64, 32, 1}, {40, 20, 2}, {64, 32, 2}}) {
    OrganizedXYZ f;
    f.resize(w, h);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const float z = 1.0f + 0.0007f * static_cast<float>(std::abs(u - w / 2)) +
                        0.0006f * static_cast<float>(std::abs(v - h / 2));
        f.x[i] = (static_cast<float>(u) - 0.5f * w) * z / 525.0f;
        f.y[i] = (static_cast<float>(v) - 0.5f * h) * z / 525.0f;
        f.z[i] = z;
      }
    EdgeParams p;
    p.threads = threads;
    std::vector<std::uint32_t> again;
    test::runDepthStages(f, p, reused, again);
    labelCreases(f, p, reused.valid, again, reused);
    EXPECT_EQ(again, creaseLabels(f, p, CreaseTests::Batch))
        << w << " x " << h << " on " << threads << " threads";
    EXPECT_EQ(reused.cand.size(), f.size());
  }
}

namespace {

// The crease pre-test (ws.hit, which both ways above take as given) keeps every
// direction a candidate may bend along: at an unblocked pixel of the tested rows and
// columns, each direction whose chord ends' smoothing windows are unblocked and whose
// bend over the step reaches the low threshold (recomputed here, a little inside it
// for the rounding); no direction with a blocked end; nothing at a blocked pixel.
// Returns how many directions it checked were kept, so that a caller can see there
// were some.
std::size_t
expectPreTestKeepsTheBends(const OrganizedXYZ& f, const EdgeParams& p,
                           const std::string& what)
{
  Workspace ws;
  std::vector<std::uint32_t> labels;
  test::runDepthStages(f, p, ws, labels);
  labelCreases(f, p, ws.valid, labels, ws);
  const int w = f.width, h = f.height, s = p.crease_step_px;
  const int du[4] = {1, 0, 1, 1}, dv[4] = {0, 1, 1, -1};
  const double cos_low = std::cos(p.crease_low_angle_deg * 3.14159265358979 / 180.0);
  std::size_t bends = 0, missed = 0, extra = 0;
  for (int v = s; v < h - s; ++v)
    for (int u = s; u < w - s; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const unsigned hit = ws.hit[i];
      if (ws.near_block[i]) {
        extra += hit != 0;
        continue;
      }
      for (int k = 0; k < 4; ++k) {
        const std::size_t a =
            static_cast<std::size_t>(v - s * dv[k]) * w + (u - s * du[k]);
        const std::size_t b =
            static_cast<std::size_t>(v + s * dv[k]) * w + (u + s * du[k]);
        const bool kept = (hit >> k) & 1u;
        if (ws.near_smooth[a] || ws.near_smooth[b]) {
          extra += kept;
          continue;
        }
        const double pa[3] = {ws.sx[a], ws.sy[a], ws.zs[a]};
        const double pi[3] = {ws.sx[i], ws.sy[i], ws.zs[i]};
        const double pb[3] = {ws.sx[b], ws.sy[b], ws.zs[b]};
        double dot = 0, na = 0, nb = 0;
        for (int q = 0; q < 3; ++q) {
          const double va = pi[q] - pa[q], vb = pb[q] - pi[q];
          dot += va * vb;
          na += va * va;
          nb += vb * vb;
        }
        if (!(na > 0 && nb > 0) || dot / std::sqrt(na * nb) > cos_low - 1e-5)
          continue;
        ++bends;
        missed += !kept;
      }
    }
  EXPECT_EQ(missed, 0u) << what << ": " << missed << " of " << bends
                        << " bends past the low threshold not pre-tested";
  EXPECT_EQ(extra, 0u) << what << ": " << extra
                       << " directions kept at blocked pixels or with blocked ends";
  return bends - missed;
}

} // namespace

TEST(CreaseBatch, PreTestKeepsEveryBendPastTheLowThreshold)
{
#ifdef EDGEGRASP_SANITIZED
  // Rendering table_mixed takes 25 s in a Debug + ASan build: one smaller scene there
  // checks memory safety, the Release run all three.
  const std::vector<const char*> scenes = {"box_oblique.yaml"};
#else
  const std::vector<const char*> scenes = {"table_mixed.yaml", "cylinder.yaml",
                                           "box_oblique.yaml"};
#endif
  for (const char* scene : scenes) {
    const OrganizedXYZ f = test::renderSample(scene).xyz;
    EdgeParams two_threads;
    two_threads.threads = 2;
    for (const EdgeParams& p : {EdgeParams{}, two_threads}) {
      const std::string what =
          std::string(scene) + (p.threads == 2 ? ", two threads" : ", one thread");
      EXPECT_GT(expectPreTestKeepsTheBends(f, p, what), 0u) << what << ": no bends";
    }
  }
  for (const std::string& file : test::mosdSample(8, 31))
    EXPECT_GT(expectPreTestKeepsTheBends(io::loadFrame(file).xyz, EdgeParams{}, file),
              0u)
        << file << ": no bends";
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
