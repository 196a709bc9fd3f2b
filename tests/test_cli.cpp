// The command-line programs, run as a user would: exit codes, one-line errors, no
// partial output, JSON that follows the documented schema, batch folders with a bad
// file.
#include "process_fixture.h"
#include "test_util.h"
#include "x_session.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl/PCLPointCloud2.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

using edgegrasp::test::app;
using edgegrasp::test::slurp;

using Cli = edgegrasp::test::ProcessTest;

void
expectVector(const nlohmann::json& j, const char* key, std::size_t n)
{
  ASSERT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j[key].is_array()) << key;
  EXPECT_EQ(j[key].size(), n) << key;
  for (const auto& x : j[key])
    EXPECT_TRUE(x.is_number()) << key;
}

void
expectSchema(const nlohmann::json& j)
{
  EXPECT_EQ(j.at("schema"), "edgegrasp.grasps/1");
  for (const char* k : {"fx", "fy", "cx", "cy", "width", "height", "source", "sensor"})
    EXPECT_TRUE(j.at("camera").contains(k)) << k;
  for (const char* k : {"pairs_tried", "pass_angle", "pass_overlap", "pass_friction",
                        "pass_width", "pass_plane", "pass_collision", "pass_beneath",
                        "grasps", "flying_pixels", "speckle_pixels", "ramp_pixels"})
    EXPECT_TRUE(j.at("stats").contains(k)) << k;
  for (const char* k : {"edges", "segments", "pairs", "geometry", "ranking", "total"})
    EXPECT_TRUE(j.at("timing_ms").contains(k)) << k;
  double last = 2.0;
  for (const auto& g : j.at("grasps")) {
    EXPECT_LE(g.at("score").get<double>(), last); // best first
    last = g.at("score").get<double>();
    for (const char* k : {"plane_fit", "segment_length", "overlap", "friction_margin",
                          "width_margin", "approach_angle", "jaw_margin"})
      EXPECT_TRUE(g.at("terms").contains(k)) << k;
    expectVector(g, "position", 3);
    expectVector(g, "orientation_xyzw", 4);
    expectVector(g, "approach", 3);
    expectVector(g, "closing", 3);
    expectVector(g, "pregrasp_position", 3);
    EXPECT_TRUE(g.at("width_m").is_number());
    ASSERT_EQ(g.at("contacts").size(), 2u);
    for (const auto& c : g.at("contacts")) {
      expectVector(c, "point", 3);
      expectVector(c, "pixel", 2);
      expectVector(c, "pixel_segment", 4);
      const std::string t = c.at("edge_type");
      EXPECT_TRUE(t == "DD" || t == "CD_CONVEX") << t;
    }
  }
}

} // namespace

TEST_F(Cli, PcdAppWritesJsonFollowingTheSchemaAndAnOverlay)
{
  const std::string pcd = sample();
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("g.json") +
                " --overlay " + path("g.png") + " --gripper " +
                edgegrasp::test::sourceDir() +
                "/samples/grippers/robotiq_2f85.yaml --camera " +
                edgegrasp::test::sourceDir() + "/samples/cameras/kinect_v1.yaml"),
            0)
      << err_;
  const nlohmann::json j = nlohmann::json::parse(slurp(path("g.json")));
  expectSchema(j);
  EXPECT_FALSE(j.at("grasps").empty());
  EXPECT_EQ(j.at("camera").at("source"), "profile");
  const cv::Mat img = cv::imread(path("g.png"));
  EXPECT_EQ(img.cols, 640);
  EXPECT_GT(img.rows, 480); // the frame, pixel for pixel, and the legend strip under it
  EXPECT_LT(img.rows, 480 + 120);
  // --top keeps the best N.
  ASSERT_EQ(
      run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("t.json") + " --top 1"), 0);
  EXPECT_LE(nlohmann::json::parse(slurp(path("t.json"))).at("grasps").size(), 1u);
}

// --workspace-depth keeps grasps whose position lies in the depth range, and nothing
// else; a reversed range is one error line and no output.
TEST_F(Cli, WorkspaceDepthKeepsOnlyGraspsInRange)
{
  const std::string pcd = sample("table_mixed");
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("all.json")), 0)
      << err_;
  const nlohmann::json all = nlohmann::json::parse(slurp(path("all.json")));
  ASSERT_GE(all.at("grasps").size(), 2u);
  std::vector<double> depths;
  for (const auto& g : all.at("grasps"))
    depths.push_back(g.at("position")[2].get<double>());
  std::sort(depths.begin(), depths.end());
  const double cut = 0.5 * (depths.front() + depths.back());
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("near.json") +
                " --workspace-depth 0 " + std::to_string(cut)),
            0)
      << err_;
  const nlohmann::json near = nlohmann::json::parse(slurp(path("near.json")));
  EXPECT_FALSE(near.at("grasps").empty());
  EXPECT_LT(near.at("grasps").size(), all.at("grasps").size());
  for (const auto& g : near.at("grasps"))
    EXPECT_LE(g.at("position")[2].get<double>(), cut);
  EXPECT_NE(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("bad.json") +
                " --workspace-depth 2 1"),
            0);
  expectOneLineError("--workspace-depth");
  EXPECT_FALSE(fs::exists(path("bad.json")));
}

TEST_F(Cli, SameInputTwiceGivesTheSameGrasps)
{
  const std::string pcd = sample("table_mixed");
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("a.json")), 0) << err_;
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("b.json")), 0) << err_;
  nlohmann::json a = nlohmann::json::parse(slurp(path("a.json")));
  nlohmann::json b = nlohmann::json::parse(slurp(path("b.json")));
  a.erase("timing_ms"); // wall-clock times are the only part that may differ
  b.erase("timing_ms");
  EXPECT_EQ(a.dump(2), b.dump(2));
}

TEST_F(Cli, MissingFileFailsWithOneLineAndNoOutput)
{
  EXPECT_NE(
      run(app("edgegrasp_pcd") + " " + path("nope.pcd") + " -o " + path("o.json")), 0);
  expectOneLineError("nope.pcd: no such file");
  EXPECT_FALSE(fs::exists(path("o.json")));
}

TEST_F(Cli, TruncatedPcdFailsWithOneLineAndNoOutput)
{
  const std::string good = slurp(sample());
  std::ofstream(path("cut.pcd"), std::ios::binary) << good.substr(0, good.size() / 2);
  EXPECT_NE(run(app("edgegrasp_pcd") + " " + path("cut.pcd") + " -o " + path("o.json")),
            0);
  expectOneLineError("cut.pcd");
  EXPECT_FALSE(fs::exists(path("o.json")));
  std::ofstream(path("junk.pcd")) << "this is not a point cloud\n";
  EXPECT_NE(
      run(app("edgegrasp_pcd") + " " + path("junk.pcd") + " -o " + path("o.json")), 0);
  expectOneLineError("junk.pcd");
  EXPECT_FALSE(fs::exists(path("o.json")));
}

TEST_F(Cli, UnorganizedCloudFailsWithOneLineAndNoOutput)
{
  std::ofstream(path("flat.pcd"))
      << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
         "COUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
         "POINTS 3\nDATA ascii\n0 0 1\n0.1 0 1\n0 0.1 1\n";
  EXPECT_NE(
      run(app("edgegrasp_pcd") + " " + path("flat.pcd") + " -o " + path("o.json")), 0);
  expectOneLineError("not organized");
  EXPECT_FALSE(fs::exists(path("o.json")));
}

TEST_F(Cli, BadProfileFailsNamingFileAndKey)
{
  const std::string pcd = sample();
  std::ofstream(path("g.yaml")) << "name: g\nmax_opening_m: 0.08\nfinger_colour: red\n";
  EXPECT_NE(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("o.json") +
                " --gripper " + path("g.yaml")),
            0);
  expectOneLineError("g.yaml: line 3, key 'finger_colour': unknown key");
  EXPECT_FALSE(fs::exists(path("o.json")));
  std::ofstream(path("c.yaml")) << "name: c\npreset: kinect_one\n";
  EXPECT_NE(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("o.json") +
                " --camera " + path("c.yaml")),
            0);
  expectOneLineError("camera profile is 512 x 424 but the frame is 640 x 480");
}

TEST_F(Cli, FolderWithOneBadFileStillProcessesTheOthers)
{
  fs::create_directories(path("in/sub"));
  fs::copy_file(sample("box_top"), path("in/a.pcd"));
  fs::copy_file(sample("cylinder"), path("in/sub/b.pcd"));
  std::ofstream(path("in/bad.pcd")) << "garbage\n";
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + path("in") + " -o " + path("out") +
                " --overlay " + path("pics")),
            1);
  EXPECT_TRUE(fs::exists(path("out/a.json")));
  EXPECT_TRUE(fs::exists(path("out/sub/b.json"))); // subfolders mirrored
  EXPECT_FALSE(fs::exists(path("out/bad.json")));
  EXPECT_TRUE(fs::exists(path("pics/sub/b.png")));
  EXPECT_NE(err_.find("bad.pcd"), std::string::npos) << err_;
  EXPECT_NE(out_.find("processed 2/3 files, 1 failed"), std::string::npos) << out_;
  expectSchema(nlohmann::json::parse(slurp(path("out/a.json"))));
}

TEST_F(Cli, EdgesAppJoinsTheEdgeLabelFieldAndDrawsThePicture)
{
  const std::string pcd = sample("box_oblique");
  ASSERT_EQ(run(app("edgegrasp_edges") + " " + pcd + " -o " + path("e.pcd") +
                " --png " + path("e.png") + " --ticks"),
            0)
      << err_;
  const std::string head = slurp(path("e.pcd")).substr(0, 300);
  EXPECT_NE(head.find("FIELDS x y z label edge_label"), std::string::npos) << head;
  EXPECT_NE(head.find("DATA binary"), std::string::npos) << head;
  EXPECT_EQ(cv::imread(path("e.png")).cols, 640);
  EXPECT_NE(
      run(app("edgegrasp_edges") + " " + path("none.pcd") + " -o " + path("x.pcd")), 0);
  expectOneLineError("none.pcd");
  EXPECT_FALSE(fs::exists(path("x.pcd")));
}

TEST_F(Cli, NoOpenGapsTurnsTheSilhouettesAgainstNothingIntoNanBoundaries)
{
  // The sample's table ends inside the frame, with nothing behind it: its far edge
  // and what stands there border missing depth open to the frame's edge.
  const std::string pcd = sample("box_oblique");
  auto open_pixels = [&](const std::string& extra) {
    EXPECT_EQ(run(app("edgegrasp_edges") + " " + pcd + " -o " + path("e.pcd") + extra),
              0)
        << err_;
    const edgegrasp::io::Frame f = edgegrasp::io::loadFrame(path("e.pcd"));
    std::size_t n = 0, offset = 0;
    bool found = false;
    for (const pcl::PCLPointField& field : f.blob->fields)
      if (field.name == "edge_label") {
        offset = field.offset;
        found = true;
      }
    EXPECT_TRUE(found);
    for (std::size_t i = 0; found && i < f.xyz.size(); ++i) {
      std::uint32_t l = 0;
      std::memcpy(&l, &f.blob->data[i * f.blob->point_step + offset], 4);
      n += (l & edgegrasp::filters::EDGE_OPEN) && (l & edgegrasp::filters::EDGE_DD);
    }
    return n;
  };
  EXPECT_GT(open_pixels(""), 100u);
  EXPECT_EQ(open_pixels(" --no-open-gaps"), 0u);
  for (const char* program : {"edgegrasp_pcd", "edgegrasp_eval", "edgegrasp_live"}) {
    if (!fs::exists(app(program)))
      continue; // edgegrasp_live is built with the Kinect support only
    EXPECT_EQ(run(app(program) + " --help"), 0) << program;
    EXPECT_NE(out_.find("--no-open-gaps"), std::string::npos) << program;
  }
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("g.json") +
                " --no-open-gaps"),
            0)
      << err_;
}

TEST_F(Cli, SensorOptionNamesTheModelAndRefusesConflictsAndUnknownNames)
{
  const std::string pcd = sample("box_oblique");
  const std::string cameras = std::string(EDGEGRASP_SOURCE_DIR) + "/samples/cameras/";
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("s.json") +
                " --sensor kinect_one"),
            0)
      << err_;
  const nlohmann::json j = nlohmann::json::parse(slurp(path("s.json")));
  EXPECT_EQ(j.at("camera").at("sensor"), "kinect_one");
  EXPECT_EQ(j.at("camera").at("source"), "estimated");
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("p.json") +
                " --camera " + cameras + "kinect_v1.yaml"),
            0)
      << err_;
  EXPECT_EQ(nlohmann::json::parse(slurp(path("p.json"))).at("camera").at("sensor"),
            "kinect_v1");
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("n.json")), 0) << err_;
  EXPECT_TRUE(
      nlohmann::json::parse(slurp(path("n.json"))).at("camera").at("sensor").is_null());
  for (const std::string prog :
       {"edgegrasp_pcd", "edgegrasp_edges", "edgegrasp_eval"}) {
    const std::string out = path(prog + "_x");
    EXPECT_EQ(run(app(prog) + " " + pcd + " -o " + out + " --camera " + cameras +
                  "kinect_v1.yaml --sensor realsense_d435"),
              1)
        << prog;
    if (prog != "edgegrasp_eval") // eval needs a folder; the camera is read first
      expectOneLineError("conflict");
    EXPECT_FALSE(fs::exists(out)) << prog;
  }
  EXPECT_NE(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("u.json") +
                " --sensor kinect_v3"),
            0);
  expectOneLineError("kinect_v3");
  EXPECT_FALSE(fs::exists(path("u.json")));
}

TEST_F(Cli, EvalReportTotalsMatchItsSceneRows)
{
  // Several scenes at once: data/<name>.pcd plus data/<name>.yaml, the ground truth the
  // evaluation reads for graspable-face recall.
  const std::string scenes = edgegrasp::test::sourceDir() + "/samples/scenes/";
  ASSERT_EQ(run(app("edgegrasp_synth") + " " + scenes + "box_top.yaml " + scenes +
                "cylinder.yaml " + scenes + "table_mixed.yaml -o " + path("data")),
            0)
      << err_;
  EXPECT_TRUE(fs::exists(path("data/cylinder.yaml")));
  ASSERT_EQ(run(app("edgegrasp_eval") + " " + path("data") + " -o " + path("report")),
            0)
      << err_;
  const nlohmann::json j = nlohmann::json::parse(slurp(path("report/report.json")));
  std::size_t objects = 0, grasps = 0, valid = 0, detected = 0, free_detected = 0,
              faces = 0, faces_found = 0;
  for (const auto& s : j.at("scenes")) {
    objects += s.at("objects").get<std::size_t>();
    grasps += s.at("grasps").get<std::size_t>();
    valid += s.at("valid_grasps").get<std::size_t>();
    detected += s.at("objects_detected").get<std::size_t>();
    free_detected += s.at("unconstrained_objects_detected").get<std::size_t>();
    faces += s.at("graspable_faces").get<std::size_t>();
    faces_found += s.at("graspable_faces_found").get<std::size_t>();
  }
  const auto& t = j.at("totals");
  EXPECT_EQ(j.at("scenes").size(), 3u);
  EXPECT_EQ(t.at("objects").get<std::size_t>(), objects);
  EXPECT_EQ(objects, 1u + 1u + 5u);
  EXPECT_EQ(t.at("grasps").get<std::size_t>(), grasps);
  EXPECT_EQ(t.at("valid_grasps").get<std::size_t>(), valid);
  EXPECT_EQ(t.at("objects_detected").get<std::size_t>(), detected);
  EXPECT_EQ(t.at("unconstrained_objects_detected").get<std::size_t>(), free_detected);
  EXPECT_EQ(t.at("graspable_faces").get<std::size_t>(), faces);
  EXPECT_EQ(t.at("graspable_faces_found").get<std::size_t>(), faces_found);
  EXPECT_GT(faces, 0u);
  EXPECT_LE(faces_found, faces);
  const std::string md = slurp(path("report/report.md"));
  EXPECT_NE(md.find("| box_top.pcd |"), std::string::npos) << md;
  EXPECT_NE(md.find(std::to_string(valid) + "/" + std::to_string(grasps)),
            std::string::npos);
  for (const char* png : {"report/summary.png", "report/overlays/box_top.png",
                          "report/overlays/table_mixed.png"}) {
    const cv::Mat img = cv::imread(path(png));
    EXPECT_FALSE(img.empty()) << png;
  }
}

// The two pictures in the README are what `bash cmake/setup.sh` makes (regenerate them
// with it after a change that moves edges or grasps): at most 1 % of pixels may differ.
TEST_F(Cli, ReadmePicturesAreWhatSetupMakes)
{
  const std::string src = edgegrasp::test::sourceDir();
  ASSERT_EQ(run(app("edgegrasp_synth") + " " + src +
                "/samples/scenes/table_mixed.yaml -o " + path("t.pcd")),
            0);
  ASSERT_EQ(run(app("edgegrasp_edges") + " " + path("t.pcd") + " -o " + path("e.pcd") +
                " --png " + path("edges.png") + " --ticks"),
            0);
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("t.pcd") + " -o " + path("g.json") +
                " --gripper " + src +
                "/samples/grippers/baxter_parallel.yaml --camera " + src +
                "/samples/cameras/kinect_v1.yaml --overlay " + path("grasps.png")),
            0);
  for (const char* name : {"edges", "grasps"}) {
    const cv::Mat now = cv::imread(path(std::string(name) + ".png"));
    const cv::Mat shipped =
        cv::imread(src + "/samples/pictures/table_mixed_" + std::string(name) + ".png");
    ASSERT_FALSE(shipped.empty()) << name;
    ASSERT_EQ(now.size(), shipped.size());
    cv::Mat diff;
    cv::absdiff(now, shipped, diff);
    cv::Mat gray;
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    const double changed = cv::countNonZero(gray) / static_cast<double>(gray.total());
    EXPECT_LE(changed, 0.01) << name << ": " << 100 * changed << " % of pixels differ";
  }
}

// Depth images (16-bit PNG or TIFF plus a camera profile), the RGB-D datasets' format,
// made here by edgegrasp_synth: rgbd/0001-depth.png with cam.yaml, rgbd/0002-depth.tif,
// and t.pcd, the same frame as a PCD.
class CliDepthImages : public Cli {
protected:
  void
  SetUp() override
  {
    Cli::SetUp();
    const std::string src = edgegrasp::test::sourceDir();
    fs::create_directories(path("rgbd"));
    ASSERT_EQ(run(app("edgegrasp_synth") + " " + src +
                  "/samples/scenes/table_mixed.yaml -o " + path("t.pcd") +
                  " --depth-image " + path("rgbd/0001-depth.png") +
                  " --camera-profile " + path("cam.yaml")),
              0)
        << err_;
    ASSERT_EQ(run(app("edgegrasp_synth") + " " + src +
                  "/samples/scenes/table_mixed.yaml -o " + path("t2.pcd") +
                  " --depth-image " + path("rgbd/0002-depth.tif")),
              0)
        << err_;
  }
};

// The same grasps from a PCD and from its depth image; a depth image without a camera
// profile is one line of error.
TEST_F(CliDepthImages, GiveThePcdsGrasps)
{
  // The same grasps from the PCD and from its depth image (millimetre depths).
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("t.pcd") + " -o " + path("p.json")),
            0);
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("rgbd/0001-depth.png") +
                " --camera " + path("cam.yaml") + " -o " + path("d.json") +
                " --overlay " + path("d.png")),
            0)
      << err_;
  const auto p = nlohmann::json::parse(slurp(path("p.json")));
  const auto d = nlohmann::json::parse(slurp(path("d.json")));
  // Each grasp of one whose width is clear of the default gripper's 7 cm limit has one
  // of the other within 4 mm of its width and 1 cm of its position: millimetre depths
  // move a width by a few tenths of a millimetre, which decides a grasp at the limit
  // (the scene's 7 cm sphere, closed on its diameter).
  auto matched = [](const nlohmann::json& a, const nlohmann::json& b) {
    std::size_t n = 0;
    for (const auto& ga : a.at("grasps")) {
      const double w = ga.at("width_m").get<double>();
      if (w > 0.07 - 0.004)
        continue;
      ++n;
      bool found = false;
      for (const auto& gb : b.at("grasps")) {
        double dp = 0;
        for (int i = 0; i < 3; ++i)
          dp = std::max(dp, std::fabs(ga.at("position")[i].get<double>() -
                                      gb.at("position")[i].get<double>()));
        found = found ||
                (std::fabs(gb.at("width_m").get<double>() - w) <= 0.004 && dp <= 0.01);
      }
      EXPECT_TRUE(found) << "a grasp " << 100 * w << " cm wide has no match";
    }
    return n;
  };
  EXPECT_GE(matched(p, d), 2u);
  EXPECT_GE(matched(d, p), 2u);
  // Without the profile: one line that says what is missing.
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + path("rgbd/0001-depth.png") + " -o " +
                path("x.json")),
            1);
  expectOneLineError("a depth image needs --camera");
}

// A colour image beside the depth one colours the overlay; --color names one, of the
// frame's size.
TEST_F(CliDepthImages, TheColourImageGoesUnderTheOverlay)
{
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("rgbd/0001-depth.png") +
                " --camera " + path("cam.yaml") + " -o " + path("d.json") +
                " --overlay " + path("d.png")),
            0)
      << err_;
  const cv::Mat grey = cv::imread(path("d.png"));
  ASSERT_FALSE(grey.empty());
  cv::Mat colour(480, 640, CV_8UC3, cv::Scalar(0, 0, 250)); // pure red
  ASSERT_TRUE(cv::imwrite(path("rgbd/0001-color.png"), colour));
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("rgbd/0001-depth.png") +
                " --camera " + path("cam.yaml") + " -o " + path("c.json") +
                " --overlay " + path("c.png")),
            0)
      << err_;
  const cv::Mat red = cv::imread(path("c.png"));
  ASSERT_EQ(red.size(), grey.size());
  // Pixels that showed depth in grey (the table) show the red colour image now.
  std::size_t depth_grey = 0, now_red = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const cv::Vec3b g = grey.at<cv::Vec3b>(v, u), r = red.at<cv::Vec3b>(v, u);
      if (g[0] > 20 && g[0] == g[1] && g[1] == g[2]) {
        ++depth_grey;
        now_red += r[2] > 100 && r[1] < 10 && r[0] < 10;
      }
    }
  EXPECT_GT(depth_grey, 640u * 480u / 4) << "the overlay without colour shows no depth";
  EXPECT_GT(now_red, depth_grey * 9 / 10)
      << "the colour image is not under the overlay";
  cv::imwrite(path("small.png"), cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)));
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + path("t.pcd") + " -o " + path("s.json") +
                " --overlay " + path("s.png") + " --color " + path("small.png")),
            1);
  expectOneLineError("colour image is 10 x 10 but the frame");
  EXPECT_FALSE(fs::exists(path("s.json")));
}

// Depth images in the other programs that read frames: the edge labeller on the TIFF,
// the folder run with --camera, the evaluation on unlabelled depth images.
TEST_F(CliDepthImages, InEveryApp)
{
  ASSERT_EQ(run(app("edgegrasp_edges") + " " + path("rgbd/0002-depth.tif") +
                " --camera " + path("cam.yaml") + " -o " + path("e.pcd")),
            0)
      << err_;
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("rgbd") + " --camera " +
                path("cam.yaml") + " -o " + path("out")),
            0)
      << err_;
  EXPECT_NE(out_.find("processed 2/2 files"), std::string::npos) << out_;
  EXPECT_TRUE(fs::exists(path("out/0001-depth.json")));
  EXPECT_TRUE(fs::exists(path("out/0002-depth.json")));
  // The evaluation on unlabelled depth images.
  ASSERT_EQ(run(app("edgegrasp_eval") + " " + path("rgbd") + " --unlabelled --camera " +
                path("cam.yaml") + " -o " + path("ev")),
            0)
      << err_;
  EXPECT_TRUE(fs::exists(path("ev/overlays/0002-depth.png")));
}

// The command-line conventions every program shares (README, "Exit codes"): usage
// errors exit 2 in one line, found before any work, and --version and --help.
TEST_F(Cli, CommandLineConventions)
{
  for (const char* prog :
       {"edgegrasp_synth", "edgegrasp_edges", "edgegrasp_pcd", "edgegrasp_eval"}) {
    EXPECT_EQ(run(app(prog) + " --no-such-option"), 2) << prog;
    EXPECT_NE(err_.find(std::string(prog) + ": "), std::string::npos) << err_;
    EXPECT_NE(err_.find("--help"), std::string::npos) << err_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_EQ(run(app(prog) + " --version"), 0) << prog;
    EXPECT_EQ(out_, "0.1.0\n") << prog;
    EXPECT_EQ(run(app(prog) + " --help"), 0) << prog;
  }
  const std::string pcd = sample("table_mixed");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o x.json --top -1"), 2);
  EXPECT_NE(err_.find("--top: expected a whole number >= 0, got '-1'"),
            std::string::npos)
      << err_;
  EXPECT_LT(err_.size(), 200u) << err_;
  // Values that contradict each other are usage errors too, found before any work.
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o x.json --workspace-depth 2 1"),
            2);
  expectOneLineError("--workspace-depth: expected MIN MAX with 0 <= MIN < MAX");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("o.json") +
                " --overlay " + path("o.jpg")),
            2);
  expectOneLineError("the picture's name must end in .png");
  EXPECT_FALSE(fs::exists(path("o.json")));
  EXPECT_EQ(run(app("edgegrasp_edges") + " " + pcd + " -o " + path("e.pcd") +
                " --png " + path("e.jpg")),
            2);
  expectOneLineError("--png");
  EXPECT_EQ(run(app("edgegrasp_synth") + " " + std::string(EDGEGRASP_SOURCE_DIR) +
                "/samples/scenes/box_top.yaml -o " + path("b.pcd") + " --gt-edges " +
                path("g.jpg")),
            2);
  expectOneLineError("--gt-edges");
  EXPECT_EQ(run(app("edgegrasp_synth") + " " + std::string(EDGEGRASP_SOURCE_DIR) +
                "/samples/scenes/box_top.yaml -o " + path("b.pcd") + " --depth-image " +
                path("d.jpg")),
            2);
  expectOneLineError("--depth-image");
  EXPECT_FALSE(fs::exists(path("b.pcd")));
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("o.json") +
                " --overlay " + path("o.PNG")),
            0)
      << err_; // any case
  EXPECT_TRUE(fs::exists(path("o.PNG")));
}

// Standard output and progress (README, "Exit codes"): -o - writes the document there
// (and fails when it cannot), --seed reads decimal, -q and a redirected stderr keep the
// output plain, and "-" is refused where it makes no sense.
TEST_F(Cli, StandardOutputAndProgressConventions)
{
  const std::string pcd = sample("table_mixed");
  // -o - : the document on stdout, byte for byte the file's; the summary on stderr.
  ASSERT_EQ(
      run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("f.json") + " --top 1"), 0)
      << err_;
  const nlohmann::json file = nlohmann::json::parse(slurp(path("f.json")));
  const std::size_t found = file.at("stats").at("grasps").get<std::size_t>();
  ASSERT_GE(found, 2u) << "the sample should give more grasps than --top keeps";
  EXPECT_NE(out_.find("(1 of " + std::to_string(found) + " grasps found)"),
            std::string::npos)
      << out_;
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o - --top 1"), 0) << err_;
  nlohmann::json streamed = nlohmann::json::parse(out_), written = file;
  streamed.erase("timing_ms");
  written.erase("timing_ms");
  EXPECT_EQ(streamed, written); // the same document, its timings aside
  EXPECT_NE(err_.find("wrote standard output"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists("-"));
  // A standard output that cannot take the document is a failure, not a success.
  EXPECT_EQ(std::system((app("edgegrasp_pcd") + " " + pcd + " -o - > /dev/full 2> " +
                         path("full.txt"))
                            .c_str()) >>
                8,
            1);
  EXPECT_NE(slurp(path("full.txt")).find("standard output failed"), std::string::npos);
  // --seed 010 is ten, not octal eight.
  const std::string noisy =
      std::string(EDGEGRASP_SOURCE_DIR) +
      "/samples/scenes/bench/bench_01_boxes_02_noisy_kinect_one.yaml";
  for (const char* seed : {"8", "10", "010"})
    ASSERT_EQ(run(app("edgegrasp_synth") + " " + noisy + " -o " +
                  path(std::string("s") + seed + ".pcd") + " --seed " + seed),
              0)
        << err_;
  EXPECT_TRUE(slurp(path("s010.pcd")) == slurp(path("s10.pcd")));
  EXPECT_FALSE(slurp(path("s010.pcd")) == slurp(path("s8.pcd")));
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o - -q"), 0);
  EXPECT_EQ(err_, "");
  EXPECT_EQ(nlohmann::json::parse(out_).at("schema"), "edgegrasp.grasps/1");

  // A folder run with stderr in a file: no progress bar (no carriage return), and -q
  // leaves stdout empty.
  fs::create_directories(path("in"));
  fs::copy_file(pcd, path("in/a.pcd"));
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("in") + " -o " + path("out")), 0);
  EXPECT_EQ(err_.find('\r'), std::string::npos) << err_;
  EXPECT_NE(out_.find("processed 1/1 files"), std::string::npos) << out_;
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + path("in") + " -o " + path("out") + " -q"),
            0);
  EXPECT_EQ(out_, "");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + path("in") + " -o -"), 1);
  EXPECT_NE(err_.find("is a folder"), std::string::npos) << err_;
  // Where standard output makes no sense, "-" is refused rather than a file named "-".
  EXPECT_EQ(run(app("edgegrasp_edges") + " " + pcd + " -o -"), 1);
  expectOneLineError("standard output is not an output here");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o x.json --overlay -"), 1);
  expectOneLineError("--overlay -: standard output is not an output here");
  EXPECT_FALSE(fs::exists("-"));

  // PCL's own console lines stay out of our one-line errors.
  EXPECT_EQ(run(app("edgegrasp_synth") + " " + std::string(EDGEGRASP_SOURCE_DIR) +
                "/samples/scenes/table_mixed.yaml -o /nonexistent-dir/x.pcd"),
            1);
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
}

// Shipped profiles by name, from any folder (an installed tree has no samples/):
// the same document as the YAML files give; a name that is neither says which exist.
TEST_F(Cli, ProfilesByShippedName)
{
  const std::string pcd = sample("table_mixed");
  const std::string src = EDGEGRASP_SOURCE_DIR;
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("files.json") +
                " --gripper " + src + "/samples/grippers/robotiq_2f85.yaml --camera " +
                src + "/samples/cameras/kinect_v1.yaml"),
            0)
      << err_;
  ASSERT_EQ(run("cd " + path("") + " && " + app("edgegrasp_pcd") + " " + pcd + " -o " +
                path("names.json") + " --gripper robotiq_2f85 --camera kinect_v1"),
            0)
      << err_;
  nlohmann::json a = nlohmann::json::parse(slurp(path("files.json")));
  nlohmann::json b = nlohmann::json::parse(slurp(path("names.json")));
  a.erase("timing_ms");
  b.erase("timing_ms");
  EXPECT_EQ(a, b);
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("x.json") +
                " --gripper robotiq_2f58"),
            1);
  expectOneLineError(
      "not a shipped profile (baxter_parallel, robotiq_2f85, three_finger_opposed, "
      "three_finger_spread, three_jaw_centric, unconstrained)");
  EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("x.json") +
                " --gripper " + path("missing.yaml")),
            1);
  expectOneLineError("missing.yaml: no such file");
}

// edgegrasp_view's off-screen screenshot under Xvfb: the grippers are drawn (their
// score colours are on the picture), the picture is the same whether the view plans or
// reads edgegrasp_pcd's document of the frame, and bad input is one line, exit 1.
TEST_F(Cli, ViewScreenshotUnderXvfb)
{
  const std::string view = app("edgegrasp_view");
  if (!fs::exists(view))
    GTEST_SKIP() << "edgegrasp_view not built (PCL's visualization module missing)";
  // One X server of this test's own, stopped by its PID (xvfb-run per command
  // sometimes failed its own clean-up, exit 5).
  const edgegrasp::test::XSession x;
  if (!x.reason().empty())
    GTEST_SKIP() << x.reason() << ": the 3D view is not tested";
  const std::string pcd = sample("table_mixed");
  const std::string xvfb = x.env();
  ASSERT_EQ(run(xvfb + view + " " + pcd + " --gripper robotiq_2f85 --size 640 480 " +
                "--screenshot " + path("planned.png")),
            0)
      << err_;
  ASSERT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("g.json") +
                " --gripper robotiq_2f85"),
            0);
  ASSERT_EQ(run(xvfb + view + " " + pcd + " --grasps " + path("g.json") +
                " --size 640 480 --screenshot " + path("read.png")),
            0)
      << err_;
  const cv::Mat a = cv::imread(path("planned.png")), b = cv::imread(path("read.png"));
  ASSERT_EQ(a.cols, 640);
  ASSERT_EQ(a.rows, 480);
  // Grasps are drawn red (score 0) to green (score 1); the cloud is grey.
  int coloured = 0;
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u) {
      const cv::Vec3b p = a.at<cv::Vec3b>(v, u);
      if (std::max(p[1], p[2]) > p[0] + 60)
        ++coloured;
    }
  EXPECT_GT(coloured, 640 * 480 / 200) << "no gripper on the picture";
  ASSERT_EQ(a.size(), b.size());
  cv::Mat diff, gray;
  cv::absdiff(a, b, diff);
  cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
  EXPECT_LE(cv::countNonZero(gray > 30), static_cast<int>(gray.total() / 100));

  // The document of another frame size, and no display at all.
  nlohmann::json other = nlohmann::json::parse(slurp(path("g.json")));
  other["camera"]["width"] = 512;
  std::ofstream(path("other.json")) << other.dump();
  EXPECT_EQ(run(xvfb + view + " " + pcd + " --grasps " + path("other.json") +
                " --screenshot " + path("x.png")),
            1);
  EXPECT_NE(err_.find("its grasps are for a 512x480 frame, the cloud is 640x480"),
            std::string::npos)
      << err_;
  EXPECT_EQ(
      run("env -u DISPLAY " + view + " " + pcd + " --screenshot " + path("x.png")), 1);
  expectOneLineError("no X display");
  EXPECT_EQ(run("DISPLAY=:987 " + view + " " + pcd + " --screenshot " + path("x.png")),
            1);
  expectOneLineError("no X display at DISPLAY=:987");
  EXPECT_FALSE(fs::exists(path("x.png")));
}
