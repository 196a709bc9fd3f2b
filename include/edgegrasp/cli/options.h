/**
 * \file options.h
 * \brief Shared pieces of the command-line programs: profile loading, file discovery, a
 *        progress bar.
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/gripper.h>
#include <edgegrasp/io/cloud_io.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace edgegrasp {
namespace cli {

/** Gripper by shipped name (io/shipped_profiles.h) or from a YAML file, or the Baxter
 * default when empty. */
GripperProfile
gripperOrDefault(const std::string& name_or_path);

/** Camera by shipped name or from a YAML file; null when empty (intrinsics are then
 * recovered). */
std::unique_ptr<CameraIntrinsics>
cameraOrNone(const std::string& name_or_path);

/** The sensor named by a --sensor option (a SensorModel preset), unspecified when
 * `name` is empty. InputError for an unknown name, or when `camera` (a loaded profile)
 * names a sensor of its own. */
SensorModel
sensorOption(const std::string& name, const CameraIntrinsics* camera);

/** "sensor preset whose noise sets the edge thresholds (kinect_v1, ...)". */
std::string
sensorOptionHelp();

/** The frame in `path`: an organized PCD, or a 16-bit depth PNG/TIFF turned into one
 * with `camera` (required for image input; InputError naming the file otherwise).
 * Colour for pictures from `colour` when given (any input; a bad one is an error),
 * else for a depth image from the colour image beside it (io::colourBeside) when that
 * one has the depth's size. */
io::Frame
loadInput(const std::string& path, const CameraIntrinsics* camera,
          const std::string& colour = "");

/** Every entry named *.pcd below `dir` (files, links, and anything else so named: the
 * reader names what is wrong with it), sorted, as lexical paths relative to `dir`. */
std::vector<std::string>
findPcdFiles(const std::string& dir);

/** Every *.png, *.tif, *.tiff below `dir` with "depth" in its name (depth images
 * beside colour ones), sorted, as lexical paths relative to `dir`. */
std::vector<std::string>
findDepthImageFiles(const std::string& dir);

/** Create the output folder `dir` when missing; InputError naming the option `what`
 * when the name is empty or something other than a folder is there. */
void
makeOutputFolder(const std::string& dir, const std::string& what);

/** "\r[=====>    ] k/n name" on stderr, a newline at the end; nothing unless stderr is
 * a terminal and not -q (app_common.h). */
void
progress(std::size_t done, std::size_t total, const std::string& name);

} // namespace cli
} // namespace edgegrasp
