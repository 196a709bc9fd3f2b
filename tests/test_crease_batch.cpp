// The crease stage's batch kernels (bestBends, scaleBends) against the scalar tests
// they replace (detail::CreaseTests::OneByOne): the same labels, pixel for pixel, on
// generated scenes, with parameters that take every branch of the kernels, and on every
// real mOSD frame when ../shared/data is there (about 150 of their candidates lie next
// to a bound, where the scalar tests decide).
#include "test_util.h"

#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>

using namespace edgegrasp;
using namespace edgegrasp::filters;
using namespace edgegrasp::filters::detail;

namespace {

// The labels after the crease stage, its candidates tested one way or the other.
std::vector<std::uint32_t>
creaseLabels(const OrganizedXYZ& f, const EdgeParams& p, CreaseTests tests)
{
  Workspace ws;
  std::vector<std::uint32_t> labels;
  bool any_inf = false;
  markValid(f, p, ws.valid, any_inf);
  labels.assign(f.size(), 0u);
  labelDepthJumps(f, p, ws.valid, labels);
  labelMissingDepth(f, p, ws.valid, labels, ws.shadow_dirs);
  assignObjectSide(f, p, ws.valid, labels, ws.shadow_dirs, ws.dd_px);
  labelCreases(f, p, ws.valid, labels, ws, tests);
  return labels;
}

// Both ways alike; returns the crease pixels, so that a caller can see the test bites.
std::size_t
expectBatchMatchesOneByOne(const OrganizedXYZ& f, const EdgeParams& p,
                           const std::string& what)
{
  const std::vector<std::uint32_t> batch = creaseLabels(f, p, CreaseTests::Batch);
  const std::vector<std::uint32_t> one = creaseLabels(f, p, CreaseTests::OneByOne);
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
  return creases;
}

OrganizedXYZ
rendered(const std::string& scene)
{
  synth::Rendering r;
  std::string error;
  EXPECT_TRUE(synth::render(
      io::loadScene(test::sourceDir() + "/samples/scenes/" + scene), r, error))
      << error;
  return r.xyz;
}

} // namespace

TEST(CreaseBatch, GeneratedScenesMatchTheScalarTests)
{
  for (const char* scene : {"table_mixed.yaml", "cylinder.yaml", "box_oblique.yaml"}) {
    const OrganizedXYZ f = rendered(scene);
    EXPECT_GT(expectBatchMatchesOneByOne(f, EdgeParams{}, scene), 0u) << scene;
    // No noise test; a step of 1 (no finer test); a tight scale ratio (most
    // candidates dropped by the wider test); low thresholds (many candidates); and
    // the widest windows.
    EdgeParams p;
    p.crease_noise_sigmas = 0.0f;
    expectBatchMatchesOneByOne(f, p, std::string(scene) + ", noise test off");
    p = EdgeParams{};
    p.crease_step_px = 1;
    expectBatchMatchesOneByOne(f, p, std::string(scene) + ", step 1");
    p = EdgeParams{};
    p.crease_scale_ratio_max = 1.05f;
    expectBatchMatchesOneByOne(f, p, std::string(scene) + ", scale ratio 1.05");
    p = EdgeParams{};
    p.crease_low_angle_deg = 5.0f;
    p.crease_angle_deg = 10.0f;
    expectBatchMatchesOneByOne(f, p, std::string(scene) + ", low thresholds");
    p = EdgeParams{};
    p.smooth_radius_px = 20;
    p.crease_step_px = 50;
    expectBatchMatchesOneByOne(f, p, std::string(scene) + ", widest windows");
  }
}

TEST(CreaseBatch, MosdFramesMatchTheScalarTests)
{
  const std::vector<std::string> files = test::mosdFiles();
  if (files.empty())
    GTEST_SKIP() << "../shared/data/mosd not found (set EDGEGRASP_DATA): real frames "
                    "skipped";
#ifdef EDGEGRASP_SANITIZED
  const std::size_t every = 8;
#else
  const std::size_t every = 1;
#endif
  for (std::size_t k = 0; k < files.size(); k += every)
    expectBatchMatchesOneByOne(io::loadFrame(files[k]).xyz, EdgeParams{}, files[k]);
}
