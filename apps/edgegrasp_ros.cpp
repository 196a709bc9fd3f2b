// edgegrasp_ros: the ROS 1 node. Organized sensor_msgs/PointCloud2 on `points` (and
// optionally sensor_msgs/CameraInfo on `camera_info`) in; the ranked grasps' TCP poses
// (`grasps`, geometry_msgs/PoseArray), RViz markers (`grasp_markers`) and the JSON
// document (`grasps_json`, std_msgs/String) out. Parameters and topics: README, "ROS 1
// node". Exit status: 0 after a clean shutdown, 1 on a bad parameter.
#include "grasp_node.h"

#include <exception>

int
main(int argc, char** argv)
{
  ros::init(argc, argv, "edgegrasp");
  ros::NodeHandle nh, pnh("~");
  try {
    edgegrasp::ros_node::GraspNode node(nh, pnh, edgegrasp::ros_node::readConfig(pnh));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("edgegrasp_ros: " << e.what());
    return 1;
  }
  return 0;
}
