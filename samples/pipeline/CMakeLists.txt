# A separate project that uses an installed edgegrasp through find_package, composing its
# edge filter with PCL's own filters and running the planner.
cmake_minimum_required(VERSION 3.16)
project(edgegrasp_pipeline_example LANGUAGES C CXX)
find_package(edgegrasp REQUIRED)
add_executable(compose compose.cpp)
target_link_libraries(compose PRIVATE edgegrasp::filters edgegrasp::core edgegrasp::io
                                      pcl_filters pcl_io)
target_compile_features(compose PRIVATE cxx_std_17)
