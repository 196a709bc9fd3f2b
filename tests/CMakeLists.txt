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
    EDGEGRASP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  edgegrasp_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

edgegrasp_add_test(test_edges SOURCES
  test_edges_synthetic.cpp
  test_edges_inputs.cpp
  LIBS edgegrasp_core edgegrasp_filters)
edgegrasp_add_test(test_edges_real SOURCES test_edges_real.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_planner SOURCES test_planner.cpp LIBS edgegrasp_io)
edgegrasp_add_test(test_planner_real SOURCES test_planner_real.cpp LIBS edgegrasp_io)
