// edgegrasp_view: the cloud and the gripper at each grasp in 3D (PCL's visualizer),
// with keys to step through the ranks, or an off-screen screenshot for reports.
#include "../io/read_file.h"
#include "app_common.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/overlay.h>
#include <edgegrasp/robot.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <pcl/visualization/pcl_visualizer.h>

#include <X11/Xlib.h>
#include <vtkImageData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace edgegrasp {
namespace cli {

namespace {

// What the viewer draws of one grasp.
struct Shown {
  int rank = 0;
  double score = 0, width_m = 0, opening_m = 0, insertion_m = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero(),
                  approach = Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

Eigen::Vector3d
vec3(const nlohmann::json& j)
{
  if (!j.is_array() || j.size() != 3)
    throw std::invalid_argument("expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// The grasps of an edgegrasp.grasps/1 document, and its gripper.
std::vector<Shown>
graspsFromJson(const std::string& path, int width, int height, GripperProfile& gripper,
               double& fy)
{
  nlohmann::json doc;
  try {
    const io::FileBytes b = io::readRegularFile(path, 64u << 20, true);
    doc = nlohmann::json::parse(b.data.get(), b.data.get() + b.size);
  } catch (const nlohmann::json::exception& e) {
    throw io::InputError(path + ": not JSON (" + e.what() + ")");
  }
  std::string key = "schema";
  try {
    if (doc.at("schema") != "edgegrasp.grasps/1")
      throw io::InputError(path + ": key 'schema': expected \"edgegrasp.grasps/1\"");
    key = "camera";
    const auto& cam = doc.at("camera");
    if (cam.at("width") != width || cam.at("height") != height)
      throw io::InputError(path + ": its grasps are for a " +
                           std::to_string(cam.at("width").get<int>()) + "x" +
                           std::to_string(cam.at("height").get<int>()) +
                           " frame, the cloud is " + std::to_string(width) + "x" +
                           std::to_string(height));
    fy = cam.at("fy").get<double>();
    key = "gripper";
    const auto& g = doc.at("gripper");
    gripper.name = g.at("name").get<std::string>();
    gripper.finger_width_m = g.at("finger_width_m").get<double>();
    gripper.finger_thickness_m = g.at("finger_thickness_m").get<double>();
    gripper.finger_length_m = g.at("finger_length_m").get<double>();
    gripper.palm_thickness_m = g.at("palm_thickness_m").get<double>();
    gripper.pregrasp_backoff_m = g.at("pregrasp_backoff_m").get<double>();
    // Documents before three-finger hands have no `kind`: parallel.
    if (g.contains("kind") && g.at("kind") == "three_finger") {
      gripper.kind = GripperProfile::Kind::ThreeFinger;
      ThreeFingerLayout& t = gripper.three;
      const std::string layout = g.at("layout").get<std::string>();
      if (layout != "opposed" && layout != "centric")
        throw std::invalid_argument("layout: expected opposed or centric");
      t.kind = layout == "centric" ? ThreeFingerLayout::Kind::Centric
                                   : ThreeFingerLayout::Kind::Opposed;
      t.spread_deg = g.at("spread_deg").get<double>();
      t.finger_spacing_m = g.at("finger_spacing_m").get<double>();
      if (!(std::isfinite(t.spread_deg) && std::isfinite(t.finger_spacing_m) &&
            t.finger_spacing_m >= 0 && t.finger_spacing_m < 1))
        throw std::invalid_argument("spread_deg/finger_spacing_m: expected finite, "
                                    "spacing in [0, 1) m");
    }
    for (const double v :
         {gripper.finger_width_m, gripper.finger_thickness_m, gripper.finger_length_m})
      if (!(std::isfinite(v) && v > 0 && v < 1))
        throw std::invalid_argument("finger sizes: expected 0 < size < 1 m");
    key = "grasps";
    if (!doc.at("grasps").is_array())
      throw io::InputError(path + ": key 'grasps': expected a list");
    std::vector<Shown> out;
    for (std::size_t k = 0; k < doc.at("grasps").size(); ++k) {
      key = "grasps[" + std::to_string(k) + "]";
      const auto& j = doc.at("grasps")[k];
      Shown s;
      s.rank = j.at("rank").get<int>();
      s.score = j.at("score").get<double>();
      s.width_m = j.at("width_m").get<double>();
      s.opening_m = j.at("pregrasp_opening_m").get<double>();
      s.insertion_m = j.at("insertion_m").get<double>();
      s.position = vec3(j.at("position"));
      s.approach = vec3(j.at("approach"));
      const auto& q = j.at("orientation_xyzw");
      const Eigen::Quaterniond o(q.at(3).get<double>(), q.at(0).get<double>(),
                                 q.at(1).get<double>(), q.at(2).get<double>());
      if (!o.coeffs().allFinite() || std::abs(o.norm() - 1.0) > 1e-3)
        throw std::invalid_argument("orientation_xyzw: expected a unit quaternion");
      s.orientation = o.normalized();
      out.push_back(s);
    }
    return out;
  } catch (const io::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw io::InputError(path + ": key '" + key + "': " + e.what());
  }
}

std::vector<Shown>
graspsFromPlan(const PlanResult& r)
{
  std::vector<Shown> out;
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    const Grasp& g = r.grasps[k];
    Shown s;
    s.rank = static_cast<int>(k) + 1;
    s.score = g.score;
    s.width_m = g.width_m;
    s.opening_m = g.pregrasp_opening_m;
    s.insertion_m = g.insertion_m;
    s.position = g.position;
    s.approach = g.approach;
    s.orientation = g.orientation;
    out.push_back(s);
  }
  return out;
}

class Scene3D {
public:
  Scene3D(pcl::visualization::PCLVisualizer& viewer, const GripperProfile& gripper,
          const std::vector<Shown>& grasps)
  : viewer_(viewer), gripper_(gripper), grasps_(grasps)
  {}

  // Every grasp (the highlighted one opaque, the others faint), or the highlighted one
  // alone; the pre-grasp pose as a ghost when asked.
  void
  draw(int highlighted, bool all, bool ghosts)
  {
    viewer_.removeAllShapes();
    for (std::size_t k = 0; k < grasps_.size(); ++k) {
      const bool on = static_cast<int>(k) == highlighted;
      if (!on && !all)
        continue;
      drawHand(grasps_[k], on ? 0.95 : 0.35, 0.0, "g" + std::to_string(k));
      if (ghosts && on)
        drawHand(grasps_[k], 0.18, gripper_.pregrasp_backoff_m,
                 "ghost" + std::to_string(k));
    }
    std::ostringstream text;
    if (grasps_.empty())
      text << "no grasps";
    else {
      const Shown& s = grasps_[highlighted];
      text.setf(std::ios::fixed);
      text.precision(2);
      text << "grasp " << s.rank << " of " << grasps_.size() << "   score " << s.score
           << "   width " << s.width_m * 100 << " cm   opening " << s.opening_m * 100
           << " cm   (" << gripper_.name << ")";
    }
    viewer_.addText(text.str(), 10, 30, 16, 1, 1, 1, "caption");
    viewer_.addText("n / p: next / previous rank   a: all / one   g: pre-grasp ghost   "
                    "q: quit",
                    10, 10, 12, 0.7, 0.7, 0.7, "keys");
  }

private:
  void
  drawHand(const Shown& s, double opacity, double back_m, const std::string& id)
  {
    const double v = std::clamp(s.score, 0.0, 1.0);
    const Eigen::Vector3d origin = s.position - back_m * s.approach;
    const std::vector<HandBox> boxes = handBoxes(gripper_, s.opening_m, s.insertion_m);
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const std::string name = id + "_" + std::to_string(b);
      const Eigen::Vector3d c = origin + s.orientation * boxes[b].centre;
      const Eigen::Quaterniond q = s.orientation * boxes[b].rotation;
      viewer_.addCube(c.cast<float>(), q.cast<float>(), boxes[b].size.x(),
                      boxes[b].size.y(), boxes[b].size.z(), name);
      viewer_.setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_COLOR,
                                          1.0 - v, v, 0.15, name);
      viewer_.setShapeRenderingProperties(pcl::visualization::PCL_VISUALIZER_OPACITY,
                                          opacity, name);
      viewer_.setShapeRenderingProperties(
          pcl::visualization::PCL_VISUALIZER_REPRESENTATION,
          pcl::visualization::PCL_VISUALIZER_REPRESENTATION_SURFACE, name);
    }
    if (back_m == 0.0) {
      const Eigen::Vector3d label =
          origin +
          s.orientation * Eigen::Vector3d(0, 0,
                                          s.insertion_m - gripper_.finger_length_m -
                                              gripper_.palm_thickness_m - 0.02);
      pcl::PointXYZ p(label.x(), label.y(), label.z());
      viewer_.addText3D(std::to_string(s.rank), p, 0.015, 1, 1, 1, id + "_rank");
    }
  }

  pcl::visualization::PCLVisualizer& viewer_;
  const GripperProfile& gripper_;
  const std::vector<Shown>& grasps_;
};

// The cloud's own colours, else grey shaded by depth (near bright).
pcl::PointCloud<pcl::PointXYZRGB>::Ptr
colouredCloud(const io::Frame& f)
{
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr c(new pcl::PointCloud<pcl::PointXYZRGB>);
  float zmin = INFINITY, zmax = -INFINITY;
  for (std::size_t i = 0; i < f.xyz.size(); ++i)
    if (f.xyz.finite(i)) {
      zmin = std::min(zmin, f.xyz.z[i]);
      zmax = std::max(zmax, f.xyz.z[i]);
    }
  c->reserve(f.xyz.size());
  for (std::size_t i = 0; i < f.xyz.size(); ++i) {
    if (!f.xyz.finite(i))
      continue;
    pcl::PointXYZRGB p;
    p.x = f.xyz.x[i];
    p.y = f.xyz.y[i];
    p.z = f.xyz.z[i];
    if (f.has_rgb) {
      p.r = (f.rgb[i] >> 16) & 0xFF;
      p.g = (f.rgb[i] >> 8) & 0xFF;
      p.b = f.rgb[i] & 0xFF;
    }
    else {
      const float t = zmax > zmin ? (p.z - zmin) / (zmax - zmin) : 0.0f;
      p.r = p.g = p.b = static_cast<std::uint8_t>(150 - 90 * t);
    }
    c->push_back(p);
  }
  return c;
}

// The render window's pixels (RGB, bottom row first in VTK) as a BGR picture.
cv::Mat
grab(pcl::visualization::PCLVisualizer& viewer)
{
  vtkSmartPointer<vtkWindowToImageFilter> w2i =
      vtkSmartPointer<vtkWindowToImageFilter>::New();
  w2i->SetInput(viewer.getRenderWindow());
  w2i->SetInputBufferTypeToRGB();
  w2i->ReadFrontBufferOff();
  w2i->Update();
  vtkImageData* img = w2i->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
  cv::Mat out(dims[1], dims[0], CV_8UC3);
  for (int v = 0; v < dims[1]; ++v)
    for (int u = 0; u < dims[0]; ++u) {
      const unsigned char* p =
          src + 3 * (static_cast<std::size_t>(dims[1] - 1 - v) * dims[0] + u);
      out.at<cv::Vec3b>(v, u) = cv::Vec3b(p[2], p[1], p[0]);
    }
  return out;
}

} // namespace

int
runView(int argc, char** argv)
{
  CLI::App app{
      "Show an organized cloud and the gripper at each grasp in 3D, or write a "
      "screenshot."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::string input, grasps_path, gripper_path, camera_path, sensor_name, screenshot;
  int top = 5, rank = 1;
  std::vector<int> size = {1024, 768};
  app.add_option("input", input,
                 "a .pcd file, or a 16-bit depth .png/.tif with --camera")
      ->required();
  app.add_option("--grasps", grasps_path,
                 "the edgegrasp_pcd document of this cloud (default: plan here)");
  app.add_option(
      "--gripper", gripper_path,
      "when planning here: a shipped gripper name or YAML (default: Baxter)");
  app.add_option("--camera", camera_path,
                 "a shipped camera name or YAML (default: intrinsics from the cloud)");
  app.add_option("--sensor", sensor_name, sensorOptionHelp());
  std::string colour;
  app.add_option("--color", colour,
                 "colour image registered to the input (default: the *color* image "
                 "beside a *depth* image, else the cloud's rgb, else depth)");
  app.add_option("--top", top, "grasps drawn, best first (0 = all)")
      ->transform(nonNegative());
  app.add_option("--rank", rank, "the grasp highlighted first (1 = best)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--screenshot", screenshot,
                 "write this PNG of the view (camera's viewpoint, every grasp, the "
                 "highlighted one with its pre-grasp ghost) and exit; needs an X "
                 "display, e.g. under xvfb-run");
  app.add_option("--size", size, "WIDTH HEIGHT of the window or the screenshot (px)")
      ->expected(2)
      ->check(CLI::Range(64, 8192));
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  if (const int rc = checkPngName(app, "--screenshot", screenshot); rc >= 0)
    return rc;
  io::installTempCleanup();
  try {
    // VTK aborts the process without an X server: ask first.
    const char* display = std::getenv("DISPLAY");
    Display* x = display && *display ? XOpenDisplay(nullptr) : nullptr;
    if (!x)
      throw io::InputError(std::string("no X display") +
                           (display && *display ? " at DISPLAY=" + std::string(display)
                                                : " (DISPLAY is unset)") +
                           ": run under xvfb-run for --screenshot, or on a desktop");
    XCloseDisplay(x);
    if (!screenshot.empty())
      io::checkOutputFile(screenshot, "--screenshot");
    const auto camera = cameraOrNone(camera_path);
    const io::Frame frame = loadInput(input, camera.get(), colour);
    GripperProfile gripper = gripperOrDefault(gripper_path);
    std::vector<Shown> grasps;
    double fy = camera ? camera->fy : 0.0;
    if (!grasps_path.empty())
      grasps =
          graspsFromJson(grasps_path, frame.xyz.width, frame.xyz.height, gripper, fy);
    else {
      PlannerParams params;
      params.sensor = sensorOption(sensor_name, camera.get());
      const GraspPlanner planner(params, gripper);
      PlanResult r;
      std::string error;
      if (!planner.plan(frame.xyz, camera.get(), r, error))
        throw io::InputError(input + ": " + error);
      grasps = graspsFromPlan(r);
      fy = r.camera.fy;
    }
    if (top > 0 && grasps.size() > static_cast<std::size_t>(top))
      grasps.resize(top);

    pcl::visualization::PCLVisualizer viewer("edgegrasp_view", screenshot.empty());
    if (!screenshot.empty())
      viewer.getRenderWindow()->SetOffScreenRendering(1);
    viewer.setSize(size[0], size[1]);
    viewer.setBackgroundColor(0.08, 0.08, 0.10);
    const auto cloud = colouredCloud(frame);
    pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB> rgb(cloud);
    viewer.addPointCloud<pcl::PointXYZRGB>(cloud, rgb, "cloud");
    // From above the depth camera, tilted 25° down onto the grasps (or the cloud's
    // middle): depth reads better than from the camera's own viewpoint, where every
    // approach points away from the eye. Optical frame, y down; the camera's vertical
    // field of view (the window's aspect sets the horizontal one).
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Shown& g : grasps)
      centre += g.position;
    if (!grasps.empty())
      centre /= static_cast<double>(grasps.size());
    else if (!cloud->empty()) {
      for (const auto& p : *cloud)
        centre += Eigen::Vector3d(p.x, p.y, p.z);
      centre /= static_cast<double>(cloud->size());
    }
    const double d = std::max(0.3, centre.norm()), tilt = 25.0 * M_PI / 180.0;
    const Eigen::Vector3d eye =
        centre + Eigen::Vector3d(0, -d * std::sin(tilt), -d * std::cos(tilt));
    viewer.setCameraPosition(eye.x(), eye.y(), eye.z(), centre.x(), centre.y(),
                             centre.z(), 0, -1, 0);
    if (fy <= 0)
      fy = 525.0;
    viewer.setCameraFieldOfView(2.0 * std::atan(0.5 * frame.xyz.height / fy));
    viewer.setShowFPS(false);
    viewer.setPointCloudRenderingProperties(
        pcl::visualization::PCL_VISUALIZER_POINT_SIZE, 2, "cloud");
    int highlighted = std::clamp(rank, 1, std::max<int>(1, grasps.size())) - 1;
    bool all = true, ghosts = true;
    Scene3D scene(viewer, gripper, grasps);
    scene.draw(highlighted, all, ghosts);

    if (!screenshot.empty()) {
      viewer.spinOnce(1, true);
      const cv::Mat img = grab(viewer);
      io::OutputSet out;
      io::writePng(img, screenshot, out);
      out.commit();
      if (!common.quiet)
        std::cout << "wrote " << screenshot << " (" << img.cols << "x" << img.rows
                  << ", " << grasps.size() << " grasps)\n";
      return 0;
    }
    // What is shown, in the window's corner and (unless -q) as a line on stdout for
    // every change: a log of the session, and what scripts and tests read.
    const auto status = [&] {
      std::ostringstream s;
      if (grasps.empty())
        s << "no grasps";
      else {
        const Shown& g = grasps[highlighted];
        s << "rank " << g.rank << " of " << grasps.size() << ": score " << std::fixed
          << std::setprecision(2) << g.score << ", width " << std::setprecision(1)
          << 100.0 * g.width_m << " cm; " << (all ? "all grasps" : "this grasp only")
          << ", pre-grasp " << (ghosts ? "shown" : "hidden");
      }
      return s.str();
    };
    const std::string keys = "n/p or arrows: next/previous rank, a: all, g: pre-grasp, "
                             "q: quit";
    viewer.addText(status(), 10, 28, 14, 1.0, 1.0, 1.0, "status");
    viewer.addText(keys, 10, 10, 12, 0.7, 0.7, 0.7, "keys");
    if (!common.quiet)
      std::cout << status() << std::endl;
    viewer.registerKeyboardCallback([&](const pcl::visualization::KeyboardEvent& e) {
      if (!e.keyDown() || grasps.empty())
        return;
      const std::string k = e.getKeySym();
      const int n = static_cast<int>(grasps.size());
      if (k == "n" || k == "Right")
        highlighted = (highlighted + 1) % n;
      else if (k == "p" || k == "Left")
        highlighted = (highlighted + n - 1) % n;
      else if (k == "a")
        all = !all;
      else if (k == "g")
        ghosts = !ghosts;
      else
        return;
      scene.draw(highlighted, all, ghosts);
      viewer.updateText(status(), 10, 28, 14, 1.0, 1.0, 1.0, "status");
      if (!common.quiet)
        std::cout << status() << std::endl;
    });
    while (!viewer.wasStopped())
      viewer.spinOnce(50);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_view: " << e.what() << "\n";
    return 1;
  }
}

} // namespace cli
} // namespace edgegrasp
