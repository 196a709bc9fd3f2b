# Core library: camera model, synthetic scenes, grasp planner. No IO/visualization headers.
add_library(edgegrasp_core
  core/camera.cpp
  core/sensor.cpp
  core/gripper.cpp
  core/robot.cpp
  core/grasp_planner.cpp
  core/planner/params.cpp
  core/planner/support.cpp
  core/planner/segments.cpp
  core/planner/pairs.cpp
  core/planner/contacts.cpp
  core/planner/interior.cpp
  core/planner/approach_plane.cpp
  core/planner/pose.cpp
  core/planner/collision.cpp
  core/planner/ranking.cpp
  synth/scene.cpp
  synth/benchmark_set.cpp
  eval/scoring.cpp
  eval/pseudo_objects.cpp)
add_library(edgegrasp::core ALIAS edgegrasp_core)
target_include_directories(edgegrasp_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(edgegrasp_core PUBLIC edgegrasp_filters Eigen3::Eigen
                                     PRIVATE pcl_sample_consensus pcl_search pcl_kdtree)
set_target_properties(edgegrasp_core PROPERTIES EXPORT_NAME core)
edgegrasp_target_defaults(edgegrasp_core)

# IO library: PCD frames, strict YAML profiles and scenes, JSON, pictures. Depends on core.
add_library(edgegrasp_io
  io/strict_yaml.cpp
  io/scene_yaml.cpp
  io/cloud_io.cpp
  io/pcd_format.cpp
  io/output_files.cpp
  io/read_file.cpp
  io/edge_image.cpp
  io/profiles.cpp
  io/depth_frame.cpp
  io/grasp_json.cpp
  io/overlay.cpp)
add_library(edgegrasp::io ALIAS edgegrasp_io)
target_link_libraries(edgegrasp_io PUBLIC edgegrasp_core yaml-cpp opencv_core
                                          nlohmann_json::nlohmann_json
                                   PRIVATE pcl_common opencv_imgproc opencv_imgcodecs)
target_include_directories(edgegrasp_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
set_target_properties(edgegrasp_io PROPERTIES EXPORT_NAME io)
edgegrasp_target_defaults(edgegrasp_io)

# Command-line front ends as functions, so tests can drive them in-process.
find_package(CLI11 REQUIRED)
add_library(edgegrasp_cli STATIC
  cli/synth_cli.cpp
  cli/edges_cli.cpp
  cli/options.cpp
  cli/pcd_cli.cpp
  cli/eval_cli.cpp)
target_link_libraries(edgegrasp_cli PUBLIC edgegrasp_io PRIVATE CLI11::CLI11 opencv_imgproc)
edgegrasp_target_defaults(edgegrasp_cli)

# Grasp simulator on MuJoCo 2.2 (optional): worlds from scenes, trials, experiments.
if(EDGEGRASP_SIM)
  find_package(Threads REQUIRED)
  add_library(edgegrasp_simulator STATIC
    sim/physics_yaml.cpp
    sim/world.cpp
    sim/experiment.cpp
    sim/report.cpp)
  target_link_libraries(edgegrasp_simulator PUBLIC edgegrasp_io
                                      PRIVATE mujoco::mujoco opencv_imgproc Threads::Threads)
  edgegrasp_target_defaults(edgegrasp_simulator)
  if(EDGEGRASP_BUILD_APPS)
    add_library(edgegrasp_sim_cli STATIC cli/sim_cli.cpp)
    target_link_libraries(edgegrasp_sim_cli PUBLIC edgegrasp_cli edgegrasp_simulator
                                            PRIVATE CLI11::CLI11)
    edgegrasp_target_defaults(edgegrasp_sim_cli)
  endif()
endif()

install(TARGETS edgegrasp_core edgegrasp_io EXPORT edgegraspTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The live capture front end: PCL grabbers (OpenNI2, PCD replay) and an OpenCV window.
if(EDGEGRASP_KINECT AND EDGEGRASP_BUILD_APPS)
  find_package(OpenCV 4 REQUIRED COMPONENTS highgui)
  # The Kinect One grabber: always built (it refuses to construct without libfreenect2).
  add_library(edgegrasp_kinect2 STATIC io/kinect2_grabber.cpp)
  target_link_libraries(edgegrasp_kinect2 PUBLIC edgegrasp_io pcl_io)
  if(EDGEGRASP_FREENECT2)
    target_link_libraries(edgegrasp_kinect2 PRIVATE edgegrasp_freenect2)
    target_compile_definitions(edgegrasp_kinect2 PRIVATE EDGEGRASP_HAVE_FREENECT2)
  endif()
  edgegrasp_target_defaults(edgegrasp_kinect2)
  add_library(edgegrasp_live_cli STATIC cli/live_cli.cpp cli/frame_recorder.cpp)
  target_link_libraries(edgegrasp_live_cli PUBLIC edgegrasp_cli PRIVATE CLI11::CLI11 pcl_io
                                              edgegrasp_kinect2 opencv_highgui opencv_imgproc)
  edgegrasp_target_defaults(edgegrasp_live_cli)
  if(EDGEGRASP_SANITIZE)
    # PCL's grabber headers pull in the OpenNI 1 SDK header XnCppWrapper.h, whose
    # DepthMetaData binds misaligned references; that is not our code to fix.
    target_compile_options(edgegrasp_live_cli PRIVATE -fno-sanitize=alignment)
  endif()
endif()

# The Python module `edgegrasp` (pybind11 + numpy from Debian), when found. Debian's
# interpreter is used even when another python3 comes first on PATH.
if(EDGEGRASP_PYTHON AND (EDGEGRASP_SANITIZE OR EDGEGRASP_FUZZ))
  # An instrumented module does not load into an uninstrumented interpreter.
  message(STATUS "edgegrasp: no Python module in a sanitizer or fuzzing build")
  set(EDGEGRASP_PYTHON OFF)
endif()
if(EDGEGRASP_PYTHON)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  # The interpreter and its headers first (python3-dev): pybind11's own search is
  # REQUIRED and would stop the configure instead of building without the module.
  find_package(Python 3.6 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
endif()
if(EDGEGRASP_PYTHON AND Python_FOUND AND pybind11_FOUND)
  message(STATUS "edgegrasp: building the Python module for ${Python_EXECUTABLE} "
                 "(pybind11 ${pybind11_VERSION})")
  # samples/grippers and samples/cameras as C++ raw strings, regenerated when a profile
  # changes (the files are configure dependencies).
  set(_embedded "// Generated by src/CMakeLists.txt from samples/: do not edit.\n")
  string(APPEND _embedded "#include \"embedded_profiles.h\"\n")
  string(APPEND _embedded "namespace edgegrasp {\nnamespace python {\n")
  foreach(_kind grippers cameras)
    file(GLOB _files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/samples/${_kind}/*.yaml)
    list(SORT _files)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_files})
    set(_fn embeddedGrippers)
    if(_kind STREQUAL "cameras")
      set(_fn embeddedCameras)
    endif()
    string(APPEND _embedded "const std::map<std::string, std::string>&\n${_fn}()\n{\n"
                            "  static const std::map<std::string, std::string> m = {\n")
    foreach(_f ${_files})
      get_filename_component(_name ${_f} NAME_WLE)
      file(READ ${_f} _text)
      string(FIND "${_text}" ")eg_yaml\"" _clash)
      if(NOT _clash EQUAL -1)
        message(FATAL_ERROR "${_f} contains the raw-string delimiter )eg_yaml\"")
      endif()
      string(APPEND _embedded "      {\"${_name}\", R\"eg_yaml(${_text})eg_yaml\"},\n")
    endforeach()
    string(APPEND _embedded "  };\n  return m;\n}\n")
  endforeach()
  string(APPEND _embedded "} // namespace python\n} // namespace edgegrasp\n")
  # Written verbatim (no @VAR@ substitution), and only when it changed.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/python/embedded_profiles.cpp.new "${_embedded}")
  configure_file(${CMAKE_CURRENT_BINARY_DIR}/python/embedded_profiles.cpp.new
                 ${CMAKE_CURRENT_BINARY_DIR}/python/embedded_profiles.cpp COPYONLY)

  pybind11_add_module(edgegrasp_python MODULE python/edgegrasp_module.cpp
                      ${CMAKE_CURRENT_BINARY_DIR}/python/embedded_profiles.cpp)
  target_include_directories(edgegrasp_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/python)
  target_link_libraries(edgegrasp_python PRIVATE edgegrasp_io)
  target_compile_definitions(edgegrasp_python PRIVATE
                             EDGEGRASP_VERSION="${PROJECT_VERSION}")
  set_target_properties(edgegrasp_python PROPERTIES OUTPUT_NAME edgegrasp
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  edgegrasp_target_defaults(edgegrasp_python)
  # Where Debian's interpreter looks: /usr/lib/python3/dist-packages for the /usr prefix,
  # PREFIX/lib/python3.X/dist-packages otherwise (/usr/local: on sys.path by default);
  # recomputed for each configure unless EDGEGRASP_PYTHON_INSTALL_DIR is given.
  set(EDGEGRASP_PYTHON_INSTALL_DIR "" CACHE STRING
      "Python module install folder, relative to the prefix (empty: Debian's own)")
  if(EDGEGRASP_PYTHON_INSTALL_DIR)
    set(_site "${EDGEGRASP_PYTHON_INSTALL_DIR}")
  elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(_site "lib/python3/dist-packages")
  else()
    set(_site "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
  endif()
  install(TARGETS edgegrasp_python LIBRARY DESTINATION ${_site})
  set(EDGEGRASP_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the module's interpreter")
elseif(EDGEGRASP_PYTHON)
  message(STATUS "edgegrasp: pybind11 or Python headers not found (pybind11-dev, "
                 "python3-dev): built without the Python module")
endif()
