// PlannerParams::threads: the same grasps, in the same order, with the same counts, for
// every thread count; jaws and three fingers, generated frames (always) and mOSD
// frames (when ../shared/data is there).
#include "sample_scene.h"
#include "test_util.h"

#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/io/shipped_profiles.h>

#include <gtest/gtest.h>

using namespace edgegrasp;

namespace {

// The plan as JSON without its timings: everything a caller sees.
std::string
planText(const filters::OrganizedXYZ& xyz, const GripperProfile& hand, int threads,
         std::size_t& grasps)
{
  PlannerParams p;
  p.threads = threads;
  const GraspPlanner planner(p, hand);
  PlanResult r;
  std::string error;
  EXPECT_TRUE(planner.plan(xyz, nullptr, r, error)) << error;
  grasps = r.grasps.size();
  nlohmann::json j = io::planToJson(r, hand, "frame", 0);
  j.erase("timing_ms");
  return io::dumpJson(j);
}

void
expectSameForEveryThreadCount(const filters::OrganizedXYZ& xyz, const std::string& what)
{
  for (const char* name : {"robotiq_2f85", "three_finger_opposed"}) {
    const GripperProfile hand = io::gripperByNameOrPath(name);
    std::size_t n1 = 0, n = 0;
    const std::string one = planText(xyz, hand, 1, n1);
    for (int t : {2, 3, 0}) {
      const std::string many = planText(xyz, hand, t, n);
      EXPECT_EQ(n, n1) << what << ", " << name << ", " << t << " threads";
      EXPECT_TRUE(many == one) << what << ", " << name << ", " << t
                               << " threads: the plan differs from one thread's";
    }
  }
}

} // namespace

TEST(PlannerThreads, GeneratedScenesGiveTheSamePlanOnAnyThreadCount)
{
  std::size_t with_grasps = 0;
  for (const char* scene : {"table_mixed.yaml", "cylinder.yaml", "box_oblique.yaml"}) {
    const synth::Rendering r = test::renderSample(scene);
    ASSERT_FALSE(testing::Test::HasFailure()) << scene;
    std::size_t n = 0;
    planText(r.xyz, io::gripperByNameOrPath("robotiq_2f85"), 1, n);
    with_grasps += n > 0;
    expectSameForEveryThreadCount(r.xyz, scene);
  }
  EXPECT_EQ(with_grasps, 3u) << "a scene without grasps would compare nothing";
}

TEST(PlannerThreads, MosdFramesGiveTheSamePlanOnAnyThreadCount)
{
  const std::vector<std::string> files = test::mosdSample(4, 16);
  if (files.empty())
    GTEST_SKIP() << test::kNoMosd;
  for (const std::string& file : files)
    expectSameForEveryThreadCount(io::loadFrame(file).xyz, file);
}

TEST(PlannerThreads, ThreadCountOutOfRangeIsNamed)
{
  PlannerParams p;
  p.threads = -1;
  EXPECT_NE(p.validate().find("PlannerParams.threads"), std::string::npos)
      << p.validate();
  p.threads = 300;
  EXPECT_NE(p.validate().find("PlannerParams.threads"), std::string::npos);
  p.threads = 0;
  EXPECT_EQ(p.validate(), "");
}

// PlannerParams::record_candidates: every candidate's stage, the same for any thread
// count, and the plan itself unchanged.
TEST(PlannerCandidates, RecordsTellWhereEachCandidateStoppedAndChangeNothing)
{
  // A 10 x 10 cm box: wider than the Robotiq 2F-85's 8.5 cm from every side.
  synth::Rendering wide;
  std::string error;
  ASSERT_TRUE(synth::render(test::boxScene(true, 0.10), wide, error)) << error;
  const GripperProfile hand = io::gripperByNameOrPath("robotiq_2f85");
  auto planWith = [&](const GripperProfile& h, const filters::OrganizedXYZ& xyz,
                      bool record, int threads) {
    PlannerParams p;
    p.record_candidates = record;
    p.threads = threads;
    PlanResult r;
    std::string err;
    EXPECT_TRUE(GraspPlanner(p, h).plan(xyz, nullptr, r, err)) << err;
    return r;
  };
  auto plan = [&](const filters::OrganizedXYZ& xyz, bool record, int threads) {
    return planWith(hand, xyz, record, threads);
  };
  const PlanResult off = plan(wide.xyz, false, 1), on = plan(wide.xyz, true, 1);
  EXPECT_TRUE(off.candidates.empty());
  ASSERT_FALSE(on.candidates.empty());
  EXPECT_TRUE(on.grasps.empty());
  std::size_t width = 0;
  for (const CandidateRecord& c : on.candidates) {
    EXPECT_NE(c.stage, CandidateStage::Kept);
    width += c.stage == CandidateStage::Width;
  }
  EXPECT_GT(width, 0u) << "the box's opposite faces are 10 cm apart";
  // The pairs the image tests rejected are recorded too, first: on the 10 cm box the
  // perpendicular edges fail the angle test; on a 16 cm one the faces 16 cm apart lie
  // farther apart in the image than the hand spans there.
  std::size_t angle = 0;
  bool geometry_seen = false;
  for (const CandidateRecord& c : on.candidates) {
    const bool image = c.stage < CandidateStage::Contacts;
    EXPECT_FALSE(image && geometry_seen) << "image records come first";
    geometry_seen |= !image;
    angle += c.stage == CandidateStage::Angle;
  }
  EXPECT_GT(angle, 0u);
  synth::Rendering wider;
  ASSERT_TRUE(synth::render(test::boxScene(true, 0.16), wider, error)) << error;
  const PlanResult far = plan(wider.xyz, true, 1);
  // At about 0.8 m the 2F-85 spans 8.5 cm · 1.25 in about 70 px; the faces lie 100 px
  // and more apart.
  std::size_t image_width = 0;
  for (const CandidateRecord& c : far.candidates)
    image_width += c.stage == CandidateStage::ImageWidth &&
                   (c.pixel[0] - c.pixel[1]).norm() > 90.0f;
  EXPECT_GT(image_width, 0u);
  EXPECT_TRUE(far.grasps.empty());
  // A box that fits: some candidates are kept, as many as grasps before the ranking.
  synth::Rendering fits;
  ASSERT_TRUE(synth::render(test::boxScene(true, 0.06), fits, error)) << error;
  const PlanResult fits_on = plan(fits.xyz, true, 1),
                   fits_off = plan(fits.xyz, false, 1);
  std::size_t kept = 0;
  for (const CandidateRecord& c : fits_on.candidates)
    kept += c.stage == CandidateStage::Kept;
  EXPECT_EQ(kept, fits_on.grasps.size() + fits_on.stats.suppressed);
  EXPECT_GT(kept, 0u);
  nlohmann::json a = io::planToJson(fits_on, hand, "frame", 0),
                 b = io::planToJson(fits_off, hand, "frame", 0);
  a.erase("timing_ms");
  b.erase("timing_ms");
  EXPECT_EQ(io::dumpJson(a), io::dumpJson(b));
  // The same records, in the same order, on three threads (bands of at least 8
  // candidates: more than 16 make more than one band), jaws and three fingers.
  synth::Rendering many; // 16 boxes
  ASSERT_TRUE(synth::render(io::loadScene(test::sourceDir() + "/samples/scenes/bench/" +
                                          "bench_06_boxes_16_clean_kinect_v1.yaml"),
                            many, error))
      << error;
  for (const char* name : {"robotiq_2f85", "three_finger_opposed"}) {
    const GripperProfile h = io::gripperByNameOrPath(name);
    const PlanResult one = planWith(h, many.xyz, true, 1),
                     three = planWith(h, many.xyz, true, 3);
    ASSERT_GT(one.candidates.size(), 16u) << name;
    std::size_t kept_one = 0;
    for (const CandidateRecord& c : one.candidates)
      kept_one += c.stage == CandidateStage::Kept;
    EXPECT_EQ(kept_one, one.grasps.size() + one.stats.suppressed) << name;
    EXPECT_GT(kept_one, 0u) << name;
    ASSERT_EQ(three.candidates.size(), one.candidates.size()) << name;
    for (std::size_t k = 0; k < one.candidates.size(); ++k) {
      EXPECT_EQ(three.candidates[k].stage, one.candidates[k].stage) << name << " " << k;
      EXPECT_EQ(three.candidates[k].segment_id, one.candidates[k].segment_id)
          << name << " " << k;
      EXPECT_EQ(three.candidates[k].pixel, one.candidates[k].pixel) << name << " " << k;
    }
  }
}
