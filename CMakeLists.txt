cmake_minimum_required(VERSION 3.16)
# VTK (pulled in by PCLConfig) declares an MPI target that needs the C language.
project(edgegrasp VERSION 0.1.0 LANGUAGES C CXX)

option(EDGEGRASP_BUILD_APPS "Build the command-line applications" ON)
option(EDGEGRASP_BUILD_TESTS "Build the unit and regression tests" ON)
option(EDGEGRASP_BUILD_BENCHMARKS "Build the google-benchmark binary" ON)
option(EDGEGRASP_KINECT "Build the live capture app against PCL's OpenNI2 grabber" ON)
option(EDGEGRASP_FREENECT2 "Build the Kinect One grabber (edgegrasp_live --kinect2) when libfreenect2 >= 0.2 is found" ON)
option(EDGEGRASP_PYTHON "Build the Python module (pybind11 + numpy) when pybind11 is found" ON)
option(EDGEGRASP_ROS "Build the ROS 1 node edgegrasp_ros when Debian's ROS 1 packages are found" ON)
option(EDGEGRASP_SIM "Build the MuJoCo grasp simulator (edgegrasp_sim) when MuJoCo is found" ON)
option(EDGEGRASP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(EDGEGRASP_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; ASan + UBSan)" OFF)
if(EDGEGRASP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "EDGEGRASP_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "No build type given; building RelWithDebInfo (override with -DCMAKE_BUILD_TYPE)")
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EdgegraspHelpers)
include(GNUInstallDirs)

find_package(PCL 1.13 REQUIRED COMPONENTS common io features filters sample_consensus
                                           segmentation search kdtree)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
# Pictures and depth images through Debian's codecs directly (src/io/image_codec.h):
# OpenCV's imgcodecs would load GDAL and ~100 more libraries into every program.
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(JPEG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(EDGEGRASP_SIM)
  find_package(mujoco 2.2 CONFIG QUIET)
  if(mujoco_FOUND)
    message(STATUS "edgegrasp: building the MuJoCo ${mujoco_VERSION} grasp simulator")
  else()
    message(STATUS "edgegrasp: MuJoCo not found (libmujoco-dev): building without edgegrasp_sim")
    set(EDGEGRASP_SIM OFF)
  endif()
endif()
if(EDGEGRASP_KINECT AND EDGEGRASP_FREENECT2)
  # libfreenect2 installs a config file with variables only (it reports 0.2.0 for the
  # 0.2.1 release too); wrap them in a target. Point CMake at it with
  # -Dfreenect2_DIR=PREFIX/lib/cmake/freenect2 or CMAKE_PREFIX_PATH.
  find_package(freenect2 0.2 CONFIG QUIET)
  if(freenect2_FOUND AND freenect2_LIBRARIES AND freenect2_INCLUDE_DIRS)
    add_library(edgegrasp_freenect2 INTERFACE IMPORTED)
    target_include_directories(edgegrasp_freenect2 SYSTEM INTERFACE ${freenect2_INCLUDE_DIRS})
    target_link_libraries(edgegrasp_freenect2 INTERFACE ${freenect2_LIBRARIES})
    message(STATUS "edgegrasp: building the Kinect One grabber on libfreenect2 "
                   "${freenect2_VERSION} (${freenect2_LIBRARIES})")
  else()
    message(STATUS "edgegrasp: libfreenect2 not found: built without Kinect One support "
                   "(README, Kinect One)")
    set(EDGEGRASP_FREENECT2 OFF)
  endif()
endif()

add_subdirectory(pcl_filters)
add_subdirectory(src)
if(EDGEGRASP_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EDGEGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EDGEGRASP_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmarks)
endif()
if(EDGEGRASP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# --- install + package config ---------------------------------------------------------
include(CMakePackageConfigHelpers)
# The Kinect One grabber belongs to the live app (its library is not installed).
install(DIRECTORY include/edgegrasp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN kinect2_grabber.h EXCLUDE)
install(DIRECTORY pcl_filters/include/edgegrasp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The shipped profiles (also compiled in: programs find them by name), sample scenes and
# the JSON Schema of the result document.
install(DIRECTORY samples/grippers samples/cameras samples/scenes samples/schema
        DESTINATION ${CMAKE_INSTALL_DATADIR}/edgegrasp)
install(EXPORT edgegraspTargets NAMESPACE edgegrasp::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/edgegrasp)
configure_package_config_file(cmake/edgegraspConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/edgegraspConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/edgegrasp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/edgegraspConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/edgegraspConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/edgegraspConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/edgegrasp)
