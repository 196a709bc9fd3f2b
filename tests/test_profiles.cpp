// Strict reading of gripper, camera and scene files, and every shipped sample.
#include "test_util.h"

#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/benchmark_set.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

using namespace edgegrasp;
namespace fs = std::filesystem;

namespace {

class Profiles : public ::testing::Test {
protected:
  // The files a test writes go to one directory of this process, removed when the test
  // ends.
  const fs::path dir_ =
      fs::temp_directory_path() / ("edgegrasp_profiles_" + std::to_string(::getpid()));
  void
  TearDown() override
  {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string
  write(const std::string& name, const std::string& text)
  {
    fs::create_directories(dir_);
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // The message must name the file and the key.
  void
  expectError(const std::function<void()>& f, const std::string& file,
              const std::string& key, const std::string& what)
  {
    try {
      f();
      ADD_FAILURE() << "no error for " << file;
    } catch (const io::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file), std::string::npos) << m;
      EXPECT_NE(m.find(key), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  }
};

} // namespace

TEST_F(Profiles, EveryShippedGripperCameraAndSceneLoads)
{
  const std::string root = test::sourceDir() + "/samples";
  int n = 0;
  for (const auto& e : fs::directory_iterator(root + "/grippers")) {
    const GripperProfile g = io::loadGripperProfile(e.path().string());
    EXPECT_TRUE(g.validate().empty()) << e.path();
    ++n;
  }
  for (const auto& e : fs::directory_iterator(root + "/cameras")) {
    EXPECT_TRUE(io::loadCameraProfile(e.path().string()).validate().empty())
        << e.path();
    ++n;
  }
  // Every scene loads; the hand-written ones also render (the 48 benchmark scenes are
  // rendered by the benchmark and compared with their generator below).
  for (const auto& e : fs::recursive_directory_iterator(root + "/scenes")) {
    if (e.path().extension() != ".yaml")
      continue;
    const synth::Scene s = io::loadScene(e.path().string());
    EXPECT_TRUE(s.validate().empty()) << e.path();
    if (e.path().parent_path() == fs::path(root + "/scenes")) {
      synth::Rendering r;
      std::string error;
      EXPECT_TRUE(synth::render(s, r, error)) << e.path() << ": " << error;
    }
    ++n;
  }
  EXPECT_GE(n, 8);
  const GripperProfile baxter =
      io::loadGripperProfile(root + "/grippers/baxter_parallel.yaml");
  EXPECT_DOUBLE_EQ(baxter.min_opening_m, 0.02);
  EXPECT_DOUBLE_EQ(baxter.max_opening_m, 0.07);
  const GripperProfile robotiq =
      io::loadGripperProfile(root + "/grippers/robotiq_2f85.yaml");
  EXPECT_DOUBLE_EQ(robotiq.max_opening_m, 0.085);
  const GripperProfile free =
      io::loadGripperProfile(root + "/grippers/unconstrained.yaml");
  EXPECT_DOUBLE_EQ(free.max_opening_m, GripperProfile::unconstrained().max_opening_m);
  EXPECT_DOUBLE_EQ(free.finger_length_m,
                   GripperProfile::unconstrained().finger_length_m);
  const CameraIntrinsics one = io::loadCameraProfile(root + "/cameras/kinect_one.yaml");
  EXPECT_EQ(one.width, 512);
  EXPECT_DOUBLE_EQ(one.fx, 365.5);
}

TEST_F(Profiles, ShippedBenchmarkSetIsWhatTheGeneratorMakes)
{
  const auto set = synth::benchmarkSet();
  ASSERT_EQ(set.size(), 48u);
  std::size_t files = 0;
  for (const auto& e :
       fs::directory_iterator(test::sourceDir() + "/samples/scenes/bench"))
    files += e.path().extension() == ".yaml";
  EXPECT_EQ(files, set.size()); // regenerate with edgegrasp_synth --write-benchmark-set
  for (const auto& ns : set) {
    SCOPED_TRACE(ns.name);
    const synth::Scene s =
        io::loadScene(test::sourceDir() + "/samples/scenes/bench/" + ns.name + ".yaml");
    ASSERT_EQ(s.objects.size(), ns.scene.objects.size());
    EXPECT_EQ(s.noise.enabled, ns.scene.noise.enabled);
    EXPECT_EQ(s.camera.width, ns.scene.camera.width);
    EXPECT_LT((s.camera_position - ns.scene.camera_position).norm(), 1e-6);
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      EXPECT_LT((s.objects[k].center - ns.scene.objects[k].center).norm(), 1e-6);
      EXPECT_NEAR(s.objects[k].yaw_rad, ns.scene.objects[k].yaw_rad, 1e-6);
    }
  }
}

TEST_F(Profiles, UnknownKeyIsAnError)
{
  const std::string f =
      write("g1.yaml", "name: g\nmax_opening_m: 0.08\nmax_openning_m: 0.1\n");
  expectError([&] { io::loadGripperProfile(f); }, f, "max_openning_m", "unknown key");
}

TEST_F(Profiles, DuplicateKeyIsAnError)
{
  const std::string f =
      write("g2.yaml", "name: g\nmax_opening_m: 0.08\nmax_opening_m: 0.09\n");
  expectError([&] { io::loadGripperProfile(f); }, f, "max_opening_m", "duplicate");
}

TEST_F(Profiles, WrongTypeIsAnError)
{
  const std::string f = write("g3.yaml", "name: g\nfinger_width_m: wide\n");
  expectError([&] { io::loadGripperProfile(f); }, f, "finger_width_m",
              "expected a number");
}

TEST_F(Profiles, OutOfRangeValueIsAnError)
{
  const std::string f = write("g4.yaml", "name: g\nfriction_coefficient: 12\n");
  expectError([&] { io::loadGripperProfile(f); }, f, "friction_coefficient",
              "[0.01, 5]");
}

TEST_F(Profiles, MissingNameAndBrokenYamlAreErrors)
{
  const std::string f = write("g5.yaml", "max_opening_m: 0.08\n");
  expectError([&] { io::loadGripperProfile(f); }, f, "name", "missing");
  const std::string b = write("g6.yaml", "name: [unclosed\n");
  expectError([&] { io::loadGripperProfile(b); }, b, "line", "invalid YAML");
  expectError([&] { io::loadGripperProfile("/nonexistent/g.yaml"); },
              "/nonexistent/g.yaml", "", "no such file");
}

TEST_F(Profiles, InconsistentGripperIsAnError)
{
  const std::string f =
      write("g7.yaml", "name: g\nmin_opening_m: 0.05\nmax_opening_m: 0.05\n");
  expectError([&] { io::loadGripperProfile(f); }, f, "", "must exceed min_opening_m");
}

TEST_F(Profiles, CameraNeedsAllIntrinsicsOrAPreset)
{
  const std::string f = write("c1.yaml", "name: c\nwidth: 640\nheight: 480\nfx: 525\n");
  expectError([&] { io::loadCameraProfile(f); }, f, "fy", "missing");
  const std::string p = write("c2.yaml", "name: c\npreset: kinect_v3\n");
  expectError([&] { io::loadCameraProfile(p); }, p, "preset",
              "kinect_v1 or kinect_one");
}

TEST_F(Profiles, SceneErrorsNameTheObjectKey)
{
  const std::string f = write(
      "s1.yaml", "camera: {preset: kinect_v1}\n"
                 "camera_pose: {position: [0, -0.5, 0.6], look_at: [0, 0, 0]}\n"
                 "objects:\n  - {type: box, center: [0, 0, 0.05], size: [0.1, 0.1]}\n");
  expectError([&] { io::loadScene(f); }, f, "objects[0].size", "3 numbers");
  const std::string g =
      write("s2.yaml", "camera: {preset: kinect_v1}\n"
                       "camera_pose: {position: [0, -0.5, 0.6], look_at: [0, 0, 0]}\n"
                       "objects:\n  - {type: cone, center: [0, 0, 0.05]}\n");
  expectError([&] { io::loadScene(g); }, g, "objects[0].type",
              "box, cylinder or sphere");
}

// Hostile-input rows 10, 11 and 17: every YAML problem is an InputError naming the file
// and the line or key.
TEST_F(Profiles, NonScalarKeysSecondDocumentsAndFoldersAreNamed)
{
  expectError([&] { io::loadGripperProfile(write("k.yaml", "name: g\n[a, b]: 1\n")); },
              "k.yaml", "line 2", "a key that is a sequence; keys are plain names");
  expectError([&] { io::loadGripperProfile(write("k2.yaml", "name: g\n{a: 1}: 1\n")); },
              "k2.yaml", "line 2", "a key that is a mapping");
  expectError(
      [&] {
        io::loadCameraProfile(
            write("d.yaml", "name: c\npreset: kinect_v1\n---\nname: x\n"));
      },
      "d.yaml", "line 3", "a second YAML document");
  const fs::path dir =
      fs::temp_directory_path() /
      ("edgegrasp_profiles_dir_" + std::to_string(::getpid()) + ".yaml");
  fs::create_directories(dir);
  expectError([&] { io::loadGripperProfile(dir.string()); }, dir.string(), "",
              "is a directory");
  fs::remove(dir);
  expectError(
      [&] {
        io::loadCameraProfile(
            write("pf.yaml", "name: c\npreset: kinect_v1\nfx: 500\n"));
      },
      "pf.yaml", "key 'preset'", "and key 'fx' conflict");
  expectError([&] { io::parseScene("s.yaml", "camera: {preset: kinect_v1, cx: 3}\n"); },
              "s.yaml", "key 'camera.preset'", "and key 'cx' conflict");
  // A mistyped required key is named as the unknown key it is, not as the one missing.
  expectError(
      [&] {
        io::parseScene("s.yaml",
                       "camera: {preset: kinect_v1}\n"
                       "camera_pose: {position: [0, 0, 1], look_at: [0, 0, 0]}\n"
                       "objects:\n  - {type: box, center: [0, 0, 0.05], "
                       "sise: [0.05, 0.05, 0.1]}\n");
      },
      "s.yaml", "key 'objects[0].sise'", "unknown key (did you mean 'size'?)");
  // Line numbers reach nested keys too.
  expectError(
      [&] { io::parseGripperProfile("g.yaml", "name: g\n\nmax_opening_m: x\n"); },
      "g.yaml", "line 3, key 'max_opening_m'", "expected a number");
}

// Found by fuzzing: yaml-cpp's multi-document loader allocates without end on a stray
// ',' line (24 GB before the OOM killer); one document is read, and fast.
TEST_F(Profiles, StrayFlowEntryLineIsAnErrorNotAnEndlessAllocation)
{
  expectError([&] { io::parseGripperProfile("c.yaml", ",\n"); }, "c.yaml", "",
              "expected a YAML mapping");
  expectError(
      [&] {
        io::parseGripperProfile("c.yaml", "# a comment\n, 22 mm pads.\nname: g\n");
      },
      "c.yaml", "", "");
}

// Row 16: camera profiles are range-checked.
TEST_F(Profiles, ImplausibleCameraProfilesAreRefused)
{
  const std::string base = "name: c\nwidth: 640\nheight: 480\nfy: 525\ncy: 239.5\n";
  expectError([&] { io::parseCameraProfile("c.yaml", base + "fx: 525\ncx: 5000\n"); },
              "c.yaml", "", "principal point (cx 5000, cy 239.5) lies outside");
  expectError([&] { io::parseCameraProfile("c.yaml", base + "fx: 1.75\ncx: 320\n"); },
              "c.yaml", "", "fx / fy is");
  EXPECT_NO_THROW(io::parseCameraProfile("c.yaml", base + "fx: 525\ncx: 319.5\n"));
}

// Random edits of a good profile and scene: a result or an InputError, nothing else.
TEST_F(Profiles, MutatedYamlLoadsOrFailsCleanly)
{
  const std::string root = test::sourceDir() + "/samples";
  std::string texts[2];
  for (int k = 0; k < 2; ++k) {
    std::ifstream in(k == 0 ? root + "/grippers/robotiq_2f85.yaml"
                            : root + "/scenes/table_mixed.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    texts[k] = ss.str();
  }
  std::mt19937 rng(11);
  const char alphabet[] = "[]{}:,-?&*!|>'\"#%@` \n\t0.5e-x";
  int refused = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = texts[i % 2];
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e)
      t[rng() % t.size()] = alphabet[rng() % (sizeof(alphabet) - 1)];
    try {
      if (i % 2 == 0)
        io::parseGripperProfile("m.yaml", t);
      else
        io::parseScene("m.yaml", t);
    } catch (const io::InputError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("m.yaml"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, 300);
}

// From a red-team pass: content on the '---' line is a document of its own, and a
// duplicate key is named at its second occurrence.
TEST_F(Profiles, SecondDocumentOnItsMarkerLineAndDuplicateLines)
{
  expectError(
      [&] {
        io::parseGripperProfile("m.yaml",
                                "--- {name: g1}\n--- {name: x, max_opening_m: 1}\n");
      },
      "m.yaml", "line 2", "a second YAML document");
  EXPECT_NO_THROW(io::parseGripperProfile("m.yaml", "--- {name: g1}\n"));
  expectError([&] { io::parseGripperProfile("m.yaml", "\"name\": x\nname: y\n"); },
              "m.yaml", "line 2, key 'name'", "duplicate key");
}

// The camera profile edgegrasp writes (edgegrasp_live --record) reads back to the same
// camera: every shipped profile, a recovered one without a sensor, and sensors that are
// not presets.
TEST_F(Profiles, WrittenCameraProfilesReadBackToTheSameCamera)
{
  std::vector<CameraIntrinsics> cams;
  for (const auto& e : std::filesystem::directory_iterator(
           std::string(EDGEGRASP_SOURCE_DIR) + "/samples/cameras"))
    cams.push_back(io::loadCameraProfile(e.path().string()));
  ASSERT_GE(cams.size(), 5u);
  CameraIntrinsics odd;
  odd.width = 512;
  odd.height = 424;
  odd.fx = 365.4561234;
  odd.fy = 365.1234567;
  odd.cx = 256.1209876;
  odd.cy = 205.3951234;
  odd.depth_unit_m = 0.0002;
  cams.push_back(odd);
  odd.sensor = SensorModel::kinectOne();
  odd.sensor.tof_sigma_m = 0.002; // no longer the preset: written with its parameters
  cams.push_back(odd);
  odd.sensor = SensorModel::realsenseD435();
  odd.sensor.correlation_px = 5;
  cams.push_back(odd);
  for (const CameraIntrinsics& k : cams) {
    const std::string text = io::cameraProfileText(k, "recorded", "a comment");
    const CameraIntrinsics b = io::parseCameraProfile("written.yaml", text);
    EXPECT_EQ(b.width, k.width) << text;
    EXPECT_EQ(b.height, k.height) << text;
    EXPECT_NEAR(b.fx, k.fx, 1e-7) << text;
    EXPECT_NEAR(b.fy, k.fy, 1e-7) << text;
    EXPECT_NEAR(b.cx, k.cx, 1e-7) << text;
    EXPECT_NEAR(b.cy, k.cy, 1e-7) << text;
    EXPECT_EQ(b.depth_unit_m, k.depth_unit_m) << text;
    EXPECT_EQ(b.sensor.kind, k.sensor.kind) << text;
    // A preset is written by name; any other sensor by kind, which then names it.
    const bool by_name = text.find("preset:") != std::string::npos ||
                         k.sensor.kind == SensorModel::Kind::Unspecified;
    EXPECT_EQ(b.sensor.name,
              by_name ? k.sensor.name : SensorModel::kindName(k.sensor.kind))
        << text;
    EXPECT_NEAR(b.sensor.focal_px, k.sensor.focal_px, 1e-9) << text;
    EXPECT_NEAR(b.sensor.disparity_sigma_px, k.sensor.disparity_sigma_px, 1e-12)
        << text;
    EXPECT_NEAR(b.sensor.disparity_step_px, k.sensor.disparity_step_px, 1e-12) << text;
    EXPECT_NEAR(b.sensor.tof_sigma_quad_m, k.sensor.tof_sigma_quad_m, 1e-12) << text;
    EXPECT_NEAR(b.sensor.min_range_m, k.sensor.min_range_m, 1e-12) << text;
    EXPECT_NEAR(b.sensor.tof_sigma_m, k.sensor.tof_sigma_m, 1e-12) << text;
    EXPECT_NEAR(b.sensor.baseline_m, k.sensor.baseline_m, 1e-12) << text;
    EXPECT_NEAR(b.sensor.correlation_px, k.sensor.correlation_px, 1e-12) << text;
    EXPECT_NEAR(b.sensor.max_range_m, k.sensor.max_range_m, 1e-12) << text;
  }
}
