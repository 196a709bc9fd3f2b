# The PCL extension module: organized-cloud edge filters, templated on the point type and
# explicitly instantiated for the common XYZ types (EDGEGRASP_NO_PRECOMPILE for others).
add_library(edgegrasp_filters STATIC
  src/edge_params.cpp
  src/label_edges.cpp
  src/depth_discontinuity.cpp
  src/curvature_discontinuity.cpp
  src/edge_cleanup.cpp
  src/edge_workspace.cpp
  src/organized_edge_labeler.cpp
  src/edge_type_filter.cpp)
add_library(edgegrasp::filters ALIAS edgegrasp_filters)
target_include_directories(edgegrasp_filters PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(edgegrasp_filters SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(edgegrasp_filters PUBLIC pcl_common pcl_filters Eigen3::Eigen)
set_target_properties(edgegrasp_filters PROPERTIES EXPORT_NAME filters)
edgegrasp_target_defaults(edgegrasp_filters)
# The crease test's batch kernels vectorize only when GCC may compute both sides of a
# select (no floating-point traps are ever enabled here) and sqrt needs no errno; both
# leave every value as it was: the same correctly rounded operations, no fusing or
# reordering (that would take -ffp-contract or -fassociative-math).
set_source_files_properties(src/curvature_discontinuity.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
install(TARGETS edgegrasp_filters EXPORT edgegraspTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The headers (impl/ and detail/ included) are installed by directory from the top-level
# CMakeLists.txt; detail/edge_stages.h includes only installed headers.
