#include "app_common.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/sim/report.h>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

namespace edgegrasp {
namespace cli {

namespace fs = std::filesystem;

namespace {

// Scene files named on the command line, folders searched recursively for .yaml.
std::vector<sim::SceneInput>
loadScenes(const std::vector<std::string>& inputs)
{
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (fs::recursive_directory_iterator it(in, ec), end; !ec && it != end;
           it.increment(ec))
        if (it->is_regular_file() && it->path().extension() == ".yaml")
          found.push_back(it->path().string());
      if (ec)
        throw io::InputError(in + ": cannot list folder (" + ec.message() + ")");
      if (found.empty())
        throw io::InputError(in + ": no .yaml scene files in folder");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    }
    else
      files.push_back(in);
  }
  std::vector<sim::SceneInput> scenes;
  std::map<std::string, std::string> seen;
  for (const std::string& f : files) {
    sim::SceneInput s;
    s.name = fs::path(f).stem().string();
    // Results, overlays and frames are named by the scene: two files of one name would
    // overwrite each other.
    const auto dup = seen.emplace(s.name, f);
    if (!dup.second)
      throw io::InputError(f + ": scene name '" + s.name + "' is also " +
                           dup.first->second + "'s; give scenes distinct file names");
    s.kind = sim::sceneKindFromName(s.name);
    s.scene = io::loadScene(f);
    scenes.push_back(s);
  }
  return scenes;
}

void
checkWritableFolder(const std::string& dir)
{
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw io::InputError(dir + ": cannot create the output folder" +
                         (ec ? " (" + ec.message() + ")" : std::string()));
  if (access(dir.c_str(), W_OK) != 0)
    throw io::InputError(dir + ": output folder is not writable");
}

} // namespace

int
runSim(int argc, char** argv)
{
  CLI::App app{
      "Execute planned grasps in a MuJoCo simulation of the scene: single objects, "
      "clutter clearing and robustness under pose perturbations."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::vector<std::string> inputs;
  std::string output, gripper_path, physics_path, modes = "single,clutter,robust",
                                                  opening = "planned";
  sim::ExperimentOptions opt;
  double sigma_mm = 5.0;
  bool no_overlays = false;
  app.add_option("scenes", inputs, "scene YAML files or folders (searched recursively)")
      ->required();
  app.add_option("-o,--output", output,
                 "report folder: trials.jsonl, summary.json, report.md, pictures")
      ->required();
  app.add_option("--gripper", gripper_path,
                 "gripper profile: a shipped name (robotiq_2f85, ...) or a YAML file "
                 "(default: Baxter 2–7 cm)");
  app.add_option(
      "--physics", physics_path,
      "physics profile YAML (default: samples/physics/default.yaml's values)");
  app.add_option("--modes", modes, "comma-separated: single, clutter, robust")
      ->capture_default_str();
  app.add_option("--top", opt.top_k, "single objects: ranks executed per pose")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--poses", opt.poses, "single objects: poses per object")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  app.add_option("--perturbations", opt.perturbations,
                 "robustness: perturbed runs of each rank-1 grasp")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--sigma-mm", sigma_mm, "robustness: position sigma per axis (mm)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--sigma-deg", opt.sigma_deg,
                 "robustness: rotation sigma per axis (deg)")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  app.add_option("--clutter-min-objects", opt.clutter_min_objects,
                 "clutter clearing on scenes with at least this many objects")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option(
         "--opening", opening,
         "pre-grasp jaw opening: planned (the grasp's pregrasp_opening_m), tight "
         "(width + 2 clearance) or full")
      ->check(CLI::IsMember({"planned", "tight", "full"}))
      ->capture_default_str();
  app.add_option("--seed", opt.seed, "seed of the perturbations")
      ->capture_default_str();
  app.add_option("--threads", opt.threads, "worker threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_flag("--fixed-insertion", opt.fixed_insertion,
               "insert the fingers only the profile's finger_insertion_m, not the "
               "grasp's planned insertion_m");
  app.add_flag("--no-overlays", no_overlays, "write no overlay pictures");
  bool frames = false;
  app.add_flag("--frames", frames,
               "also write the pictured frames as labelled PCDs to DIR/frames (for "
               "edgegrasp_eval)");
  io::installTempCleanup();
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  try {
    opt.single = opt.clutter = opt.robust = false;
    std::stringstream ms(modes);
    for (std::string m; std::getline(ms, m, ',');) {
      if (m == "single")
        opt.single = true;
      else if (m == "clutter")
        opt.clutter = true;
      else if (m == "robust")
        opt.robust = true;
      else
        throw io::InputError("--modes: expected single, clutter or robust, got '" + m +
                             "'");
    }
    if (!opt.single && !opt.clutter && !opt.robust)
      throw io::InputError("--modes: name at least one of single, clutter, robust");
    opt.sigma_m = sigma_mm / 1000.0;
    opt.opening = opening == "tight"  ? sim::ExperimentOptions::Opening::Tight
                  : opening == "full" ? sim::ExperimentOptions::Opening::Full
                                      : sim::ExperimentOptions::Opening::Planned;
    const GripperProfile gripper = gripperOrDefault(gripper_path);
    const sim::PhysicsProfile physics = physics_path.empty()
                                            ? sim::PhysicsProfile{}
                                            : sim::loadPhysicsProfile(physics_path);
    {
      const std::string bad = physics.validate();
      if (!bad.empty())
        throw io::InputError(bad);
    }
    const std::vector<sim::SceneInput> scenes = loadScenes(inputs);
    checkWritableFolder(output);
    if (!no_overlays) {
      opt.overlay_dir = (fs::path(output) / "overlays").string();
      checkWritableFolder(opt.overlay_dir);
    }
    if (frames) {
      opt.frame_dir = (fs::path(output) / "frames").string();
      checkWritableFolder(opt.frame_dir);
    }
    opt.progress = [&](std::size_t done, std::size_t total, const std::string& what) {
      progress(done, total, what);
    };
    sim::ExperimentResult result;
    std::string error;
    if (!sim::runExperiment(scenes, gripper, physics, PlannerParams{}, opt, result,
                            error))
      throw io::InputError(error);
    const nlohmann::json s = sim::writeReport(result, opt, gripper, physics, output);
    if (!common.quiet)
      std::cout << "edgegrasp_sim: " << result.trials.size() << " trials on "
                << scenes.size() << " scenes in "
                << s.at("timing").at("wall_total_s").get<double>()
                << " s; single rank 1 " << s.at("single").at("rank1").at("successes")
                << "/" << s.at("single").at("rank1").at("trials") << ", robust "
                << s.at("robust").at("trials").at("successes") << "/"
                << s.at("robust").at("trials").at("trials") << ", clutter attempts "
                << s.at("clutter").at("attempts").at("successes") << "/"
                << s.at("clutter").at("attempts").at("trials") << ", cleared "
                << s.at("clutter").at("cleared") << "/" << s.at("clutter").at("objects")
                << "; report in " << (fs::path(output) / "report.md").string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_sim: " << e.what() << "\n";
    return 1;
  }
}

} // namespace cli
} // namespace edgegrasp
