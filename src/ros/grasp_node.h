// The ROS 1 node edgegrasp_ros (apps/edgegrasp_ros.cpp): organized PointCloud2 in, the
// planner's ranked grasps out as TCP poses, RViz markers and the JSON document.
#pragma once

#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/robot.h>

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace edgegrasp {
namespace ros_node {

/** The node's private parameters (README, "ROS 1 node"), read once at start-up. */
struct NodeConfig {
  GripperProfile gripper;
  /** The `camera` parameter's profile; unset: camera_info when it arrives (and
   * use_camera_info), else intrinsics recovered from each cloud. */
  std::optional<CameraIntrinsics> camera;
  bool use_camera_info = true;
  PlannerParams params;
  /** Grasps published per frame, best first; 0 = all. */
  int max_grasps = 10;
  /** Poses are published in this frame (tf2 at the cloud's stamp); empty = the cloud's
   * frame. */
  std::string target_frame;
  double tf_timeout_s = 0.1;
  /** A box in the output frame (target_frame, else the camera frame). */
  bool has_workspace = false;
  Eigen::Vector3d workspace_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d workspace_max = Eigen::Vector3d::Zero();
  /** Plan every frame; false: only the next frame after a trigger. */
  bool continuous = true;
};

/** Reads and checks the private parameters; io::InputError naming the parameter and
 * what was expected. */
NodeConfig
readConfig(const ros::NodeHandle& private_nh);

class GraspNode {
public:
  /** Subscribes `points` (queue of one, newest frame wins, planned on a thread of its
   * own) and `camera_info` in `nh`'s namespace; advertises `grasps`, `grasp_markers`,
   * `grasps_json`, and the trigger service `~plan_next` and topic `~trigger`. */
  GraspNode(ros::NodeHandle nh, ros::NodeHandle private_nh, NodeConfig config);
  ~GraspNode();

  GraspNode(const GraspNode&) = delete;
  GraspNode&
  operator=(const GraspNode&) = delete;

private:
  void
  onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud);
  /** Plans one cloud and publishes; false (logged) when it gave no result. */
  bool
  planCloud(const sensor_msgs::PointCloud2& cloud);
  void
  onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info);
  bool
  onPlanNext(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void
  onTrigger(const std_msgs::EmptyConstPtr& msg);
  /** The extrinsics of this cloud: tf2's target ← cloud frame at the stamp, or the
   * identity in the cloud's frame; false (logged) when tf2 has no transform. */
  bool
  extrinsicsFor(const std_msgs::Header& header, Extrinsics& out);

  NodeConfig config_;
  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue cloud_queue_;
  std::unique_ptr<ros::AsyncSpinner> cloud_spinner_;
  ros::Subscriber cloud_sub_, info_sub_, trigger_sub_;
  ros::ServiceServer plan_next_srv_;
  ros::Publisher poses_pub_, markers_pub_, json_pub_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  std::mutex info_mutex_;
  std::optional<CameraIntrinsics> info_camera_;
  std::string info_error_;
  std::atomic<bool> armed_{false};
  std::size_t frames_ = 0, rejected_ = 0;
  bool warned_info_size_ = false;
};

} // namespace ros_node
} // namespace edgegrasp
