# Called by CTest (see CMakeLists.txt beside this file).
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/install)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "command failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${HANDPOSE_BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
# The shipped models are installed with the data; where the source tree has them, the consumer
# tracks a frame with the installed copies.
set(models ${prefix}/share/handpose/models)
if(EXISTS ${HANDPOSE_SOURCE_DIR}/data/models/convnet.bin)
  if(NOT EXISTS ${models}/forest.bin OR NOT EXISTS ${models}/convnet.bin OR NOT EXISTS ${models}/README.md)
    message(FATAL_ERROR "cmake --install did not put the shipped models in ${models}")
  endif()
  set(ENV{HANDPOSE_MODEL_DIR} ${models})
endif()
run(${WORK_DIR}/build/consumer ${SHARED_DATA_DIR}/nyu/depth_1_0000001.png)
message(STATUS "consumer printed: ${last_output}")
if(NOT last_output MATCHES "uvd round trip ok")
  message(FATAL_ERROR "the consumer did not run as expected")
endif()
if(DEFINED ENV{HANDPOSE_MODEL_DIR} AND EXISTS ${SHARED_DATA_DIR}/nyu/depth_1_0000001.png
   AND NOT last_output MATCHES "tracked with ${models}/convnet.bin: hand found")
  message(FATAL_ERROR "the consumer did not track NYU frame 1 with the installed models")
endif()
