/**
 * \file profiles.h
 * \brief Strict readers of gripper and camera profiles (samples/grippers,
 * samples/cameras).
 *
 * Gripper (every key optional except name; defaults are GripperProfile's):
 * \code{.yaml}
 * name: robotiq_2f85
 * min_opening_m: 0.0
 * max_opening_m: 0.085
 * finger_width_m: 0.022
 * finger_thickness_m: 0.009
 * finger_length_m: 0.045
 * finger_insertion_m: 0.012
 * clearance_m: 0.005
 * palm_thickness_m: 0.03
 * friction_coefficient: 0.6
 * pregrasp_backoff_m: 0.10
 * \endcode
 * Camera: `name` plus either `preset: kinect_v1 | kinect_one` or all of
 * width, height, fx, fy, cx, cy.
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/gripper.h>
#include <edgegrasp/robot.h>

#include <string>

namespace edgegrasp {
namespace io {

/** Throws InputError naming file and key: unknown key, duplicate, wrong type, out of
 * range. */
GripperProfile
loadGripperProfile(const std::string& path);

CameraIntrinsics
loadCameraProfile(const std::string& path);

/** The same from YAML text in memory; `name` stands for the file in messages. */
GripperProfile
parseGripperProfile(const std::string& name, const std::string& text);
CameraIntrinsics
parseCameraProfile(const std::string& name, const std::string& text);

/**
 * Camera extrinsics (the camera optical frame in the robot base frame) and an optional
 * workspace box in the base frame:
 * \code{.yaml}
 * parent_frame: base_link                  # optional, default base_link
 * child_frame: camera_depth_optical_frame  # optional
 * translation_m: [0.45, 0.0, 0.80]         # camera origin in the base frame
 * rotation_xyzw: [0.0, 0.924, -0.383, 0.0] # camera axes in the base frame (unit)
 * workspace: {min: [0.2, -0.4, -0.05], max: [0.9, 0.4, 0.5]}  # optional (m)
 * \endcode
 * A quaternion whose norm is off 1 by more than 1e-3 is refused (not silently
 * normalized): it is a typo, not a rounding.
 */
Extrinsics
loadExtrinsics(const std::string& path);
Extrinsics
parseExtrinsics(const std::string& name, const std::string& text);

/** `camera` as one YAML flow mapping (width, height, fx, fy, cx, cy, depth_unit_m when
 * not 0.001, and the sensor block), printed with 10 significant digits. */
std::string
cameraFlowMap(const CameraIntrinsics& camera);
/** A camera profile that loadCameraProfile reads back to `camera` (to 10 digits):
 * `# comment`, `name`, then the keys of cameraFlowMap. */
std::string
cameraProfileText(const CameraIntrinsics& camera, const std::string& name,
                  const std::string& comment);

} // namespace io
} // namespace edgegrasp
