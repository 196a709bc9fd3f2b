# libFuzzer harnesses (EDGEGRASP_FUZZ=ON, clang only). Every edgegrasp target of this
# build carries -fsanitize=fuzzer-no-link,address,undefined (EdgegraspHelpers.cmake);
# the harnesses add libFuzzer's main.
foreach(h fuzz_pcd fuzz_frame fuzz_yaml fuzz_image)
  add_executable(${h} ${h}.cpp)
  target_link_libraries(${h} PRIVATE edgegrasp_io)
  edgegrasp_target_defaults(${h})
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(make_pcd_seeds make_pcd_seeds.cpp)
target_link_libraries(make_pcd_seeds PRIVATE pcl_io pcl_common)
target_include_directories(make_pcd_seeds SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
edgegrasp_target_defaults(make_pcd_seeds)
