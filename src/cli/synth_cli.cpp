#include <edgegrasp/cli/cli.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/scene.h>

#include <CLI/CLI.hpp>

#include <iostream>

namespace edgegrasp {
namespace cli {

int
runSynth(int argc, char** argv)
{
  CLI::App app{
      "Render a synthetic table-top scene (YAML) into an organized PCD with mOSD "
      "labels (0 invalid, 1 table, 20, 30, ... objects)."};
  std::string scene_path, out_path, gt_path;
  int seed = -1;
  app.add_option("scene", scene_path, "scene description (samples/scenes/*.yaml)")
      ->required();
  app.add_option("-o,--output", out_path, "organized PCD to write")->required();
  app.add_option("--gt-edges", gt_path,
                 "also write the ground-truth edge picture (PNG)");
  app.add_option("--seed", seed, "override the noise seed")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    synth::Scene scene = io::loadScene(scene_path);
    if (seed >= 0)
      scene.noise.seed = static_cast<std::uint32_t>(seed);
    synth::Rendering r;
    std::string error;
    if (!synth::render(scene, r, error))
      throw io::InputError(scene_path + ": " + error);
    io::saveOrganized(r.xyz, &r.labels, out_path);
    if (!gt_path.empty())
      io::writePng(io::renderEdgeImage(r.xyz, r.gt_edges, true), gt_path);
    std::cout << "wrote " << out_path << " (" << r.xyz.width << " x " << r.xyz.height
              << ", " << scene.objects.size() << " objects)\n";
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_synth: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

} // namespace cli
} // namespace edgegrasp
