# cmake -P script: install, configure the consumer against the install, build and run it.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer ${WORK_DIR}/build)
# Installed where the package says, the plugin sits beside mrqp's own.
run(${CMAKE_COMMAND} --install ${WORK_DIR}/build)
file(GLOB installed ${WORK_DIR}/prefix/lib*/mrqp/plugins/libmrqp_plugin_consumer_hello.so)
file(GLOB own ${WORK_DIR}/prefix/lib*/mrqp/plugins/libmrqp_plugin_task_com.so)
if(NOT installed OR NOT own)
  message(FATAL_ERROR "the consumer plugin is not installed beside mrqp's plugins "
                      "(${WORK_DIR}/prefix/lib*/mrqp/plugins)")
endif()
