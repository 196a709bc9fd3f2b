// PassThrough -> edgegrasp::filters::EdgeTypeFilter -> VoxelGrid, then the grasp
// planner, on an organized PCD: edgegrasp's filter composes like any PCL filter.
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_type_filter.h>
#include <edgegrasp/grasp_planner.h>

#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <iostream>

int
main(int argc, char** argv)
{
  if (argc != 2) {
    std::cerr << "usage: compose ORGANIZED.pcd\n";
    return 2;
  }
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  Cloud::Ptr cloud(new Cloud), near(new Cloud), edges(new Cloud), sparse(new Cloud);
  if (pcl::io::loadPCDFile(argv[1], *cloud) < 0 || !cloud->isOrganized()) {
    std::cerr << "compose: " << argv[1] << ": not a readable organized PCD\n";
    return 1;
  }
  pcl::PassThrough<pcl::PointXYZ> pass; // keep 0.3..1.5 m, stay organized
  pass.setInputCloud(cloud);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(0.3f, 1.5f);
  pass.setKeepOrganized(true);
  pass.filter(*near);

  edgegrasp::filters::EdgeTypeFilter<pcl::PointXYZ>
      dd; // depth edges on the object side
  dd.setInputCloud(near);
  dd.setEdgeTypes(edgegrasp::filters::EDGE_DD | edgegrasp::filters::EDGE_CD_CONVEX);
  dd.filter(*edges);
  if (!dd.getLastError().empty()) {
    std::cerr << "compose: " << dd.getLastError() << "\n";
    return 1;
  }
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(edges);
  grid.setLeafSize(0.01f, 0.01f, 0.01f);
  grid.filter(*sparse);

  edgegrasp::filters::OrganizedXYZ xyz;
  edgegrasp::filters::toOrganizedXYZ(*near, xyz);
  edgegrasp::PlanResult plan;
  std::string error;
  const edgegrasp::GraspPlanner planner(edgegrasp::PlannerParams{},
                                        edgegrasp::GripperProfile{});
  if (!planner.plan(xyz, nullptr, plan, error)) {
    std::cerr << "compose: " << error << "\n";
    return 1;
  }
  std::cout << "points " << cloud->size() << ", reachable edge points " << edges->size()
            << ", after 1 cm voxel grid " << sparse->size() << ", grasps "
            << plan.grasps.size() << "\n";
  return edges->empty() ? 1 : 0;
}
