// ROS 1 messages to and from edgegrasp's types (ros_messages.h).
#include "ros_messages.h"

#include <edgegrasp/robot.h>

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace edgegrasp {
namespace ros_io {

namespace {

const sensor_msgs::PointField*
findField(const sensor_msgs::PointCloud2& cloud, const char* name)
{
  for (const auto& f : cloud.fields)
    if (f.name == name)
      return &f;
  return nullptr;
}

std::string
sizeText(const sensor_msgs::PointCloud2& c)
{
  return std::to_string(c.width) + "x" + std::to_string(c.height);
}

Eigen::Quaterniond
quat(const geometry_msgs::Quaternion& q)
{
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}

} // namespace

bool
cloudToXYZ(const sensor_msgs::PointCloud2& c, filters::OrganizedXYZ& xyz,
           std::string& error)
{
  if (c.height <= 1 || c.width <= 1) {
    error = "cloud " + sizeText(c) +
            " is not organized: edgegrasp needs the depth camera's image grid "
            "(height > 1), e.g. depth_image_proc's point_cloud_xyz output";
    return false;
  }
  if (c.is_bigendian) {
    error = "cloud is big-endian: expected little-endian FLOAT32 x, y, z";
    return false;
  }
  const sensor_msgs::PointField* f[3] = {findField(c, "x"), findField(c, "y"),
                                         findField(c, "z")};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!f[k]) {
      error = std::string("cloud has no field '") + names[k] +
              "': expected FLOAT32 x, y, z";
      return false;
    }
    if (f[k]->datatype != sensor_msgs::PointField::FLOAT32) {
      error = std::string("cloud field '") + names[k] + "' has datatype " +
              std::to_string(f[k]->datatype) + ": expected FLOAT32 (7)";
      return false;
    }
    if (std::uint64_t(f[k]->offset) + 4 > c.point_step) {
      error = std::string("cloud field '") + names[k] + "' at offset " +
              std::to_string(f[k]->offset) + " does not fit in point_step " +
              std::to_string(c.point_step);
      return false;
    }
  }
  const std::uint64_t w = c.width, h = c.height;
  if (std::uint64_t(c.point_step) * w > c.row_step) {
    error = "cloud row_step " + std::to_string(c.row_step) + " is less than width " +
            std::to_string(c.width) + " x point_step " + std::to_string(c.point_step);
    return false;
  }
  const std::uint64_t need = std::uint64_t(c.row_step) * (h - 1) + c.point_step * w;
  if (c.data.size() < need) {
    error = "cloud " + sizeText(c) + " holds " + std::to_string(c.data.size()) +
            " data bytes: expected at least " + std::to_string(need);
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(w * h);
  xyz.width = static_cast<int>(w);
  xyz.height = static_cast<int>(h);
  xyz.x.resize(n);
  xyz.y.resize(n);
  xyz.z.resize(n);
  float* out[3] = {xyz.x.data(), xyz.y.data(), xyz.z.data()};
  const std::uint8_t* data = c.data.data();
  for (std::uint64_t v = 0; v < h; ++v) {
    const std::uint8_t* row = data + v * c.row_step;
    const std::size_t base = static_cast<std::size_t>(v * w);
    for (int k = 0; k < 3; ++k) {
      const std::uint8_t* p = row + f[k]->offset;
      float* o = out[k] + base;
      for (std::uint64_t u = 0; u < w; ++u, p += c.point_step)
        std::memcpy(o + u, p, sizeof(float));
    }
  }
  return true;
}

bool
intrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info, CameraIntrinsics& camera,
                         std::string& error)
{
  const bool has_p =
      std::any_of(info.P.begin(), info.P.end(), [](double v) { return v != 0.0; });
  double fx = has_p ? info.P[0] : info.K[0], fy = has_p ? info.P[5] : info.K[4];
  double cx = has_p ? info.P[2] : info.K[2], cy = has_p ? info.P[6] : info.K[5];
  int width = static_cast<int>(info.width), height = static_cast<int>(info.height);
  if (info.roi.width > 0 && info.roi.height > 0) {
    cx -= info.roi.x_offset;
    cy -= info.roi.y_offset;
    width = static_cast<int>(info.roi.width);
    height = static_cast<int>(info.roi.height);
  }
  const int bx = std::max(1, static_cast<int>(info.binning_x));
  const int by = std::max(1, static_cast<int>(info.binning_y));
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0 &&
        std::isfinite(cx) && std::isfinite(cy)) ||
      width <= 0 || height <= 0) {
    error = "camera_info (frame '" + info.header.frame_id + "') has fx " +
            std::to_string(fx) + ", fy " + std::to_string(fy) + ", size " +
            std::to_string(info.width) + "x" + std::to_string(info.height) +
            ": expected positive focal lengths and size (is the camera calibrated?)";
    return false;
  }
  CameraIntrinsics k;
  k.width = width / bx;
  k.height = height / by;
  k.fx = fx / bx;
  k.fy = fy / by;
  k.cx = cx / bx;
  k.cy = cy / by;
  const std::string e = k.validate();
  if (!e.empty()) {
    error = "camera_info (frame '" + info.header.frame_id + "'): " + e;
    return false;
  }
  camera = k;
  return true;
}

Extrinsics
extrinsicsFromTransform(const geometry_msgs::TransformStamped& t)
{
  Extrinsics e;
  e.parent_frame = t.header.frame_id;
  e.child_frame = t.child_frame_id;
  e.translation = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y,
                                  t.transform.translation.z);
  e.rotation = quat(t.transform.rotation).normalized();
  return e;
}

geometry_msgs::Pose
poseMsg(const Pose& pose)
{
  geometry_msgs::Pose m;
  m.position.x = pose.position.x();
  m.position.y = pose.position.y();
  m.position.z = pose.position.z();
  m.orientation.x = pose.orientation.x();
  m.orientation.y = pose.orientation.y();
  m.orientation.z = pose.orientation.z();
  m.orientation.w = pose.orientation.w();
  return m;
}

geometry_msgs::PoseArray
graspPoseArray(const PlanResult& r, const GripperProfile& gripper,
               const Extrinsics* extrinsics, const std_msgs::Header& header)
{
  geometry_msgs::PoseArray a;
  a.header = header;
  if (extrinsics)
    a.header.frame_id = extrinsics->parent_frame;
  a.poses.reserve(r.grasps.size());
  for (const Grasp& g : r.grasps) {
    const Pose tcp =
        robotPoses(g, gripper, liftDirection(g, r.support, extrinsics)).grasp;
    a.poses.push_back(poseMsg(extrinsics ? extrinsics->toBase(tcp) : tcp));
  }
  return a;
}

visualization_msgs::MarkerArray
graspMarkers(const PlanResult& r, const GripperProfile& gripper,
             const Extrinsics* extrinsics, const std_msgs::Header& header)
{
  visualization_msgs::MarkerArray a;
  visualization_msgs::Marker clear;
  clear.header = header;
  if (extrinsics)
    clear.header.frame_id = extrinsics->parent_frame;
  clear.action = visualization_msgs::Marker::DELETEALL;
  a.markers.push_back(clear);
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    const Grasp& g = r.grasps[k];
    const int rank = static_cast<int>(k) + 1;
    const double s = std::clamp(g.score, 0.0, 1.0);
    visualization_msgs::Marker m;
    m.header = clear.header;
    m.action = visualization_msgs::Marker::ADD;
    m.color.r = static_cast<float>(1.0 - s);
    m.color.g = static_cast<float>(s);
    m.color.b = 0.1f;
    m.color.a = 0.8f;
    const Pose frame{g.position, g.orientation};
    const auto place = [&](const Eigen::Vector3d& centre,
                           const Eigen::Quaterniond& turn =
                               Eigen::Quaterniond::Identity()) {
      const Pose p{frame.position + frame.orientation * centre,
                   frame.orientation * turn};
      return poseMsg(extrinsics ? extrinsics->toBase(p) : p);
    };
    const std::vector<HandBox> boxes =
        handBoxes(gripper, g.pregrasp_opening_m, g.insertion_m);
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      visualization_msgs::Marker box = m;
      box.type = visualization_msgs::Marker::CUBE;
      const std::size_t fingers = gripper.threeFinger() ? 3 : 2;
      box.ns = b < fingers ? "fingers" : "palm";
      box.id = b < fingers
                   ? static_cast<int>(fingers) * (rank - 1) + static_cast<int>(b)
                   : rank;
      box.pose = place(boxes[b].centre, boxes[b].rotation);
      box.scale.x = boxes[b].size.x();
      box.scale.y = boxes[b].size.y();
      box.scale.z = boxes[b].size.z();
      a.markers.push_back(box);
    }
    visualization_msgs::Marker text = m;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.ns = "rank";
    text.id = rank;
    // Behind the palm, toward the camera.
    text.pose = place(Eigen::Vector3d(0, 0,
                                      g.insertion_m - gripper.finger_length_m -
                                          gripper.palm_thickness_m - 0.02));
    text.scale.z = 0.02;
    text.color.r = text.color.g = text.color.b = 1.0f;
    text.color.a = 1.0f;
    text.text = std::to_string(rank);
    a.markers.push_back(text);
  }
  return a;
}

} // namespace ros_io
} // namespace edgegrasp
