#include "app_common.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/overlay.h>
#include <edgegrasp/io/profiles.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <utility>

namespace edgegrasp {
namespace cli {

namespace fs = std::filesystem;

namespace {

// Grasps written (the best `top`) and found.
struct Counts {
  std::size_t written = 0, found = 0;
};

// Plans one file and writes its JSON (and overlay); throws InputError on any failure,
// having written nothing. `outputs` names the JSON ("-" = standard output) and the
// picture ("" = none); it is asked only once the input has been planned, so that a bad
// input leaves no folders behind either.
Counts
processOne(const GraspPlanner& planner, const CameraIntrinsics* camera,
           const std::string& in,
           const std::function<std::pair<std::string, std::string>()>& outputs, int top,
           const Extrinsics* extrinsics, const std::string& colour = "")
{
  const io::Frame frame = loadInput(in, camera, colour);
  PlanResult r;
  std::string error;
  if (!planner.plan(frame.xyz, camera, r, error))
    throw io::InputError(in + ": " + error);
  const auto [out_json, out_png] = outputs();
  const std::string text =
      io::dumpJson(io::planToJson(r, planner.gripper(), in, top, extrinsics));
  io::OutputSet out; // the JSON and the picture appear together or not at all
  if (out_json != "-")
    out.writeText(out_json, text);
  if (!out_png.empty()) {
    io::OverlayStyle style;
    style.top = top;
    style.rgb = frame.has_rgb ? &frame.rgb : nullptr;
    io::writePng(io::renderOverlay(frame.xyz, r, style), out_png, out);
  }
  if (out_json == "-") {
    // Standard output first: when it fails (a full disk, a closed pipe), the picture
    // is not placed either.
    std::cout << text << std::flush;
    if (!std::cout)
      throw io::InputError("-o -: writing the document to standard output failed");
  }
  out.commit();
  Counts c;
  c.found = r.grasps.size();
  c.written = top > 0 ? std::min<std::size_t>(c.found, top) : c.found;
  return c;
}

} // namespace

int
runPcd(int argc, char** argv)
{
  CLI::App app{"Plan ranked 6D parallel-gripper grasps on organized PCD files."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::string input, output, gripper_path, camera_path, overlay;
  int top = 0;
  app.add_option(
         "input", input,
         "a .pcd file, a 16-bit depth .png/.tif (with --camera), or a folder searched "
         "recursively for .pcd files (and, with --camera, for depth images: "
         "*depth*.png "
         "or .tif)")
      ->required();
  app.add_option("-o,--output", output,
                 "JSON file (file input; - for standard output) or folder receiving "
                 "<name>.json (folder input)")
      ->required();
  app.add_option("--gripper", gripper_path,
                 "gripper profile: a shipped name (robotiq_2f85, ...) or a YAML file "
                 "(default: Baxter 2–7 cm)");
  app.add_option("--camera", camera_path,
                 "camera profile: a shipped name (kinect_v1, ...) or a YAML file "
                 "(default: intrinsics recovered from the cloud)");
  std::string sensor_name;
  app.add_option("--sensor", sensor_name, sensorOptionHelp());
  app.add_option("--top", top, "keep the best N grasps (0 = all)")
      ->transform(nonNegative());
  app.add_option(
      "--overlay", overlay,
      "PNG picture of edges and numbered grasps (a folder for folder input)");
  std::string colour;
  app.add_option("--color", colour,
                 "colour image registered to the input, for the overlay (default: the "
                 "*color* image beside a *depth* image, else the cloud's rgb, else "
                 "depth)");
  std::string extrinsics_path;
  app.add_option("--extrinsics", extrinsics_path,
                 "camera pose in the robot base frame (YAML, optional workspace box): "
                 "the JSON gets every TCP pose in the base frame too");
  std::vector<double> depth_range;
  app.add_option(
         "--workspace-depth", depth_range,
         "MIN MAX: keep only grasps whose position lies at a depth in [MIN, MAX] m "
         "(default: no limit)")
      ->expected(2);
  int threads = 1;
  addThreadsOption(app, threads);
  bool no_open_gaps = false;
  addOpenGapsOption(app, no_open_gaps);
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  if (!depth_range.empty() &&
      !(depth_range[0] >= 0 && depth_range[0] < depth_range[1] &&
        std::isfinite(depth_range[1])))
    return usageError(app, "--workspace-depth: expected MIN MAX with 0 <= MIN < MAX "
                           "metres");
  const bool folder = fs::is_directory(input);
  if (!folder)
    if (const int rc = checkPngName(app, "--overlay", overlay); rc >= 0)
      return rc;
  if (folder && !colour.empty())
    return usageError(app, "--color " + colour +
                               ": one colour image for a folder of frames; the colour "
                               "images beside depth images are found by name");
  io::installTempCleanup();
  try {
    const GripperProfile gripper = gripperOrDefault(gripper_path);
    const auto camera = cameraOrNone(camera_path);
    PlannerParams params;
    params.sensor = sensorOption(sensor_name, camera.get());
    params.threads = threads;
    params.edges.open_gaps_are_dd = !no_open_gaps;
    std::unique_ptr<Extrinsics> extrinsics;
    if (!extrinsics_path.empty()) {
      extrinsics = std::make_unique<Extrinsics>(io::loadExtrinsics(extrinsics_path));
      params.scene.robot = *extrinsics; // its workspace box, when it has one
    }
    if (!depth_range.empty()) {
      params.scene.workspace_min_depth_m = depth_range[0];
      params.scene.workspace_max_depth_m = depth_range[1];
      const std::string e = params.scene.validate();
      if (!e.empty())
        throw io::InputError("--workspace-depth " + std::to_string(depth_range[0]) +
                             " " + std::to_string(depth_range[1]) +
                             ": expected 0 <= MIN < MAX metres");
    }
    const GraspPlanner planner(params, gripper);
    std::error_code ec;
    if (!fs::is_directory(input, ec)) {
      const bool to_stdout = output == "-";
      if (!to_stdout)
        io::checkOutputFile(output, "-o");
      if (!overlay.empty())
        io::checkOutputFile(overlay, "--overlay");
      const Counts n = processOne(
          planner, camera.get(), input, [&] { return std::make_pair(output, overlay); },
          top, extrinsics.get(), colour);
      if (!common.quiet) {
        // With -o - the document is standard output: the summary goes to stderr.
        std::ostream& say = to_stdout ? std::cerr : std::cout;
        say << "wrote " << (to_stdout ? "standard output" : output) << " (";
        if (n.written < n.found)
          say << n.written << " of " << n.found << " grasps found";
        else
          say << n.found << " grasps";
        say << ")";
        if (!overlay.empty())
          say << ", overlay " << overlay;
        say << "\n";
      }
      return 0;
    }
    if (output == "-")
      throw io::InputError("-o -: standard output takes one file's document; " + input +
                           " is a folder");
    std::vector<std::string> files = findPcdFiles(input);
    if (camera) {
      const std::vector<std::string> images = findDepthImageFiles(input);
      files.insert(files.end(), images.begin(), images.end());
      std::sort(files.begin(), files.end());
    }
    if (files.empty())
      throw io::InputError(input + ": no .pcd files in folder" +
                           (camera ? " (and no *depth*.png/.tif images)" : ""));
    makeOutputFolder(output, "-o");
    if (!overlay.empty())
      makeOutputFolder(overlay, "--overlay");
    std::size_t failed = 0, grasps = 0;
    for (std::size_t k = 0; k < files.size(); ++k) {
      progress(k, files.size(), files[k]);
      const fs::path rel(files[k]);
      try {
        const auto names = [&] {
          return std::make_pair(
              io::outputUnder(output, rel, ".json"),
              overlay.empty() ? std::string() : io::outputUnder(overlay, rel, ".png"));
        };
        grasps += processOne(planner, camera.get(), (fs::path(input) / rel).string(),
                             names, top, extrinsics.get())
                      .written;
      } catch (const std::exception& e) {
        ++failed;
        std::cerr << "\nedgegrasp_pcd: skipped " << e.what() << "\n";
      }
    }
    progress(files.size(), files.size(), "done");
    if (!common.quiet)
      std::cout << "processed " << files.size() - failed << "/" << files.size()
                << " files, " << failed << " failed, " << grasps
                << " grasps written; results in " << output << "\n";
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_pcd: " << e.what() << "\n";
    return 1;
  }
}

} // namespace cli
} // namespace edgegrasp
