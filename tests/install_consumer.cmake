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
# The installed programs, run from a folder outside both trees: the installed sample
# scene, profiles by name, the JSON Schema where the README says.
set(P ${WORK}/prefix)
foreach(f share/edgegrasp/grippers/robotiq_2f85.yaml share/edgegrasp/cameras/kinect_v1.yaml
          share/edgegrasp/scenes/table_mixed.yaml
          share/edgegrasp/schema/edgegrasp.grasps-1.schema.json bin/edgegrasp_pcd)
  if(NOT EXISTS ${P}/${f})
    message(FATAL_ERROR "not installed: ${P}/${f}")
  endif()
endforeach()
file(MAKE_DIRECTORY ${WORK}/elsewhere)
execute_process(COMMAND ${P}/bin/edgegrasp_synth ${P}/share/edgegrasp/scenes/table_mixed.yaml
                        -o installed.pcd
                WORKING_DIRECTORY ${WORK}/elsewhere RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installed edgegrasp_synth failed: ${err}")
endif()
execute_process(COMMAND ${P}/bin/edgegrasp_pcd installed.pcd -o g.json --gripper robotiq_2f85
                        --camera kinect_v1
                WORKING_DIRECTORY ${WORK}/elsewhere RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "wrote g.json \\([1-9][0-9]* grasps\\)")
  message(FATAL_ERROR "installed edgegrasp_pcd with profiles by name: ${rc}\n${out}${err}")
endif()
message(STATUS "installed programs: ${out}")
file(REMOVE_RECURSE ${WORK})
