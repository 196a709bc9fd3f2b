#include "app_common.h"

#include <edgegrasp/cli/options.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/shipped_profiles.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace edgegrasp {
namespace cli {

namespace fs = std::filesystem;

GripperProfile
gripperOrDefault(const std::string& name_or_path)
{
  return name_or_path.empty() ? GripperProfile{}
                              : io::gripperByNameOrPath(name_or_path);
}

std::unique_ptr<CameraIntrinsics>
cameraOrNone(const std::string& name_or_path)
{
  if (name_or_path.empty())
    return nullptr;
  return std::make_unique<CameraIntrinsics>(io::cameraByNameOrPath(name_or_path));
}

SensorModel
sensorOption(const std::string& name, const CameraIntrinsics* camera)
{
  SensorModel s;
  if (name.empty())
    return s;
  if (!SensorModel::preset(name, s))
    throw io::InputError("--sensor: expected one of " +
                         std::string(SensorModel::presetNames()) + ", got '" + name +
                         "'");
  if (camera && camera->sensor.kind != SensorModel::Kind::Unspecified)
    throw io::InputError("--sensor " + name + " and the camera profile's sensor (" +
                         camera->sensor.name + ") conflict: give one of them");
  return s;
}

std::string
sensorOptionHelp()
{
  return std::string("depth sensor whose noise model sets the edge thresholds and "
                     "pre-filter (") +
         SensorModel::presetNames() +
         "); default: the camera profile's sensor block, else none";
}

io::Frame
loadInput(const std::string& path, const CameraIntrinsics* camera,
          const std::string& colour)
{
  if (!io::isDepthImagePath(path)) {
    io::Frame f = io::loadFrame(path);
    if (!colour.empty())
      io::loadColourImage(colour, f);
    return f;
  }
  if (!camera)
    throw io::InputError(path + ": a depth image needs --camera (a profile with its "
                                "intrinsics and depth_unit_m)");
  io::Frame f = io::loadDepthImage(path, *camera);
  if (!colour.empty())
    io::loadColourImage(colour, f);
  else if (const std::string beside = io::colourBeside(path); !beside.empty()) {
    // Pictures only: a neighbour that does not fit is passed over, not an error, but
    // said.
    try {
      io::loadColourImage(beside, f);
    } catch (const io::InputError& e) {
      f.has_rgb = false;
      f.rgb.clear();
      std::cerr << "warning: the colour image beside " << path
                << " is not used: " << e.what() << "\n";
    }
  }
  return f;
}

std::vector<std::string>
findPcdFiles(const std::string& dir)
{
  std::vector<std::string> out;
  std::error_code ec;
  // Names are taken lexically from inside the folder, never through links (a link's
  // target may lie anywhere), and every entry named *.pcd is listed, whatever it is:
  // a dangling link, a FIFO or a folder gets its own error from the reader instead of
  // being passed over in silence.
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end;
       it.increment(ec))
    // The temps an interrupted write of ours leaves (".NAME.tmp<hex>.pcd") are no
    // frames.
    if (it->path().extension() == ".pcd" &&
        !io::isTempName(it->path().filename().string()))
      out.push_back(it->path().lexically_relative(dir).string());
  if (ec)
    throw io::InputError(dir + ": cannot list folder (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string>
findDepthImageFiles(const std::string& dir)
{
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (io::isDepthImagePath(name) && name.find("depth") != std::string::npos)
      out.push_back(it->path().lexically_relative(dir).string());
  }
  if (ec)
    throw io::InputError(dir + ": cannot list folder (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

void
makeOutputFolder(const std::string& dir, const std::string& what)
{
  if (dir.empty())
    throw io::InputError(what + " '': an empty output folder name");
  if (dir == "-")
    throw io::InputError(what + " -: standard output is not a folder; name one");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw io::InputError(what + " " + dir + ": exists and is not a folder");
  if (!fs::exists(st) && !fs::create_directories(dir, ec) && ec)
    throw io::InputError(what + " " + dir + ": cannot create folder (" + ec.message() +
                         ")");
}

void
progress(std::size_t done, std::size_t total, const std::string& name)
{
  if (!progressEnabled())
    return;
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::cerr << "\r[" << std::string(filled, '=') << (filled < width ? ">" : "")
            << std::string(std::max(0, width - filled - 1), ' ') << "] " << done << "/"
            << total << " " << name << "\x1b[K";
  if (done == total)
    std::cerr << "\n";
  std::cerr.flush();
}

} // namespace cli
} // namespace edgegrasp
