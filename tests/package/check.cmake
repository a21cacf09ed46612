# With BUILD_DIR: installs it into WORK_DIR/prefix and builds + runs the consumer in CONSUMER_DIR
# against that prefix. With KSPIN_SOURCE_DIR: builds + runs CONSUMER_DIR, which adds kspin's
# source tree with add_subdirectory().
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
  message("${out}")
endfunction()
if(DEFINED BUILD_DIR)
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
  # The programs (EXPECT_PROGRAMS, comma-separated) are installed into prefix/bin and run.
  string(REPLACE "," ";" programs "${EXPECT_PROGRAMS}")
  foreach(program IN LISTS programs)
    if(NOT EXISTS "${WORK_DIR}/prefix/bin/${program}")
      message(FATAL_ERROR "cmake --install did not install ${program} into ${WORK_DIR}/prefix/bin")
    endif()
    run("${WORK_DIR}/prefix/bin/${program}" --help)
  endforeach()
  run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
      -DCMAKE_CXX_COMPILER=${CXX})
else()
  run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -DKSPIN_SOURCE_DIR=${KSPIN_SOURCE_DIR}
      -DCMAKE_CXX_COMPILER=${CXX})
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/kspin_consumer")
