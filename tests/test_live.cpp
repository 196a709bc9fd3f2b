// The live capture app, driven by its replay source with recorded and generated frames
// (the same one-frame slot as the camera), plus the no-device and hardware paths.
#include "process_fixture.h"
#include "test_util.h"

#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/kinect2_grabber.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pcl/io/openni2_grabber.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using edgegrasp::test::app;
using edgegrasp::test::slurp;

class Live : public edgegrasp::test::ProcessTest {
protected:
  // JSON lines of a headless run; the last one is the summary.
  std::vector<json>
  lines(const std::string& file)
  {
    std::vector<json> out;
    std::ifstream in(file);
    std::string l;
    while (std::getline(in, l))
      out.push_back(json::parse(l));
    return out;
  }
  // A generated sequence: a box seen from above under three noise seeds, then a frame
  // with no depth at all.
  std::string
  generatedSequence()
  {
    fs::create_directories(path("seq"));
    for (int k = 0; k < 3; ++k) {
      edgegrasp::synth::Scene s = edgegrasp::test::boxScene(false, 0.05, 10.0 * k);
      s.noise.enabled = true;
      s.noise.seed = static_cast<std::uint32_t>(k + 1);
      edgegrasp::synth::Rendering r;
      std::string error;
      EXPECT_TRUE(edgegrasp::synth::render(s, r, error)) << error;
      edgegrasp::io::saveOrganized(r.xyz, nullptr,
                                   path("seq/frame" + std::to_string(k) + ".pcd"));
    }
    edgegrasp::filters::OrganizedXYZ empty;
    empty.resize(640, 480);
    edgegrasp::io::saveOrganized(empty, nullptr, path("seq/frame3.pcd"));
    return path("seq");
  }
  // Every frame processed or dropped, one line per processed frame, selections matching
  // the pcd app on the same file.
  void
  checkReplay(const std::vector<json>& ls, std::size_t frames,
              const std::string& pcd_args = "")
  {
    ASSERT_FALSE(ls.empty());
    const json& summary = ls.back().at("summary");
    const std::size_t processed = summary.at("processed"),
                      dropped = summary.at("dropped");
    EXPECT_EQ(summary.at("captured").get<std::size_t>(), frames);
    EXPECT_EQ(processed + dropped, frames);
    EXPECT_EQ(ls.size() - 1, processed);
    std::size_t compared = 0;
    for (std::size_t k = 0; k + 1 < ls.size(); ++k) {
      const json& l = ls[k];
      if (l.at("selected").is_null())
        continue;
      const std::string src = l.at("source");
      const std::string out = path("pcd" + std::to_string(k) + ".json");
      ASSERT_EQ(run(app("edgegrasp_pcd") + " " + src + " -o " + out + pcd_args), 0)
          << err_;
      const json ref = json::parse(slurp(out));
      ASSERT_FALSE(ref.at("grasps").empty());
      // One schema: the line is the pcd document (its best --top grasps) plus the
      // stream's keys.
      EXPECT_EQ(l.at("schema"), ref.at("schema"));
      for (const auto& kv : ref.items())
        EXPECT_TRUE(l.contains(kv.key())) << kv.key();
      EXPECT_EQ(l.at("grasps_found"), ref.at("stats").at("grasps"));
      EXPECT_EQ(l.at("grasps")[0].at("position"), ref.at("grasps")[0].at("position"));
      EXPECT_EQ(l.at("selected").at("position"), ref.at("grasps")[0].at("position"))
          << src;
      EXPECT_EQ(l.at("selected").at("orientation_xyzw"),
                ref.at("grasps")[0].at("orientation_xyzw"));
      ++compared;
    }
    EXPECT_GT(compared, 0u);
  }
};

} // namespace

TEST_F(Live, ReplaysTheRecordedPclFrames)
{
  const std::string d = edgegrasp::test::sharedDataDir();
  if (d.empty())
    GTEST_SKIP() << "../shared/data not found: recorded-frame replay skipped";
  ASSERT_EQ(run(app("edgegrasp_live") + " --replay " + d +
                "/pcl_test/grabber_sequences/pcd --fps 4 --headless --lines " +
                path("l.jsonl") + " -o " + path("chosen.json")),
            0)
      << err_;
  checkReplay(lines(path("l.jsonl")), 3);
  const json chosen = json::parse(slurp(path("chosen.json")));
  EXPECT_EQ(chosen.at("schema"), "edgegrasp.grasps/1");
  EXPECT_EQ(chosen.at("grasps").size(), 1u);
}

TEST_F(Live, ReplaysAGeneratedSequenceIncludingAnEmptyFrame)
{
  const std::string seq = generatedSequence();
  ASSERT_EQ(run(app("edgegrasp_live") + " --replay " + seq +
                " --fps 4 --headless --lines " + path("l.jsonl") + " --select-rank 1"),
            0)
      << err_;
  const std::vector<json> ls = lines(path("l.jsonl"));
  checkReplay(ls, 4);
  // The frame without depth is processed like any other: no grasp, with a reason.
  bool empty_seen = false;
  for (const json& l : ls)
    if (l.contains("source") &&
        l.at("source").get<std::string>().find("frame3") != std::string::npos) {
      empty_seen = true;
      EXPECT_TRUE(l.at("grasps").empty());
      EXPECT_EQ(l.at("grasps_found"), 0);
      EXPECT_FALSE(l.at("reason").get<std::string>().empty());
    }
  EXPECT_TRUE(empty_seen);
}

// A folder of depth images (the RGB-D datasets' format) replays with the camera
// profile; without one the depth images are not frames, and the error says so.
TEST_F(Live, ReplaysDepthImagesWithACameraProfile)
{
  std::filesystem::create_directories(path("rgbd"));
  const std::string scene =
      std::string(EDGEGRASP_SOURCE_DIR) + "/samples/scenes/table_mixed.yaml";
  for (const char* name : {"0001-depth.png", "0002-depth.tif"})
    ASSERT_EQ(run(app("edgegrasp_synth") + " " + scene + " -o " + path("t.pcd") +
                  " --depth-image " + path(std::string("rgbd/") + name) +
                  " --camera-profile " + path("cam.yaml")),
              0)
        << err_;
  ASSERT_EQ(run(app("edgegrasp_live") + " --replay " + path("rgbd") + " --camera " +
                path("cam.yaml") + " --fps 4 --headless --lines " + path("l.jsonl")),
            0)
      << err_;
  const std::vector<json> ls = lines(path("l.jsonl"));
  std::size_t frames = 0;
  for (const json& l : ls)
    if (l.contains("frame")) {
      ++frames;
      EXPECT_GE(l.at("grasps").size(), 3u) << l.at("source");
    }
  EXPECT_EQ(frames, 2u);
  EXPECT_EQ(run(app("edgegrasp_live") + " --replay " + path("rgbd") + " --headless"),
            1);
  EXPECT_NE(err_.find("depth images need --camera"), std::string::npos) << err_;
}

// A corrupt frame in the middle of a replay is reported by name and skipped; the later
// frames keep their own file names and the replay ends (exit 1: not every frame
// loaded).
TEST_F(Live, CorruptFrameIsReportedSkippedAndTheReplayEnds)
{
  const std::string seq = generatedSequence();
  std::string bad = slurp(path("seq/frame1.pcd"));
  bad = bad.substr(0, bad.find("DATA")) + "DATA binary_compressed\n" +
        std::string("\x20\x00\x00\x00\x00\xb0\x04\x00garbage", 15);
  std::ofstream(path("seq/frame1b.pcd"), std::ios::binary) << bad;
  EXPECT_EQ(run("timeout 60 " + app("edgegrasp_live") + " --replay " + seq +
                " --fps 8 --headless --lines " + path("l.jsonl")),
            1)
      << err_;
  EXPECT_NE(err_.find("replay frame 3 of 5 skipped: " + path("seq/frame1b.pcd")),
            std::string::npos)
      << err_;
  EXPECT_EQ(err_.find("stalled"), std::string::npos) << err_;
  const std::vector<json> ls = lines(path("l.jsonl"));
  checkReplay(ls, 4);
  EXPECT_EQ(ls.back().at("summary").at("unreadable_frames"), 1);
  for (const json& l : ls) {
    if (l.contains("source")) {
      EXPECT_EQ(l.at("source").get<std::string>().find("frame1b"), std::string::npos);
    }
  }
}

// Headless without --lines and -o: stdout is the JSON-lines stream, and the chosen
// grasp is one more line in it, not a pretty-printed document.
TEST_F(Live, HeadlessStdoutStaysJsonLines)
{
  const std::string seq = generatedSequence();
  ASSERT_EQ(run(app("edgegrasp_live") + " --replay " + seq + " --fps 8 --headless"), 0)
      << err_;
  std::istringstream in(out_);
  std::string l;
  int chosen = 0, n = 0;
  while (std::getline(in, l)) {
    const json j = json::parse(l); // throws on a line that is not one JSON document
    chosen += j.contains("chosen");
    ++n;
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_GE(n, 3);
}

TEST_F(Live, SlowPlannerDropsFramesAndKeepsMemoryBounded)
{
  const std::string seq = generatedSequence();
  ASSERT_EQ(run(app("edgegrasp_live") + " --replay " + seq +
                " --loop --fps 60 --slow-ms 150 --duration 3 --headless --lines " +
                path("l.jsonl")),
            0)
      << err_;
  const json summary = lines(path("l.jsonl")).back().at("summary");
  const std::size_t captured = summary.at("captured"),
                    processed = summary.at("processed"),
                    dropped = summary.at("dropped");
  EXPECT_GT(dropped, 0u);
  EXPECT_GE(processed, 2u); // a few, even in the slow sanitizer build
  // At most the frame in hand when the run stopped is neither processed nor dropped.
  EXPECT_LE(captured - processed - dropped, 1u);
  EXPECT_LT(summary.at("peak_rss_mb").get<double>(), 600.0);
}

TEST_F(Live, StalledSourceIsReportedAndEndsCleanlyWhenAsked)
{
  const std::string seq = generatedSequence();
  fs::remove(path("seq/frame1.pcd"));
  fs::remove(path("seq/frame2.pcd"));
  fs::remove(path("seq/frame3.pcd"));
  // One frame every 10 s: after the first, nothing arrives within the 1 s stall
  // timeout.
  EXPECT_EQ(
      run(app("edgegrasp_live") + " --replay " + seq +
          " --loop --fps 0.1 --stall-timeout 1 --exit-on-stall --headless --lines " +
          path("l.jsonl")),
      4);
  EXPECT_NE(err_.find("the source stalled, exiting"), std::string::npos) << err_;
  EXPECT_TRUE(lines(path("l.jsonl")).back().contains("summary"));
}

TEST_F(Live, InterruptStopsCleanlyWithACompleteOutputFile)
{
  const std::string seq = generatedSequence();
  EXPECT_EQ(run("timeout --preserve-status -s INT 3 " + app("edgegrasp_live") +
                " --replay " + seq + " --loop --fps 10 --headless --lines " +
                path("l.jsonl") + " -o " + path("chosen.json")),
            130)
      << err_;
  const json summary = lines(path("l.jsonl")).back().at("summary");
  EXPECT_TRUE(summary.at("interrupted").get<bool>());
  const json chosen = json::parse(slurp(path("chosen.json"))); // complete, parseable
  EXPECT_EQ(chosen.at("grasps").size(), 1u);
}

TEST_F(Live, WithoutACameraTheLiveModeSaysNoDevice)
{
  try {
    pcl::io::OpenNI2Grabber probe("");
    GTEST_SKIP()
        << "an OpenNI2 device is connected; the no-device path cannot be tested";
  } catch (const std::exception&) {
  }
  EXPECT_EQ(run(app("edgegrasp_live") + " --live --headless"), 3);
  EXPECT_NE(err_.find("no device"), std::string::npos) << err_;
  EXPECT_EQ(run(app("edgegrasp_live") + " --device '#2' --headless"), 3);
  EXPECT_NE(err_.find("no device '#2'"), std::string::npos) << err_;
}

TEST_F(Live, RealDeviceStreams)
{
  try {
    pcl::io::OpenNI2Grabber probe("");
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no OpenNI2 device connected (" << e.what() << ")";
  }
  ASSERT_EQ(run(app("edgegrasp_live") + " --live --headless --duration 3 --lines " +
                path("l.jsonl")),
            0)
      << err_;
  EXPECT_GT(
      lines(path("l.jsonl")).back().at("summary").at("captured").get<std::size_t>(),
      0u);
}

TEST_F(Live, BadArgumentsGiveOneLine)
{
  EXPECT_EQ(run(app("edgegrasp_live") + " --replay " + path("none") + " --headless"),
            1);
  EXPECT_NE(err_.find("none: no such file"), std::string::npos) << err_;
  // Mistakes of the command line itself exit 2, like parse errors, in one line.
  for (const char* fps : {"0", "-1", "inf"}) {
    EXPECT_EQ(run(app("edgegrasp_live") + " --replay " + path("x") + " --fps " + fps +
                  " --headless"),
              2)
        << fps;
    EXPECT_NE(err_.find("--fps: expected a number > 0"), std::string::npos) << err_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
  }
  EXPECT_EQ(run(app("edgegrasp_live") + " --headless"), 2);
  EXPECT_NE(err_.find("give a source"), std::string::npos) << err_;
  EXPECT_EQ(run("env -u DISPLAY " + app("edgegrasp_live") + " --replay " + path("x")),
            1);
  EXPECT_NE(err_.find("no display available"), std::string::npos) << err_;
}

// Hostile outputs of the live app, refused before the session starts.
TEST_F(Live, RefusesSpecialOutputsBeforeTheSession)
{
  const std::string pcd = sample();
  ASSERT_EQ(::mkfifo(path("lines.fifo").c_str(), 0600), 0);
  EXPECT_EQ(run("timeout 20 " + app("edgegrasp_live") + " --replay " + pcd +
                " --headless --lines " + path("lines.fifo")),
            1);
  expectOneLineError("--lines " + path("lines.fifo") + ": is a device, FIFO or socket");
  fs::create_directories(path("chosen.json"));
  EXPECT_EQ(run("timeout 20 " + app("edgegrasp_live") + " --replay " + pcd +
                " --headless --lines " + path("l.jsonl") + " -o " +
                path("chosen.json")),
            1);
  expectOneLineError("-o " + path("chosen.json") + ": is a directory");
  EXPECT_FALSE(fs::exists(path("l.jsonl")));
  // A FIFO named directly as a replay frame is skipped in its turn; the replay ends.
  ASSERT_EQ(::mkfifo(path("frame.pcd").c_str(), 0600), 0);
  EXPECT_EQ(run("timeout 20 " + app("edgegrasp_live") + " --replay " + pcd + " " +
                path("frame.pcd") + " --fps 8 --headless --lines " + path("l2.jsonl")),
            1);
  EXPECT_NE(err_.find("frame.pcd: not a regular file"), std::string::npos) << err_;
  EXPECT_NE(slurp(path("l2.jsonl")).find("\"summary\""), std::string::npos);
}

// --record keeps every captured frame, point for point, with the camera it was taken
// with; the folder replays (camera.yaml picked up) to the grasps edgegrasp_pcd finds on
// the recorded files.
TEST_F(Live, RecordedSessionReplaysToTheSameGrasps)
{
  const std::string seq = generatedSequence();
  const std::string cam =
      std::string(EDGEGRASP_SOURCE_DIR) + "/samples/cameras/kinect_v1.yaml";
  ASSERT_EQ(run("timeout 120 " + app("edgegrasp_live") + " --replay " + seq +
                " --fps 3 --headless --lines " + path("l.jsonl") + " --camera " + cam +
                " --record " + path("rec")),
            0)
      << err_;
  EXPECT_NE(err_.find("recorded 4 frames into " + path("rec")), std::string::npos)
      << err_;
  const json summary = lines(path("l.jsonl")).back().at("summary");
  EXPECT_EQ(summary.at("recorded").at("frames"), 4);
  EXPECT_EQ(summary.at("recorded").at("failed"), 0);
  // The frames, in capture order, equal their sources (NaN where they have NaN).
  for (int k = 0; k < 4; ++k) {
    const auto a =
        edgegrasp::io::loadFrame(path("seq/frame" + std::to_string(k) + ".pcd"));
    const auto b = edgegrasp::io::loadFrame(
        path("rec/frame_00000" + std::to_string(k + 1) + ".pcd"));
    ASSERT_EQ(a.xyz.size(), b.xyz.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.xyz.size(); ++i)
      differ += !(a.xyz.z[i] == b.xyz.z[i] ||
                  (std::isnan(a.xyz.z[i]) && std::isnan(b.xyz.z[i]))) ||
                !(a.xyz.x[i] == b.xyz.x[i] ||
                  (std::isnan(a.xyz.x[i]) && std::isnan(b.xyz.x[i])));
    EXPECT_EQ(differ, 0u) << "frame " << k;
    EXPECT_NE(slurp(path("rec/frame_00000" + std::to_string(k + 1) + ".pcd"))
                  .find("DATA binary_compressed"),
              std::string::npos);
  }
  const edgegrasp::CameraIntrinsics k =
      edgegrasp::io::loadCameraProfile(path("rec/camera.yaml"));
  const edgegrasp::CameraIntrinsics ref = edgegrasp::io::loadCameraProfile(cam);
  EXPECT_EQ(k.width, ref.width);
  EXPECT_EQ(k.fx, ref.fx);
  EXPECT_EQ(k.cx, ref.cx);
  EXPECT_EQ(k.cy, ref.cy);
  EXPECT_EQ(k.sensor.name, ref.sensor.name);
  // A temp an interrupted write would leave is no frame of the recording.
  std::ofstream(path("rec/.frame_000005.tmp0123456789abcdef.pcd")) << "partial";
  // Replay of the recording: its camera.yaml is used, and the grasps are
  // edgegrasp_pcd's.
  ASSERT_EQ(run("timeout 120 " + app("edgegrasp_live") + " --replay " + path("rec") +
                " --fps 4 --headless --lines " + path("r.jsonl")),
            0)
      << err_;
  EXPECT_NE(err_.find("camera: " + path("rec") + "/camera.yaml"), std::string::npos)
      << err_;
  checkReplay(lines(path("r.jsonl")), 4, " --camera " + path("rec/camera.yaml"));
}

// Without a camera profile the recording's camera.yaml holds the intrinsics recovered
// from the first frame that allows a fit (not the stand-in defaults of an empty one);
// --record-max bounds the count, and a folder holding a recording is refused.
TEST_F(Live, RecordingIsBoundedAndNeverMixesSessions)
{
  // An empty frame first, then a box seen by a camera unlike Kinect v1's defaults.
  fs::create_directories(path("seq"));
  edgegrasp::filters::OrganizedXYZ empty;
  empty.resize(560, 420);
  edgegrasp::io::saveOrganized(empty, nullptr, path("seq/a.pcd"));
  edgegrasp::synth::Scene s = edgegrasp::test::boxScene(false, 0.05, 0.0);
  s.camera.width = 560;
  s.camera.height = 420;
  s.camera.fx = s.camera.fy = 470.0;
  s.camera.cx = 281.25;
  s.camera.cy = 205.5;
  edgegrasp::synth::Rendering r;
  std::string error;
  ASSERT_TRUE(edgegrasp::synth::render(s, r, error)) << error;
  edgegrasp::io::saveOrganized(r.xyz, nullptr, path("seq/b.pcd"));
  const std::string seq = path("seq");
  ASSERT_EQ(run("timeout 120 " + app("edgegrasp_live") + " --replay " + seq +
                " --loop --fps 10 --duration 3 --record-max 3 --headless --lines " +
                path("l.jsonl") + " --record " + path("rec")),
            0)
      << err_;
  std::size_t pcds = 0;
  for (const auto& e : fs::directory_iterator(path("rec")))
    pcds += e.path().extension() == ".pcd";
  EXPECT_EQ(pcds, 3u);
  const edgegrasp::CameraIntrinsics k =
      edgegrasp::io::loadCameraProfile(path("rec/camera.yaml"));
  EXPECT_EQ(k.width, 560);
  EXPECT_NEAR(k.fx, 470.0, 0.01); // the box frame's camera
  EXPECT_NEAR(k.cx, 281.25, 0.01);
  EXPECT_NEAR(k.cy, 205.5, 0.01);
  EXPECT_NE(slurp(path("rec/camera.yaml")).find("recovered from frame"),
            std::string::npos);

  EXPECT_EQ(run(app("edgegrasp_live") + " --replay " + seq + " --headless --lines " +
                path("l2.jsonl") + " --record " + path("rec")),
            1);
  expectOneLineError(path("rec") + ": already holds a recording");
  EXPECT_FALSE(fs::exists(path("l2.jsonl")));
  std::ofstream(path("file")) << "x";
  EXPECT_EQ(run(app("edgegrasp_live") + " --replay " + seq + " --headless --record " +
                path("file")),
            1);
  expectOneLineError(path("file") + ": --record expects a folder");
  EXPECT_EQ(run(app("edgegrasp_live") + " --replay " + seq + " --headless --record " +
                path("r2") + " --record-fps -1"),
            1);
  expectOneLineError("--record-fps must be >= 0");
}

// Options that contradict --kinect2, refused in one line whether or not the build has
// libfreenect2.
TEST_F(Live, Kinect2RefusesAnotherCameraProfile)
{
  EXPECT_EQ(run(app("edgegrasp_live") + " --kinect2 --headless --camera " +
                std::string(EDGEGRASP_SOURCE_DIR) + "/samples/cameras/kinect_one.yaml"),
            1);
  expectOneLineError("--kinect2");
  // Options that exclude each other are usage errors: exit 2, one line.
  EXPECT_EQ(run(app("edgegrasp_live") + " --kinect2 --live --headless"), 2);
  expectOneLineError("excludes");
  EXPECT_EQ(
      run(app("edgegrasp_live") + " --mirrored --replay " + path("x") + " --headless"),
      2);
}

// --kinect2 without a device: our one line ends stderr (libfreenect2 may log its own
// errors before it), nothing on stdout (its log goes to stderr), exit 3; in a build
// without libfreenect2, one line saying so.
TEST_F(Live, Kinect2WithoutADeviceSaysSoInOneLine)
{
  if (!edgegrasp::io::Kinect2Grabber::available()) {
    EXPECT_EQ(run(app("edgegrasp_live") + " --kinect2 --headless"), 1);
    expectOneLineError("built without Kinect One support");
    return;
  }
  try {
    edgegrasp::io::Kinect2Grabber probe({});
    GTEST_SKIP() << "a Kinect One is connected; the no-device path cannot be tested";
  } catch (const edgegrasp::io::Kinect2Error& e) {
    EXPECT_NE(std::string(e.what()).find("no Kinect One found"), std::string::npos)
        << e.what();
  }
  const auto lastLine = [this] {
    std::string e = err_;
    while (!e.empty() && e.back() == '\n')
      e.pop_back();
    const std::size_t nl = e.rfind('\n');
    return nl == std::string::npos ? e : e.substr(nl + 1);
  };
  EXPECT_EQ(run("timeout 60 " + app("edgegrasp_live") + " --kinect2 --headless"), 3);
  EXPECT_NE(lastLine().find("edgegrasp_live: no Kinect One found"), std::string::npos)
      << err_;
  EXPECT_TRUE(out_.empty()) << out_;
  EXPECT_EQ(run("timeout 60 " + app("edgegrasp_live") +
                " --kinect2 0123456789 --headless --record " + path("rec")),
            3);
  EXPECT_NE(lastLine().find("edgegrasp_live: no Kinect One found"), std::string::npos)
      << err_;
  EXPECT_FALSE(fs::exists(path("rec"))); // nothing recorded, no folder left
  EXPECT_EQ(
      run(app("edgegrasp_live") + " --kinect2 --kinect2-pipeline vulkan --headless"),
      1);
  expectOneLineError("--kinect2-pipeline: expected cpu, opengl or opencl");
}

TEST_F(Live, Kinect2DeviceStreamsWithItsOwnIntrinsics)
{
  try {
    edgegrasp::io::Kinect2Grabber probe({});
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no Kinect One (" << e.what() << ")";
  }
  ASSERT_EQ(run("timeout 120 " + app("edgegrasp_live") +
                " --kinect2 --headless --duration 3 --lines " + path("l.jsonl") +
                " --record " + path("rec") + " --record-max 5"),
            0)
      << err_;
  EXPECT_GT(
      lines(path("l.jsonl")).back().at("summary").at("captured").get<std::size_t>(),
      0u);
  const edgegrasp::CameraIntrinsics k =
      edgegrasp::io::loadCameraProfile(path("rec/camera.yaml"));
  EXPECT_EQ(k.width, 512);
  EXPECT_EQ(k.height, 424);
}
