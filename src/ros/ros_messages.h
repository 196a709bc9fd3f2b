// ROS 1 messages to and from edgegrasp's types, free of any node or master, so that the
// node stays a thin file and a ROS 2 node could share the rules (the same fields, the
// same errors).
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/filters/organized_xyz.h>
#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>
#include <edgegrasp/robot.h>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

namespace edgegrasp {
namespace ros_io {

/**
 * The x, y, z fields of an organized cloud (height > 1) as the planner's frame; any
 * other fields (rgb, intensity, padding) are skipped. Returns false with `error` (one
 * sentence naming the field or size that is wrong) for an unorganized cloud, a missing
 * or non-FLOAT32 x/y/z field, big-endian data, or a row_step, point_step or data size
 * that does not hold width × height points. Never reads outside `cloud.data`.
 */
bool
cloudToXYZ(const sensor_msgs::PointCloud2& cloud, filters::OrganizedXYZ& xyz,
           std::string& error);

/**
 * Pinhole intrinsics from a CameraInfo's P (the projection of the rectified image,
 * which depth clouds are computed from), or from K when P is all zero; the frame size
 * is the message's, divided by its binning. Returns false with `error` when the focal
 * lengths are not positive and finite or the size is zero.
 */
bool
intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, CameraIntrinsics& camera,
                         std::string& error);

/** `transform` (child in parent, as tf2 gives it) as the camera's extrinsics. */
Extrinsics
extrinsicsFromTransform(const geometry_msgs::TransformStamped& transform);

geometry_msgs::Pose
poseMsg(const Pose& pose);

/** The TCP grasp pose of each grasp (robotPoses()), best first; in the extrinsics'
 * parent frame when `extrinsics` is given, else in the cloud's frame. */
geometry_msgs::PoseArray
graspPoseArray(const PlanResult& result, const GripperProfile& gripper,
               const Extrinsics* extrinsics, const std_msgs::Header& header);

/**
 * RViz markers of each grasp at its grasp pose: a DELETEALL first, then per grasp (rank
 * k, best first) two finger boxes and the palm box at the pre-grasp opening, coloured
 * from red (score 0) to green (score 1), and the rank as text 2 cm behind the palm
 * along the approach. Namespaces "fingers" (ids 2(k−1), 2(k−1)+1), "palm" and "rank"
 * (id k). Frames as graspPoseArray().
 */
visualization_msgs::MarkerArray
graspMarkers(const PlanResult& result, const GripperProfile& gripper,
             const Extrinsics* extrinsics, const std_msgs::Header& header);

} // namespace ros_io
} // namespace edgegrasp
