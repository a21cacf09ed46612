# Runs PROGRAM with the space-separated ARGUMENTS and requires exit code EXPECT_CODE (default 2:
# bad input; 1: a file that cannot be read or written) and MESSAGE (a regular expression) on
# stderr, prefixed with the program's name.
if(NOT DEFINED EXPECT_CODE OR EXPECT_CODE STREQUAL "")
  set(EXPECT_CODE 2)
endif()
separate_arguments(argument_list UNIX_COMMAND "${ARGUMENTS}")
execute_process(COMMAND ${PROGRAM} ${argument_list} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL EXPECT_CODE)
  message(FATAL_ERROR "expected exit code ${EXPECT_CODE}, got '${code}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "kspin-mimo: [^\n]*${MESSAGE}")
  message(FATAL_ERROR "stderr does not match 'kspin-mimo: ...${MESSAGE}':\n${err}")
endif()
