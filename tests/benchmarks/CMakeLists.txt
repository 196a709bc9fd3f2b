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
