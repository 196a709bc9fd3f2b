find_package(GTest REQUIRED)
include(GoogleTest)

# edgegrasp_add_test(<name> SOURCES ... [LIBS ...])
function(edgegrasp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "edgegrasp_add_test(${name}): SOURCES is required")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    EDGEGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EDGEGRASP_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    EDGEGRASP_BINARY_DIR="${PROJECT_BINARY_DIR}"
    $<$<BOOL:${EDGEGRASP_SANITIZE}>:EDGEGRASP_SANITIZED>)
  edgegrasp_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

edgegrasp_add_test(test_edges SOURCES
  test_edges_synthetic.cpp
  test_edges_inputs.cpp
  LIBS edgegrasp_core edgegrasp_filters)
edgegrasp_add_test(test_edge_stages SOURCES test_edge_stages.cpp LIBS edgegrasp_filters)
edgegrasp_add_test(test_large_pages SOURCES test_large_pages.cpp)
if(TARGET edgegrasp_large_pages)
  target_link_libraries(test_large_pages PRIVATE edgegrasp_large_pages)
  target_compile_definitions(test_large_pages PRIVATE EDGEGRASP_LARGE_PAGES)
endif()
edgegrasp_add_test(test_edges_real SOURCES test_edges_real.cpp test_edges_threads.cpp
                   test_crease_batch.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_planner SOURCES test_planner.cpp test_planner_threads.cpp test_rim_pinch.cpp
                   LIBS edgegrasp_io)
edgegrasp_add_test(test_three_finger SOURCES test_three_finger.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_planner_stages SOURCES test_planner_stages.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_plane_count SOURCES test_plane_count.cpp LIBS edgegrasp_core pcl_common)
edgegrasp_add_test(test_planner_real SOURCES test_planner_real.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_profiles SOURCES test_profiles.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_sensor SOURCES test_sensor.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_robot SOURCES test_robot.cpp LIBS edgegrasp_io)
add_dependencies(test_robot edgegrasp_synth edgegrasp_pcd)
edgegrasp_add_test(test_depth_frame SOURCES test_depth_frame.cpp LIBS edgegrasp_io opencv_calib3d)
edgegrasp_add_test(test_cli SOURCES test_cli.cpp LIBS edgegrasp_io nlohmann_json::nlohmann_json
                   opencv_imgcodecs opencv_imgproc opencv_core)
# The CLI tests run the programs themselves.
add_dependencies(test_cli edgegrasp_synth edgegrasp_edges edgegrasp_pcd edgegrasp_eval)
if(TARGET edgegrasp_view)
  add_dependencies(test_cli edgegrasp_view)
endif()
target_include_directories(test_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The AVX2 copies of the row kernels, run under valgrind (whose CPU has no AVX-512),
# against the copies this machine picks. Not under the sanitizers, which valgrind
# cannot run.
if(NOT EDGEGRASP_SANITIZE)
  edgegrasp_add_test(test_kernel_copies SOURCES test_kernel_copies.cpp
                     LIBS edgegrasp_core nlohmann_json::nlohmann_json)
  add_dependencies(test_kernel_copies edgegrasp_synth edgegrasp_edges edgegrasp_pcd)
endif()
# cmake --install + find_package(edgegrasp) from another project (samples/pipeline). Not in
# the sanitizer build: its instrumented static libraries need the consumer instrumented too.
if(NOT EDGEGRASP_SANITIZE)
  add_test(NAME Install.FindPackageFromAnotherProjectComposesWithPcl
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/install_consumer
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
  set_tests_properties(Install.FindPackageFromAnotherProjectComposesWithPcl PROPERTIES TIMEOUT 900
                       PASS_REGULAR_EXPRESSION "reachable edge points [1-9]")
endif()
if(EDGEGRASP_KINECT AND EDGEGRASP_BUILD_APPS)
  edgegrasp_add_test(test_live SOURCES test_live.cpp LIBS edgegrasp_io edgegrasp_kinect2 pcl_io)
  add_dependencies(test_live edgegrasp_live edgegrasp_pcd)
  # Keys and clicks in the live window and the 3D view, under an X server of the test's
  # own. Not in the sanitizer build: GTK's and VTK's own allocations would be its leaks.
  if(NOT EDGEGRASP_SANITIZE)
    edgegrasp_add_test(test_interactive SOURCES test_interactive.cpp LIBS nlohmann_json::nlohmann_json)
    add_dependencies(test_interactive edgegrasp_live edgegrasp_pcd edgegrasp_synth)
    if(TARGET edgegrasp_view)
      add_dependencies(test_interactive edgegrasp_view)
    endif()
  endif()
endif()
edgegrasp_add_test(test_scoring SOURCES test_scoring.cpp LIBS edgegrasp_io)
if(EDGEGRASP_SIM AND EDGEGRASP_BUILD_APPS)
  edgegrasp_add_test(test_sim SOURCES test_sim.cpp LIBS edgegrasp_simulator)
  add_dependencies(test_sim edgegrasp_sim)
endif()
edgegrasp_add_test(test_pcd_reader SOURCES test_pcd_reader.cpp LIBS edgegrasp_io pcl_io
                   opencv_imgcodecs)
edgegrasp_add_test(test_overlay SOURCES test_overlay.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_image_codec SOURCES test_image_codec.cpp LIBS edgegrasp_io
                   opencv_imgcodecs)
edgegrasp_add_test(test_hostile_io SOURCES test_hostile_io.cpp LIBS edgegrasp_io)
add_dependencies(test_hostile_io edgegrasp_synth edgegrasp_edges edgegrasp_pcd edgegrasp_eval)

# The ROS 1 node: its message conversions, then the node itself against a master of the
# test's own (tests/ros_harness.h).
if(TARGET edgegrasp_ros)
  edgegrasp_add_test(test_ros_messages SOURCES test_ros_messages.cpp LIBS edgegrasp_ros_node)
  edgegrasp_add_test(test_ros_node SOURCES test_ros_node.cpp LIBS edgegrasp_ros_node)
  add_dependencies(test_ros_node edgegrasp_ros edgegrasp_synth edgegrasp_pcd)
endif()

# The Python module: pytest with Debian's interpreter, against the programs of this build.
if(TARGET edgegrasp_python AND EDGEGRASP_BUILD_APPS)
  add_test(NAME Python.Module
           COMMAND ${EDGEGRASP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EDGEGRASP_BIN=${PROJECT_BINARY_DIR}/apps;EDGEGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};EDGEGRASP_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
endif()
