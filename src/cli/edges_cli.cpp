#include "app_common.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/output_files.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>

namespace edgegrasp {
namespace cli {

int
runEdges(int argc, char** argv)
{
  CLI::App app{"Label depth- and curvature-discontinuity edges of an organized PCD."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::string in_path, out_path, png_path;
  bool ticks = false;
  filters::EdgeParams p;
  std::string camera_path;
  app.add_option("input", in_path,
                 "organized PCD, or a 16-bit depth .png/.tif with --camera")
      ->required();
  app.add_option("--camera", camera_path,
                 "camera profile: a shipped name (kinect_v1, ...) or a YAML file "
                 "(needed for depth .png input)");
  app.add_option("-o,--output", out_path,
                 "PCD to write: the input plus a uint32 edge_label "
                 "field (see edge_label.h)")
      ->required();
  std::string sensor_name;
  app.add_option("--sensor", sensor_name,
                 sensorOptionHelp() +
                     "; the output cloud is then the pre-filtered one");
  app.add_option("--png", png_path, "also write a colour picture of the edge map");
  std::string colour;
  app.add_option("--color", colour,
                 "colour image registered to the input, under the picture's edges "
                 "(default: the *color* image beside a *depth* image, else the "
                 "cloud's rgb, else depth)");
  app.add_flag("--ticks", ticks, "draw object-side ticks on DD edges in the picture");
  app.add_option("--depth-jump-ratio", p.depth_jump_ratio,
                 "DD jump threshold as a fraction "
                 "of depth")
      ->capture_default_str();
  app.add_option("--crease-angle-deg", p.crease_angle_deg, "CD seed bend angle (deg)")
      ->capture_default_str();
  addThreadsOption(app, p.threads);
  bool no_open_gaps = false;
  addOpenGapsOption(app, no_open_gaps);
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  if (const int rc = checkPngName(app, "--png", png_path); rc >= 0)
    return rc;
  io::installTempCleanup();
  try {
    io::checkOutputFile(out_path, "-o");
    if (!png_path.empty())
      io::checkOutputFile(png_path, "--png");
    const auto camera = cameraOrNone(camera_path);
    io::Frame frame = loadInput(in_path, camera.get(), colour);
    const SensorModel chosen = sensorOption(sensor_name, camera.get());
    const SensorModel& sensor =
        camera && camera->sensor.kind != SensorModel::Kind::Unspecified ? camera->sensor
                                                                        : chosen;
    p.open_gaps_are_dd = !no_open_gaps;
    const double focal = sensor.kind == SensorModel::Kind::Unspecified
                             ? 0.0
                             : frameFocalPx(frame.xyz, camera.get());
    p = applySensor(sensor, p, focal);
    std::string error = sensor.validate().empty() ? p.validate() : sensor.validate();
    if (!error.empty())
      throw io::InputError(error);
    std::vector<std::uint32_t> labels;
    const auto t0 = std::chrono::steady_clock::now();
    prefilterDepth(sensor, p, frame.xyz, focal);
    if (!filters::labelEdges(frame.xyz, p, labels, error))
      throw io::InputError(in_path + ": " + error);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
            .count();
    io::OutputSet out; // the PCD and the picture appear together or not at all
    io::saveWithEdgeLabels(frame, labels, out_path, out);
    if (!png_path.empty())
      io::writePng(io::renderEdgeImage(frame.xyz, labels, ticks,
                                       frame.has_rgb ? &frame.rgb : nullptr),
                   png_path, out);
    out.commit();
    std::size_t count[5] = {0, 0, 0, 0, 0};
    for (std::uint32_t l : labels)
      for (std::uint32_t t :
           {filters::EDGE_DD, filters::EDGE_DD_OCCLUDED, filters::EDGE_CD_CONVEX,
            filters::EDGE_CD_CONCAVE, filters::EDGE_NAN_BOUNDARY})
        if (l & t)
          ++count[filters::edgeTypeIndex(t)];
    if (!common.quiet)
      std::cout << "wrote " << out_path << ": DD " << count[0] << ", DD occluded "
                << count[1] << ", CD convex " << count[2] << ", CD concave " << count[3]
                << ", NaN boundary " << count[4] << " px in " << ms << " ms\n";
    if (!png_path.empty() && !common.quiet)
      std::cout << "edge picture: " << png_path << "\n";
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_edges: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

} // namespace cli
} // namespace edgegrasp
