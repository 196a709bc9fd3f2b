// METHOD.md's scoring on hand-made label images and grasps.
#include "test_util.h"

#include <edgegrasp/eval/pseudo_objects.h>
#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace edgegrasp;

namespace {

// 60 x 40 labels: table (1) everywhere, object 2 (labels 20/21, two parts) in
// columns 10..24, object 3 (label 30) in columns 35..49, rows 10..29; row 0 invalid.
class Scoring : public ::testing::Test {
protected:
  void
  SetUp() override
  {
    labels_.assign(static_cast<std::size_t>(w_) * h_, 1u);
    for (int u = 0; u < w_; ++u)
      labels_[u] = 0;
    for (int v = 10; v < 30; ++v) {
      for (int u = 10; u < 25; ++u)
        labels_[v * w_ + u] = v < 20 ? 20u : 21u;
      for (int u = 35; u < 50; ++u)
        labels_[v * w_ + u] = 30u;
    }
  }
  // A grasp whose contacts are vertical segments at columns u0 and u1 (rows 12..27).
  Grasp
  grasp(double u0, double u1, double width_m = 0.04) const
  {
    Grasp g;
    g.width_m = width_m;
    const double us[2] = {u0, u1};
    for (int k = 0; k < 2; ++k) {
      g.contacts[k].pixel = Eigen::Vector2d(us[k], 20);
      g.contacts[k].pixel_segment = Eigen::Vector4d(us[k], 12, us[k], 27);
    }
    return g;
  }
  const int w_ = 60, h_ = 40;
  std::vector<std::uint32_t> labels_;
  GripperProfile gripper_; // 2–7 cm
};

} // namespace

TEST_F(Scoring, BothContactsOnOneObjectIsValid)
{
  const eval::Verdict v = eval::judge(labels_, w_, h_, grasp(10, 24), gripper_);
  EXPECT_TRUE(v.valid) << v.why;
  EXPECT_EQ(v.object[0], 2);
  EXPECT_EQ(v.object[1], 2); // labels 20 and 21 are parts of the same object
}

TEST_F(Scoring, AContactOnTheTableIsInvalid)
{
  const eval::Verdict v = eval::judge(labels_, w_, h_, grasp(5, 24), gripper_);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.why, "contact on the table");
}

TEST_F(Scoring, ContactsOnTwoObjectsAreInvalid)
{
  const eval::Verdict v = eval::judge(labels_, w_, h_, grasp(20, 40), gripper_);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.why, "contacts on objects 2 and 3");
}

TEST_F(Scoring, TheObjectSideIsTheSideOfTheRegionsLineFacingTheOtherContact)
{
  // A region along object 2's bottom border (row 29, columns 12..22) whose pad touched
  // 5 px inside it, and a hand centre 3 px inside: seen from the contact pixel the
  // centre lies below, toward the table; seen from the region's line it lies above.
  Contact c;
  c.pixel = Eigen::Vector2d(17, 24);
  c.pixel_segment = Eigen::Vector4d(12, 29, 22, 29);
  Contact hub;
  hub.pixel = Eigen::Vector2d(17, 26);
  EXPECT_EQ(eval::contactObject(labels_, w_, h_, c, hub), 2);
  // A region of one pixel has no line: the side is seen from the contact pixel.
  c.pixel = Eigen::Vector2d(17, 29);
  c.pixel_segment = Eigen::Vector4d(17, 29, 17, 29);
  hub.pixel = Eigen::Vector2d(17, 20);
  EXPECT_EQ(eval::contactObject(labels_, w_, h_, c, hub), 2);
  hub.pixel = Eigen::Vector2d(17, 34);
  EXPECT_EQ(eval::contactObject(labels_, w_, h_, c, hub), 1);
}

TEST_F(Scoring, WidthOutsideTheGripperIsInvalid)
{
  EXPECT_EQ(eval::judge(labels_, w_, h_, grasp(10, 24, 0.09), gripper_).why,
            "width outside the gripper range");
  EXPECT_EQ(eval::judge(labels_, w_, h_, grasp(10, 24, 0.01), gripper_).why,
            "width outside the gripper range");
}

TEST_F(Scoring, ObjectWithoutValidGraspCountsAsMissed)
{
  const std::vector<Grasp> grasps = {grasp(10, 24), grasp(20, 40), grasp(35, 49, 0.2)};
  const eval::SceneScore s = eval::scoreScene(labels_, w_, h_, grasps, gripper_);
  EXPECT_EQ(s.objects, (std::vector<int>{2, 3}));
  EXPECT_EQ(s.detected, (std::vector<int>{2})); // object 3 only has invalid grasps
  EXPECT_EQ(s.grasps, 3u);
  EXPECT_EQ(s.valid, 1u);
  eval::Totals t;
  t.add(s);
  EXPECT_DOUBLE_EQ(t.objectsDetected(), 0.5);
  EXPECT_DOUBLE_EQ(t.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(t.graspsPerScene(), 3.0);
}

TEST_F(Scoring, MissReasonsGiveTheFurthestStageOfACandidateOnTheObject)
{
  auto pair = [](float u0, float u1, CandidateStage stage) {
    CandidateRecord c;
    c.stage = stage;
    c.pixel[0] = Eigen::Vector2f(u0, 20);
    c.pixel[1] = Eigen::Vector2f(u1, 20);
    return c;
  };
  // On object 3 (columns 35..49): one stopped at the interior, one at the collision
  // test; one from object 2 to object 3, and one from object 2 to the table, were kept
  // and count for neither.
  const std::vector<CandidateRecord> c = {
      pair(35, 49, CandidateStage::Interior), pair(36, 48, CandidateStage::Collision),
      pair(10, 49, CandidateStage::Kept), pair(24, 35, CandidateStage::Kept)};
  std::vector<eval::Miss> m = eval::missReasons(labels_, w_, h_, c, {});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].object, 2);
  EXPECT_EQ(m[0].stage, "no pair");
  EXPECT_EQ(m[1].object, 3);
  EXPECT_EQ(m[1].stage, "collision");
  // Detected objects are not missed.
  m = eval::missReasons(labels_, w_, h_, c, {3});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].object, 2);
  // A triple on object 2 (columns 10..24), its contacts facing their centre.
  CandidateRecord t;
  t.count = 3;
  t.stage = CandidateStage::Width;
  t.pixel = {Eigen::Vector2f(10, 20), Eigen::Vector2f(24, 14), Eigen::Vector2f(24, 26)};
  m = eval::missReasons(labels_, w_, h_, {t}, {3});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].stage, "width");
  // Image stages come first: a pair the image rejected as too far apart counts below
  // one that reached the contacts.
  m = eval::missReasons(labels_, w_, h_, {pair(11, 23, CandidateStage::ImageWidth)},
                        {3});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].stage, "image width");
  m = eval::missReasons(labels_, w_, h_,
                        {pair(12, 22, CandidateStage::ImageWidth),
                         pair(11, 23, CandidateStage::Contacts)},
                        {3});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].stage, "contacts");
}

TEST(ScoringCategories, FollowTheOsdNumbering)
{
  EXPECT_EQ(eval::mosdCategory("learn/learn16.pcd"), "boxes");
  EXPECT_EQ(eval::mosdCategory("learn17.pcd"), "stacked");
  EXPECT_EQ(eval::mosdCategory("learn32.pcd"), "occluded");
  EXPECT_EQ(eval::mosdCategory("learn44.pcd"), "cylindric");
  EXPECT_EQ(eval::mosdCategory("test/test43.pcd"), "mixed");
  EXPECT_EQ(eval::mosdCategory("test60.pcd"), "complex");
  EXPECT_EQ(eval::mosdCategory("scene.pcd"), "other");
}

// Unlabelled scoring: the regions standing on the support plane are the objects. On the
// README sample (five separate objects on a table, Kinect noise) each region is one
// object and each object one region; with no support there is nothing to score.
TEST(PseudoObjects, RegionsOnTheSupportAreTheObjects)
{
  const synth::Scene s =
      io::loadScene(test::sourceDir() + "/samples/scenes/table_mixed.yaml");
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(s, r, error)) << error;
  const eval::PseudoObjects p = eval::pseudoObjects(r.xyz, SceneParams{});
  ASSERT_TRUE(p.support_found);
  EXPECT_EQ(p.regions, static_cast<int>(s.objects.size()));
  // Each region lies on one true object (labels 20, 30, ... from the renderer).
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> overlap;
  std::size_t table_ok = 0, table_n = 0;
  for (std::size_t i = 0; i < p.labels.size(); ++i) {
    if (p.labels[i] >= 20)
      ++overlap[p.labels[i]][r.labels[i]];
    if (r.labels[i] == 1) {
      ++table_n;
      table_ok += p.labels[i] == 1;
    }
  }
  std::set<std::uint32_t> truths;
  for (const auto& [region, counts] : overlap) {
    std::size_t total = 0, best = 0;
    std::uint32_t best_label = 0;
    for (const auto& [truth, c] : counts) {
      total += c;
      if (c > best) {
        best = c;
        best_label = truth;
      }
    }
    EXPECT_GT(static_cast<double>(best) / total, 0.95) << "region " << region;
    EXPECT_GE(best_label, 20u);
    truths.insert(best_label);
  }
  EXPECT_EQ(truths.size(), s.objects.size());
  EXPECT_GT(static_cast<double>(table_ok) / table_n, 0.9);

  filters::OrganizedXYZ empty;
  empty.resize(64, 48);
  const eval::PseudoObjects none = eval::pseudoObjects(empty, SceneParams{});
  EXPECT_FALSE(none.support_found);
  EXPECT_EQ(none.regions, 0);
}
