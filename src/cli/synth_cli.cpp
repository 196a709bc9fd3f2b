#include "app_common.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/benchmark_set.h>
#include <edgegrasp/synth/scene.h>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <map>

namespace edgegrasp {
namespace cli {

int
runSynth(int argc, char** argv)
{
  CLI::App app{
      "Render synthetic table-top scenes (YAML) into organized PCDs with mOSD labels "
      "(0 invalid, 1 table, 20, 30, ... objects)."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::vector<std::string> scenes;
  std::string out_path, gt_path, set_dir;
  int seed = -1;
  app.add_option("scenes", scenes, "scene descriptions (YAML)");
  app.add_option(
      "-o,--output", out_path,
      "PCD to write (one scene), or a folder receiving <name>.pcd and a copy of "
      "<name>.yaml, the ground truth edgegrasp_eval reads (several scenes)");
  app.add_option("--gt-edges", gt_path,
                 "also write the ground-truth edge picture (one scene)");
  std::string depth_path, camera_out;
  app.add_option("--depth-image", depth_path,
                 "also write the depth as a 16-bit .png or .tif in the camera's "
                 "depth_unit_m (one scene; the RGB-D datasets' format)");
  app.add_option("--camera-profile", camera_out,
                 "also write the scene's camera as a profile YAML, the --camera of "
                 "the other programs for that depth image (one scene)");
  app.add_option("--seed", seed, "override the noise seed (default: the scene's own)")
      ->transform(nonNegative())
      ->default_str("");
  std::string sensor_name;
  app.add_option("--sensor", sensor_name,
                 std::string("render every scene with this sensor's noise (") +
                     SensorModel::presetNames() + "); turns the noise on")
      ->check(CLI::IsMember(
          {"kinect_v1", "kinect_one", "realsense_d415", "realsense_d435"}));
  app.add_option("--write-benchmark-set", set_dir,
                 "write the synthetic benchmark scene list (YAML) into this folder");
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  namespace fs = std::filesystem;
  if (const int rc = checkPngName(app, "--gt-edges", gt_path); rc >= 0)
    return rc;
  if (!depth_path.empty() && depth_path != "-" && !io::isDepthImagePath(depth_path))
    return usageError(app, "--depth-image " + depth_path +
                               ": the name must end in .png, .tif or .tiff");
  if ((scenes.size() > 1 || (!out_path.empty() && fs::is_directory(out_path))) &&
      (!gt_path.empty() || !depth_path.empty() || !camera_out.empty()))
    return usageError(
        app, "--gt-edges, --depth-image and --camera-profile need a single scene");
  io::installTempCleanup();
  try {
    if (!set_dir.empty()) {
      makeOutputFolder(set_dir, "--write-benchmark-set");
      const auto set = synth::benchmarkSet();
      for (const auto& ns : set)
        io::saveScene(ns.scene, (fs::path(set_dir) / (ns.name + ".yaml")).string(),
                      "edgegrasp synthetic benchmark scene (edgegrasp_synth "
                      "--write-benchmark-set)");
      if (!common.quiet)
        std::cout << "wrote " << set.size() << " scenes to " << set_dir << "\n";
      if (scenes.empty())
        return 0;
    }
    if (scenes.empty() || out_path.empty())
      throw io::InputError(
          "give SCENE.yaml ... and -o OUTPUT (or --write-benchmark-set DIR)");
    const bool many = scenes.size() > 1 || fs::is_directory(out_path);
    if (many && (!gt_path.empty() || !depth_path.empty() || !camera_out.empty()))
      throw io::InputError(
          "--gt-edges, --depth-image and --camera-profile need a single scene");
    if (many)
      makeOutputFolder(out_path, "-o");
    else {
      io::checkOutputFile(out_path, "-o");
      if (!gt_path.empty())
        io::checkOutputFile(gt_path, "--gt-edges");
      if (!depth_path.empty())
        io::checkOutputFile(depth_path, "--depth-image");
      if (!camera_out.empty())
        io::checkOutputFile(camera_out, "--camera-profile");
    }
    std::map<std::string, std::string> stems; // outputs are named by the scene's stem
    for (const std::string& scene_path : scenes) {
      const auto dup = stems.emplace(fs::path(scene_path).stem().string(), scene_path);
      if (many && !dup.second)
        throw io::InputError(scene_path + ": scene name '" + dup.first->first +
                             "' is also " + dup.first->second +
                             "'s; give scenes distinct file names");
    }
    for (const std::string& scene_path : scenes) {
      synth::Scene scene = io::loadScene(scene_path);
      if (seed >= 0)
        scene.noise.seed = static_cast<std::uint32_t>(seed);
      if (!sensor_name.empty()) {
        SensorModel::preset(sensor_name, scene.camera.sensor);
        scene.noise.enabled = true;
      }
      synth::Rendering r;
      std::string error;
      if (!synth::render(scene, r, error))
        throw io::InputError(scene_path + ": " + error);
      const std::string stem = fs::path(scene_path).stem().string();
      const std::string pcd =
          many ? (fs::path(out_path) / (stem + ".pcd")).string() : out_path;
      io::OutputSet out; // the cloud and its ground truth appear together
      io::saveOrganized(r.xyz, &r.labels, pcd, out);
      if (!gt_path.empty())
        io::writePng(io::renderEdgeImage(r.xyz, r.gt_edges, true), gt_path, out);
      if (!depth_path.empty() &&
          io::writeDepthImage(r.xyz, scene.camera, depth_path, out))
        throw io::InputError(depth_path + ": depths beyond 16 bits of " +
                             std::to_string(scene.camera.depth_unit_m) +
                             " m; nothing written");
      if (!camera_out.empty())
        out.writeText(camera_out,
                      io::cameraProfileText(scene.camera, stem + "_camera",
                                            "camera of scene " + scene_path +
                                                " (edgegrasp_synth --camera-profile)"));
      if (many)
        io::saveScene(scene, (fs::path(out_path) / (stem + ".yaml")).string(),
                      "ground truth of " + stem + ".pcd", out);
      out.commit();
      if (!common.quiet)
        std::cout << "wrote " << pcd << " (" << r.xyz.width << " x " << r.xyz.height
                  << ", " << scene.objects.size() << " objects)\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_synth: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

} // namespace cli
} // namespace edgegrasp
