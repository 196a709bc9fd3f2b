# The ROS 1 node's library (edgegrasp_ros_node), when Debian's ROS 1 dev packages are
# found (cmake/debian-packages-ros.txt). In a directory of its own: tf2_ros pulls in
# catkin's all.cmake, whose variables then stay in this scope. Its global side effects are
# held back: no BUILD_SHARED_LIBS cache entry (a normal variable makes its option() a
# no-op; the project's libraries are STATIC anyway), and no setup files installed into
# the prefix root. Left alone: catkin's enable_testing(), its `tests`/`run_tests` targets
# and its devel/ and test_results/ folders in the build tree.
set(BUILD_SHARED_LIBS OFF)
set(CATKIN_INSTALL_INTO_PREFIX_ROOT FALSE)
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  # catkin runs Python (catkin_pkg) while configuring; another python3 first on PATH
  # lacks it and would stop the configure.
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
set(_ros_packages roscpp sensor_msgs geometry_msgs visualization_msgs std_msgs std_srvs
                  tf2_ros)
set(_ros_missing "")
# catkin first: the message packages' own configs require it (a missing one would stop
# the whole configure instead of building without ROS), and it runs catkin_pkg.
find_file(_catkin_config catkinConfig.cmake PATH_SUFFIXES share/catkin/cmake NO_CACHE)
if(NOT _catkin_config)
  set(_ros_missing "catkin")
else()
  set(_catkin_pkg 1)
  if(PYTHON_EXECUTABLE)
    execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import catkin_pkg"
                    RESULT_VARIABLE _catkin_pkg OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(NOT _catkin_pkg EQUAL 0)
    set(_ros_missing "catkin_pkg for ${PYTHON_EXECUTABLE} (python3-catkin-pkg)")
  else()
    find_package(catkin CONFIG QUIET)
    if(NOT catkin_FOUND)
      set(_ros_missing "catkin")
    endif()
  endif()
endif()
if(NOT _ros_missing)
  foreach(_p ${_ros_packages})
    find_package(${_p} CONFIG QUIET)
    if(NOT ${_p}_FOUND)
      list(APPEND _ros_missing ${_p})
    endif()
  endforeach()
endif()
if(_ros_missing)
  message(STATUS "edgegrasp: ROS 1 not found (missing ${_ros_missing}): built without "
                 "edgegrasp_ros (cmake/debian-packages-ros.txt)")
  set(EDGEGRASP_ROS OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "edgegrasp: building the ROS 1 node edgegrasp_ros (roscpp ${roscpp_VERSION})")

set(_ros_includes "")
set(_ros_libraries "")
foreach(_p ${_ros_packages})
  list(APPEND _ros_includes ${${_p}_INCLUDE_DIRS})
  list(APPEND _ros_libraries ${${_p}_LIBRARIES})
endforeach()
list(REMOVE_DUPLICATES _ros_includes)

add_library(edgegrasp_ros_node STATIC ros_messages.cpp grasp_node.cpp)
target_include_directories(edgegrasp_ros_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(edgegrasp_ros_node SYSTEM PUBLIC ${_ros_includes})
target_link_libraries(edgegrasp_ros_node PUBLIC edgegrasp_io ${_ros_libraries})
edgegrasp_target_defaults(edgegrasp_ros_node)
