# ctest helper: install edgegrasp into a scratch prefix, build samples/pipeline against it
# with find_package(edgegrasp), and run it on a generated cloud.
foreach(v SOURCE_DIR BINARY_DIR WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_consumer.cmake needs -D${v}=...")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/samples/pipeline -B ${WORK}/build
    -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK}/build -j2)
run(${BINARY_DIR}/apps/edgegrasp_synth ${SOURCE_DIR}/samples/scenes/table_mixed.yaml
    -o ${WORK}/scene.pcd)
run(${WORK}/build/compose ${WORK}/scene.pcd)
file(REMOVE_RECURSE ${WORK})
