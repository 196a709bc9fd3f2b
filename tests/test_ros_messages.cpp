// The ROS 1 message conversions of edgegrasp_ros, without a master: clouds in (every
// malformed layout an error, never a read outside the data), intrinsics from
// CameraInfo, poses and markers out.
#include "ros_messages.h"
#include "test_util.h"

#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <pcl_conversions/pcl_conversions.h>

#include <cmath>
#include <cstring>

using namespace edgegrasp;

namespace {

sensor_msgs::PointCloud2
xyzrgbCloud(int w, int h)
{
  pcl::PointCloud<pcl::PointXYZRGB> c(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      auto& p = c.at(u, v);
      p.x = 0.01f * u;
      p.y = 0.02f * v;
      p.z = (u == 1 && v == 1) ? NAN : 1.0f + 0.001f * (u + v);
      p.r = 200;
    }
  sensor_msgs::PointCloud2 m;
  pcl::toROSMsg(c, m);
  return m;
}

std::string
convertError(const sensor_msgs::PointCloud2& m)
{
  filters::OrganizedXYZ xyz;
  std::string error;
  EXPECT_FALSE(ros_io::cloudToXYZ(m, xyz, error));
  return error;
}

} // namespace

TEST(RosMessages, OrganizedCloudWithColourAndPaddingKeepsXyzAndNaN)
{
  const sensor_msgs::PointCloud2 m = xyzrgbCloud(4, 3);
  ASSERT_EQ(m.point_step, 32u); // PCL's padded PointXYZRGB
  filters::OrganizedXYZ xyz;
  std::string error;
  ASSERT_TRUE(ros_io::cloudToXYZ(m, xyz, error)) << error;
  EXPECT_EQ(xyz.width, 4);
  EXPECT_EQ(xyz.height, 3);
  EXPECT_FLOAT_EQ(xyz.x[2 * 4 + 3], 0.03f);
  EXPECT_FLOAT_EQ(xyz.y[2 * 4 + 3], 0.04f);
  EXPECT_FLOAT_EQ(xyz.z[2 * 4 + 3], 1.005f);
  EXPECT_TRUE(std::isnan(xyz.z[1 * 4 + 1]));
}

TEST(RosMessages, RowPaddingIsSkipped)
{
  sensor_msgs::PointCloud2 m = xyzrgbCloud(3, 2);
  // Re-lay the rows with 8 bytes of padding each.
  const std::uint32_t row = m.row_step, padded = row + 8;
  std::vector<std::uint8_t> data(padded * m.height, 0xAB);
  for (std::uint32_t v = 0; v < m.height; ++v)
    std::memcpy(data.data() + v * padded, m.data.data() + v * row, row);
  m.data = data;
  m.row_step = padded;
  filters::OrganizedXYZ xyz;
  std::string error;
  ASSERT_TRUE(ros_io::cloudToXYZ(m, xyz, error)) << error;
  EXPECT_FLOAT_EQ(xyz.x[3 + 2], 0.02f);
  EXPECT_FLOAT_EQ(xyz.y[3 + 2], 0.02f);
}

TEST(RosMessages, MalformedCloudsAreErrorsNamingTheProblem)
{
  sensor_msgs::PointCloud2 m = xyzrgbCloud(4, 3);
  {
    sensor_msgs::PointCloud2 u = m;
    u.width = 12;
    u.height = 1;
    u.row_step = 12 * u.point_step;
    EXPECT_NE(convertError(u).find("not organized"), std::string::npos);
  }
  {
    sensor_msgs::PointCloud2 b = m;
    b.is_bigendian = true;
    EXPECT_NE(convertError(b).find("big-endian"), std::string::npos);
  }
  {
    sensor_msgs::PointCloud2 f = m;
    f.fields.erase(f.fields.begin() + 2); // z
    EXPECT_NE(convertError(f).find("no field 'z'"), std::string::npos);
  }
  {
    sensor_msgs::PointCloud2 f = m;
    f.fields[1].datatype = sensor_msgs::PointField::FLOAT64;
    EXPECT_NE(convertError(f).find("'y' has datatype 8"), std::string::npos);
  }
  {
    sensor_msgs::PointCloud2 f = m;
    f.fields[0].offset = f.point_step - 2;
    EXPECT_NE(convertError(f).find("does not fit in point_step"), std::string::npos);
  }
  {
    sensor_msgs::PointCloud2 r = m;
    r.row_step = r.point_step * r.width - 1;
    EXPECT_NE(convertError(r).find("row_step"), std::string::npos);
  }
  {
    sensor_msgs::PointCloud2 t = m;
    t.data.resize(t.data.size() - 1);
    EXPECT_NE(convertError(t).find("data bytes"), std::string::npos);
  }
  {
    // A huge declared size with a tiny payload must not allocate or read.
    sensor_msgs::PointCloud2 t = m;
    t.width = 1u << 30;
    t.height = 1u << 30;
    t.row_step = t.point_step * t.width; // wraps in 32 bits
    EXPECT_FALSE(convertError(t).empty());
  }
}

TEST(RosMessages, IntrinsicsFromProjectionOrK)
{
  sensor_msgs::CameraInfo info;
  info.width = 640;
  info.height = 480;
  info.K = {570.0, 0, 314.0, 0, 571.0, 241.0, 0, 0, 1};
  CameraIntrinsics k;
  std::string error;
  ASSERT_TRUE(ros_io::intrinsicsFromCameraInfo(info, k, error)) << error;
  EXPECT_DOUBLE_EQ(k.fx, 570.0);
  EXPECT_DOUBLE_EQ(k.cy, 241.0);
  info.P = {525.0, 0, 319.5, 0, 0, 526.0, 239.5, 0, 0, 0, 1, 0};
  ASSERT_TRUE(ros_io::intrinsicsFromCameraInfo(info, k, error)) << error;
  EXPECT_DOUBLE_EQ(k.fx, 525.0);
  EXPECT_DOUBLE_EQ(k.fy, 526.0);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  info.binning_x = info.binning_y = 2;
  ASSERT_TRUE(ros_io::intrinsicsFromCameraInfo(info, k, error)) << error;
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_DOUBLE_EQ(k.fx, 262.5);

  sensor_msgs::CameraInfo uncalibrated;
  uncalibrated.width = 640;
  uncalibrated.height = 480;
  uncalibrated.header.frame_id = "cam";
  EXPECT_FALSE(ros_io::intrinsicsFromCameraInfo(uncalibrated, k, error));
  EXPECT_NE(error.find("frame 'cam'"), std::string::npos) << error;
}

TEST(RosMessages, PosesAndMarkersOfPlannedGrasps)
{
  const synth::Scene s = test::boxScene(false, 0.05, 20.0);
  synth::Rendering rend;
  std::string error;
  ASSERT_TRUE(synth::render(s, rend, error)) << error;
  const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult r;
  ASSERT_TRUE(planner.plan(rend.xyz, &s.camera, r, error)) << error;
  ASSERT_FALSE(r.grasps.empty()) << r.stats.reason();

  std_msgs::Header h;
  h.frame_id = "camera_depth_optical_frame";
  h.stamp = ros::Time(12, 345);
  const GripperProfile gripper;
  const geometry_msgs::PoseArray a = ros_io::graspPoseArray(r, gripper, nullptr, h);
  ASSERT_EQ(a.poses.size(), r.grasps.size());
  EXPECT_EQ(a.header.frame_id, h.frame_id);
  EXPECT_EQ(a.header.stamp, h.stamp);
  const Grasp& g = r.grasps[0];
  const Pose tcp = robotPoses(g, gripper, liftDirection(g, r.support, nullptr)).grasp;
  EXPECT_DOUBLE_EQ(a.poses[0].position.x, tcp.position.x());
  EXPECT_DOUBLE_EQ(a.poses[0].position.z, tcp.position.z());
  EXPECT_DOUBLE_EQ(a.poses[0].orientation.w, tcp.orientation.w());

  Extrinsics ex;
  ex.parent_frame = "base_link";
  ex.translation = Eigen::Vector3d(0.5, 0.0, 1.0);
  ex.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const geometry_msgs::PoseArray b = ros_io::graspPoseArray(r, gripper, &ex, h);
  EXPECT_EQ(b.header.frame_id, "base_link");
  const Pose base =
      ex.toBase(robotPoses(g, gripper, liftDirection(g, r.support, &ex)).grasp);
  EXPECT_NEAR(b.poses[0].position.x, base.position.x(), 1e-12);
  EXPECT_NEAR(b.poses[0].position.z, base.position.z(), 1e-12);
  EXPECT_NEAR(b.poses[0].position.z, 1.0 - tcp.position.z(), 1e-9); // flipped about x

  const visualization_msgs::MarkerArray m =
      ros_io::graspMarkers(r, gripper, nullptr, h);
  ASSERT_EQ(m.markers.size(), 1 + 4 * r.grasps.size()); // two fingers, palm, rank text
  EXPECT_EQ(m.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(m.markers[1].type, visualization_msgs::Marker::CUBE);
  EXPECT_EQ(m.markers[4].type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(m.markers[4].text, "1");
  // The two fingers lie the pre-grasp opening plus a finger thickness apart.
  const auto& f0 = m.markers[1].pose.position;
  const auto& f1 = m.markers[2].pose.position;
  const double d = std::hypot(f0.x - f1.x, f0.y - f1.y, f0.z - f1.z);
  EXPECT_NEAR(d, g.pregrasp_opening_m + gripper.finger_thickness_m, 1e-9);
  EXPECT_NEAR(m.markers[1].color.g, g.score, 1e-6);
}
