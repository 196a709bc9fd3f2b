// The ROS 1 node edgegrasp_ros (grasp_node.h).
#include "grasp_node.h"
#include "ros_messages.h"

#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/grasp_json.h>
#include <edgegrasp/io/shipped_profiles.h>
#include <edgegrasp/sensor.h>

#include <geometry_msgs/PoseArray.h>
#include <ros/callback_queue.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <set>
#include <vector>

namespace edgegrasp {
namespace ros_node {

namespace {

using io::InputError;
using Clock = std::chrono::steady_clock;

double
msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

const char* const kParams[] = {"gripper",         "camera",        "use_camera_info",
                               "sensor",          "max_grasps",    "target_frame",
                               "tf_timeout",      "workspace_min", "workspace_max",
                               "workspace_depth", "continuous",    "open_gaps"};

std::string
knownParams()
{
  std::string s;
  for (const char* p : kParams)
    s += (s.empty() ? "" : ", ") + std::string(p);
  return s;
}

std::string
typeName(const XmlRpc::XmlRpcValue& v)
{
  switch (v.getType()) {
  case XmlRpc::XmlRpcValue::TypeBoolean: return "a boolean";
  case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
  case XmlRpc::XmlRpcValue::TypeDouble: return "a number";
  case XmlRpc::XmlRpcValue::TypeString: return "a string";
  case XmlRpc::XmlRpcValue::TypeArray: return "a list";
  case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
  default: return "another type";
  }
}

// One private parameter, checked for its type; false when it is not set.
class Params {
public:
  explicit Params(const ros::NodeHandle& nh) : nh_(nh) {}

  bool
  get(const std::string& key, XmlRpc::XmlRpcValue& v) const
  {
    return nh_.getParam(key, v);
  }
  std::string
  name(const std::string& key) const
  {
    return nh_.resolveName(key);
  }
  [[noreturn]] void
  fail(const std::string& key, const std::string& expected,
       const XmlRpc::XmlRpcValue& v) const
  {
    throw InputError("parameter " + name(key) + ": expected " + expected + ", got " +
                     typeName(v));
  }
  void
  text(const std::string& key, std::string& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
      fail(key, "a string", v);
    out = static_cast<std::string>(v);
  }
  void
  flag(const std::string& key, bool& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
      fail(key, "true or false", v);
    out = static_cast<bool>(v);
  }
  static bool
  number(XmlRpc::XmlRpcValue& v, double& out)
  {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
      out = static_cast<int>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
      out = static_cast<double>(v);
    else
      return false;
    return std::isfinite(out);
  }
  void
  real(const std::string& key, double& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (get(key, v) && !number(v, out))
      fail(key, "a finite number", v);
  }
  void
  integer(const std::string& key, int& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v))
      return;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt)
      fail(key, "an integer", v);
    out = static_cast<int>(v);
  }
  bool
  numbers(const std::string& key, int n, std::vector<double>& out) const
  {
    XmlRpc::XmlRpcValue v;
    if (!get(key, v))
      return false;
    const std::string want = "a list of " + std::to_string(n) + " numbers";
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != n)
      fail(key, want, v);
    out.assign(n, 0.0);
    for (int k = 0; k < n; ++k)
      if (!number(v[k], out[k]))
        fail(key, want, v[k]);
    return true;
  }

private:
  const ros::NodeHandle& nh_;
};

} // namespace

NodeConfig
readConfig(const ros::NodeHandle& pnh)
{
  // A mistyped or stale parameter would otherwise be ignored in silence.
  std::vector<std::string> all;
  if (ros::param::getParamNames(all)) {
    const std::string prefix = pnh.getNamespace() + "/";
    const std::set<std::string> known(std::begin(kParams), std::end(kParams));
    for (const std::string& p : all) {
      if (p.compare(0, prefix.size(), prefix) != 0)
        continue;
      const std::string key = p.substr(prefix.size());
      if (!known.count(key.substr(0, key.find('/'))))
        throw InputError("parameter " + p + " is unknown: expected " + knownParams());
    }
  }
  const Params in(pnh);
  NodeConfig c;
  std::string gripper, camera, sensor;
  try {
    in.text("gripper", gripper);
    if (!gripper.empty())
      c.gripper = io::gripperByNameOrPath(gripper);
  } catch (const io::UnknownProfileError& e) {
    throw InputError("parameter " + in.name("gripper") + ": " + e.what());
  }
  try {
    in.text("camera", camera);
    if (!camera.empty())
      c.camera = io::cameraByNameOrPath(camera);
  } catch (const io::UnknownProfileError& e) {
    throw InputError("parameter " + in.name("camera") + ": " + e.what());
  }
  in.flag("use_camera_info", c.use_camera_info);
  in.text("sensor", sensor);
  if (!sensor.empty()) {
    if (!SensorModel::preset(sensor, c.params.sensor))
      throw InputError("parameter " + in.name("sensor") + ": expected one of " +
                       SensorModel::presetNames() + ", got '" + sensor + "'");
    if (c.camera && c.camera->sensor.kind != SensorModel::Kind::Unspecified)
      throw InputError("parameter " + in.name("sensor") + " (" + sensor +
                       ") and the camera profile's sensor (" + c.camera->sensor.name +
                       ") conflict: give one of them");
  }
  in.integer("max_grasps", c.max_grasps);
  if (c.max_grasps < 0)
    throw InputError("parameter " + in.name("max_grasps") +
                     ": expected 0 (all) or more, got " + std::to_string(c.max_grasps));
  in.text("target_frame", c.target_frame);
  in.real("tf_timeout", c.tf_timeout_s);
  if (c.tf_timeout_s < 0 || c.tf_timeout_s > 10)
    throw InputError("parameter " + in.name("tf_timeout") + ": expected 0 to 10 s");
  std::vector<double> lo, hi, depth;
  const bool has_lo = in.numbers("workspace_min", 3, lo);
  const bool has_hi = in.numbers("workspace_max", 3, hi);
  if (has_lo != has_hi)
    throw InputError("parameters " + in.name("workspace_min") + " and " +
                     in.name("workspace_max") + ": give both or neither");
  if (has_lo) {
    c.has_workspace = true;
    c.workspace_min = Eigen::Vector3d(lo[0], lo[1], lo[2]);
    c.workspace_max = Eigen::Vector3d(hi[0], hi[1], hi[2]);
    if (!(c.workspace_max.array() > c.workspace_min.array()).all())
      throw InputError("parameter " + in.name("workspace_max") +
                       ": expected to exceed workspace_min on every axis (m)");
  }
  if (in.numbers("workspace_depth", 2, depth)) {
    c.params.scene.workspace_min_depth_m = depth[0];
    c.params.scene.workspace_max_depth_m = depth[1];
    if (!c.params.scene.validate().empty())
      throw InputError("parameter " + in.name("workspace_depth") +
                       ": expected [MIN, MAX] with 0 <= MIN < MAX metres");
  }
  in.flag("continuous", c.continuous);
  in.flag("open_gaps", c.params.edges.open_gaps_are_dd);
  const std::string e = c.params.validate();
  if (!e.empty())
    throw InputError("planner parameters: " + e);
  return c;
}

GraspNode::GraspNode(ros::NodeHandle nh, ros::NodeHandle pnh, NodeConfig config)
: config_(std::move(config)), nh_(nh), pnh_(pnh)
{
  poses_pub_ = nh_.advertise<geometry_msgs::PoseArray>("grasps", 1);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("grasp_markers", 1);
  json_pub_ = nh_.advertise<std_msgs::String>("grasps_json", 1);
  if (!config_.target_frame.empty())
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_);
  if (config_.use_camera_info && !config_.camera)
    info_sub_ = nh_.subscribe("camera_info", 1, &GraspNode::onCameraInfo, this);
  plan_next_srv_ = pnh_.advertiseService("plan_next", &GraspNode::onPlanNext, this);
  trigger_sub_ = pnh_.subscribe("trigger", 1, &GraspNode::onTrigger, this);

  // Clouds on a queue and a thread of their own: a queue of one, so that while a frame
  // is planned the newest one replaces any waiting, and camera_info and triggers are
  // served meanwhile.
  ros::SubscribeOptions opts = ros::SubscribeOptions::create<sensor_msgs::PointCloud2>(
      "points", 1, boost::bind(&GraspNode::onCloud, this, boost::placeholders::_1),
      ros::VoidPtr(), &cloud_queue_);
  opts.transport_hints = ros::TransportHints().tcpNoDelay();
  cloud_sub_ = nh_.subscribe(opts);
  cloud_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &cloud_queue_);
  cloud_spinner_->start();
  ROS_INFO_STREAM(
      "edgegrasp_ros: gripper "
      << config_.gripper.name << ", "
      << (config_.continuous ? "planning every frame" : "planning on trigger")
      << " from " << cloud_sub_.getTopic() << ", poses in "
      << (config_.target_frame.empty() ? std::string("the cloud's frame")
                                       : config_.target_frame));
}

GraspNode::~GraspNode()
{
  // Nothing may call back into a half-destroyed node.
  cloud_spinner_->stop();
  cloud_sub_.shutdown();
  info_sub_.shutdown();
  trigger_sub_.shutdown();
  plan_next_srv_.shutdown();
}

void
GraspNode::onCameraInfo(const sensor_msgs::CameraInfoConstPtr& info)
{
  CameraIntrinsics k;
  std::string error;
  const bool ok = ros_io::intrinsicsFromCameraInfo(*info, k, error);
  std::lock_guard<std::mutex> lock(info_mutex_);
  if (ok) {
    info_camera_ = k;
    info_error_.clear();
  }
  else {
    if (error != info_error_)
      ROS_ERROR_STREAM(
          "edgegrasp_ros: " << error << "; intrinsics are recovered from the cloud");
    info_error_ = error;
    info_camera_.reset();
  }
}

bool
GraspNode::onPlanNext(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  armed_ = true;
  res.success = true;
  res.message = config_.continuous
                    ? "planning every frame already (parameter ~continuous is true)"
                    : "the next frame on " + cloud_sub_.getTopic() + " will be planned";
  return true;
}

void
GraspNode::onTrigger(const std_msgs::EmptyConstPtr&)
{
  armed_ = true;
}

bool
GraspNode::extrinsicsFor(const std_msgs::Header& header, Extrinsics& out)
{
  if (config_.target_frame.empty()) {
    out = Extrinsics{};
    out.parent_frame = out.child_frame =
        header.frame_id.empty() ? "camera" : header.frame_id;
    return true;
  }
  try {
    out = ros_io::extrinsicsFromTransform(
        tf_buffer_.lookupTransform(config_.target_frame, header.frame_id, header.stamp,
                                   ros::Duration(config_.tf_timeout_s)));
  } catch (const tf2::TransformException& e) {
    ROS_ERROR_STREAM_THROTTLE(5.0, "edgegrasp_ros: no transform "
                                       << config_.target_frame << " <- '"
                                       << header.frame_id << "' at the cloud's "
                                       << "stamp: " << e.what() << "; frame skipped");
    return false;
  }
  // Not Extrinsics::validate(): its 100 m bound is for a hand-eye calibration, while a
  // tf target frame may be a map far from the camera.
  if (!out.translation.allFinite() || !out.rotation.coeffs().allFinite()) {
    ROS_ERROR_STREAM_THROTTLE(5.0, "edgegrasp_ros: the transform "
                                       << config_.target_frame << " <- '"
                                       << header.frame_id
                                       << "' is not finite; frame skipped");
    return false;
  }
  return true;
}

void
GraspNode::onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud)
{
  // A trigger that arrives while this frame is planned arms the next one; a frame that
  // gives no result keeps the trigger.
  if (!config_.continuous && !armed_.exchange(false))
    return;
  bool done = false;
  try {
    done = planCloud(*cloud);
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM_THROTTLE(5.0,
                              "edgegrasp_ros: " << cloud_sub_.getTopic()
                                                << ": frame skipped: " << e.what());
  }
  if (!done && !config_.continuous)
    armed_ = true;
}

bool
GraspNode::planCloud(const sensor_msgs::PointCloud2& cloud)
{
  const Clock::time_point t0 = Clock::now();
  filters::OrganizedXYZ xyz;
  std::string error;
  if (!ros_io::cloudToXYZ(cloud, xyz, error)) {
    ++rejected_;
    ROS_ERROR_STREAM_THROTTLE(5.0, "edgegrasp_ros: " << cloud_sub_.getTopic() << ": "
                                                     << error << " (" << rejected_
                                                     << " clouds rejected)");
    return false;
  }
  const double convert_ms = msSince(t0);

  std::optional<CameraIntrinsics> camera = config_.camera;
  if (!camera && config_.use_camera_info) {
    std::lock_guard<std::mutex> lock(info_mutex_);
    if (info_camera_ &&
        (info_camera_->width != xyz.width || info_camera_->height != xyz.height)) {
      if (!warned_info_size_)
        ROS_WARN_STREAM("edgegrasp_ros: camera_info is "
                        << info_camera_->width << "x" << info_camera_->height
                        << " but the cloud " << xyz.width << "x" << xyz.height
                        << ": intrinsics are recovered from the cloud");
      warned_info_size_ = true;
    }
    else {
      camera = info_camera_;
    }
  }

  Extrinsics extrinsics;
  if (!extrinsicsFor(cloud.header, extrinsics))
    return false;
  extrinsics.has_workspace = config_.has_workspace;
  extrinsics.workspace_min = config_.workspace_min;
  extrinsics.workspace_max = config_.workspace_max;
  PlannerParams params = config_.params;
  params.scene.robot = extrinsics;
  const GraspPlanner planner(params, config_.gripper);
  PlanResult r;
  if (!planner.plan(xyz, camera ? &*camera : nullptr, r, error)) {
    ROS_ERROR_STREAM_THROTTLE(5.0, "edgegrasp_ros: " << cloud_sub_.getTopic() << ": "
                                                     << error);
    return false;
  }
  ++frames_;

  // Without a target frame the poses stay in the cloud's frame, and "up" (the lift) is
  // the support plane's normal, not the camera's z.
  const Extrinsics* base = config_.target_frame.empty() ? nullptr : &extrinsics;
  // Poses first: they are what a controller waits for.
  const std::size_t found = r.grasps.size();
  std::vector<Grasp> all;
  if (config_.max_grasps > 0 && found > std::size_t(config_.max_grasps)) {
    all = r.grasps;
    r.grasps.resize(config_.max_grasps);
  }
  poses_pub_.publish(ros_io::graspPoseArray(r, config_.gripper, base, cloud.header));
  const double poses_ms = msSince(t0);
  markers_pub_.publish(ros_io::graspMarkers(r, config_.gripper, base, cloud.header));
  if (!all.empty())
    r.grasps.swap(all);
  nlohmann::json doc = io::planToJson(
      r, config_.gripper, "ros:" + cloud_sub_.getTopic(), config_.max_grasps, base);
  doc["ros"] = {
      {"frame_id", cloud.header.frame_id},
      {"stamp", {{"secs", cloud.header.stamp.sec}, {"nsecs", cloud.header.stamp.nsec}}},
      {"seq", cloud.header.seq},
      {"poses_frame_id", base ? base->parent_frame : cloud.header.frame_id},
      {"convert_ms", convert_ms},
      {"callback_to_poses_ms", poses_ms},
      {"frames_planned", frames_},
      {"clouds_rejected", rejected_}};
  std_msgs::String json;
  json.data = io::dumpJson(doc);
  json_pub_.publish(json);
  ROS_DEBUG_STREAM("edgegrasp_ros: " << r.grasps.size() << " grasps, planner "
                                     << r.timing.total_ms << " ms, node " << msSince(t0)
                                     << " ms");
  return true;
}

} // namespace ros_node
} // namespace edgegrasp
