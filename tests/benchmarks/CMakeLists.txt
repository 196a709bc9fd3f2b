find_package(benchmark REQUIRED)
add_executable(edgegrasp_bench bench_main.cpp)
target_link_libraries(edgegrasp_bench PRIVATE edgegrasp_io edgegrasp_filters pcl_features
                                              pcl_search pcl_kdtree pcl_io benchmark::benchmark)
target_compile_definitions(edgegrasp_bench PRIVATE
  EDGEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EDGEGRASP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
edgegrasp_target_defaults(edgegrasp_bench)

# The ROS 1 node's latency against the planner alone (tests/benchmarks/bench_ros.cpp).
if(TARGET edgegrasp_ros)
  add_executable(edgegrasp_bench_ros bench_ros.cpp)
  target_link_libraries(edgegrasp_bench_ros PRIVATE edgegrasp_ros_node benchmark::benchmark)
  target_compile_definitions(edgegrasp_bench_ros PRIVATE
    EDGEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EDGEGRASP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    EDGEGRASP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(edgegrasp_bench_ros edgegrasp_ros)
  edgegrasp_target_defaults(edgegrasp_bench_ros)
endif()

# Whole-process start-up and one-frame cost of the programs (bench_process.cpp), with an
# empty program linking OpenCV's imgcodecs as the old floor.
if(TARGET edgegrasp_pcd)
  add_executable(edgegrasp_empty_imgcodecs empty_imgcodecs.cpp)
  target_link_libraries(edgegrasp_empty_imgcodecs PRIVATE opencv_imgcodecs)
  target_include_directories(edgegrasp_empty_imgcodecs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  add_executable(edgegrasp_bench_process bench_process.cpp)
  target_link_libraries(edgegrasp_bench_process PRIVATE benchmark::benchmark)
  target_compile_definitions(edgegrasp_bench_process PRIVATE
    EDGEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EDGEGRASP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(edgegrasp_bench_process edgegrasp_empty_imgcodecs edgegrasp_pcd
                   edgegrasp_edges edgegrasp_synth)
  edgegrasp_target_defaults(edgegrasp_bench_process)
endif()
