// The planner on the shared mOSD scenes (skipped without ../shared/data): intrinsics
// recovery and METHOD.md's score — objects detected and precision — with a stated
// floor.
#include "test_util.h"

#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/profiles.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>

using namespace edgegrasp;

TEST(PlannerRealData, MosdIntrinsicsAreTheOpenNIDefault)
{
  const std::vector<std::string> files = test::mosdFiles();
  if (files.empty())
    GTEST_SKIP() << "../shared/data/mosd not found (set EDGEGRASP_DATA): skipped";
  for (std::size_t k = 0; k < files.size(); k += 10) {
    SCOPED_TRACE(files[k]);
    const io::Frame f = io::loadFrame(files[k]);
    IntrinsicsFit fit;
    std::string error;
    ASSERT_TRUE(estimateIntrinsics(f.xyz, fit, error)) << error;
    EXPECT_NEAR(fit.intrinsics.fx, 525.0, 1e-2);
    EXPECT_NEAR(fit.intrinsics.fy, 525.0, 1e-2);
    EXPECT_NEAR(fit.intrinsics.cx, 319.5, 1e-2);
    EXPECT_NEAR(fit.intrinsics.cy, 239.5, 1e-2);
    EXPECT_LT(fit.rms_px, 0.01);
  }
}

namespace {

/** Grasps with both contacts on the table (mOSD label 1), per gripper name. */
std::map<std::string, std::size_t> table_grasps;

eval::Totals
scoreMosd(const GripperProfile& gripper, bool print)
{
  const std::vector<std::string> files = test::mosdFiles();
  const GraspPlanner planner(PlannerParams{}, gripper);
  const CameraIntrinsics k = CameraIntrinsics::kinectV1();
  eval::Totals totals;
  std::vector<double> ms;
  std::size_t& on_table = table_grasps[gripper.name];
  on_table = 0;
  if (print)
    std::printf("[ table    ] %-10s %7s %6s %6s %8s %7s\n", "scene", "objects",
                "grasps", "valid", "detected", "ms");
  for (const std::string& path : files) {
    const io::Frame f = io::loadFrame(path);
    PlanResult r;
    std::string error;
    EXPECT_TRUE(planner.plan(f.xyz, &k, r, error)) << path << ": " << error;
    const eval::SceneScore s =
        eval::scoreScene(f.labels, f.xyz.width, f.xyz.height, r.grasps, gripper);
    totals.add(s);
    for (const eval::Verdict& v : s.verdicts)
      on_table += v.object[0] == 1 && v.object[1] == 1;
    ms.push_back(r.timing.total_ms);
    if (print)
      std::printf("[ table    ] %-10s %7zu %6zu %6zu %8zu %7.1f\n",
                  std::filesystem::path(path).stem().c_str(), s.objects.size(),
                  s.grasps, s.valid, s.detected.size(), r.timing.total_ms);
  }
  std::sort(ms.begin(), ms.end());
  std::printf(
      "[ metric   ] mOSD %zu scenes, gripper %s: objects detected %.1f %% (%zu/%zu), "
      "precision %.1f %% (%zu/%zu), %.2f grasps/scene, median %.1f ms/frame, %zu with "
      "both contacts on the table\n",
      totals.scenes, gripper.name.c_str(), 100 * totals.objectsDetected(),
      totals.detected, totals.objects, 100 * totals.precision(), totals.valid,
      totals.grasps, totals.graspsPerScene(), ms.empty() ? 0.0 : ms[ms.size() / 2],
      on_table);
  return totals;
}

} // namespace

TEST(PlannerRealData, MosdScoreMeetsTheStatedFloor)
{
  if (test::mosdFiles().empty())
    GTEST_SKIP() << "../shared/data/mosd not found (set EDGEGRASP_DATA): skipped";
  const eval::Totals baxter =
      scoreMosd(io::loadGripperProfile(test::sourceDir() +
                                       "/samples/grippers/baxter_parallel.yaml"),
                true);
  const eval::Totals robotiq = scoreMosd(
      io::loadGripperProfile(test::sourceDir() + "/samples/grippers/robotiq_2f85.yaml"),
      false);
  const eval::Totals free =
      scoreMosd(io::loadGripperProfile(test::sourceDir() +
                                       "/samples/grippers/unconstrained.yaml"),
                false);
  const eval::Totals three =
      scoreMosd(io::loadGripperProfile(test::sourceDir() +
                                       "/samples/grippers/three_finger_opposed.yaml"),
                false);
  // Measured when the floors were set (2026-12-25, interior lines ending on the
  // regions' pixels), objects detected and precision: Baxter 37.5 % and 100 % (most
  // mOSD objects are wider than its 7 cm; its 2 cm minimum opening takes no wall),
  // Robotiq 2F-85 58.6 % and 100 %, unconstrained 84.9 % and 99.4 % (ending on the
  // regions' chords 36.6 %, 56.9 %, 84.5 %; before rim pinches 55.6 % and 84.1 %;
  // before the pads' faces as rectangles and upright cans closed on their circle: 36.2
  // %, 56.0 %, 84.1 %). With the beneath check (2026-12-24: no jaw pressing up from
  // under a flat box on the table or the upper of two stacked ones) Baxter had 35.3 %;
  // before it 42.2 % and the Robotiq 59.5 %, 16 and 8 objects of them only by such
  // grasps. One object of margin under each measured count.
  EXPECT_GE(baxter.objectsDetected(), 0.370); // 87/232; 86 pass
  EXPECT_GE(baxter.precision(), 0.98);
  EXPECT_GE(robotiq.objectsDetected(), 0.581); // 136/232; 135 pass
  EXPECT_GE(robotiq.precision(), 0.98);
  EXPECT_GE(free.objectsDetected(), 0.844); // 197/232; 196 pass
  EXPECT_GE(free.precision(), 0.97);
  // Three fingers with a reach like the 2F-85's find at least as many objects (59.5 %
  // against 58.2 % at 100 % precision when this was set; 58.2 % against 56.0 % with the
  // beneath check).
  EXPECT_GE(three.detected, robotiq.detected);
  EXPECT_GE(three.precision(), 0.97);
  // The support plane: no grasp has both contacts on the table.
  for (const auto& kv : table_grasps)
    EXPECT_EQ(kv.second, 0u) << kv.first;
}
