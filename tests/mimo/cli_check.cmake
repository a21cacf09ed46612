# Runs PROGRAM with the space-separated ARGUMENTS and requires exit code 2 and MESSAGE (a regular
# expression) on stderr, prefixed with the program's name.
separate_arguments(argument_list UNIX_COMMAND "${ARGUMENTS}")
execute_process(COMMAND ${PROGRAM} ${argument_list} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got '${code}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "kspin-mimo: [^\n]*${MESSAGE}")
  message(FATAL_ERROR "stderr does not match 'kspin-mimo: ...${MESSAGE}':\n${err}")
endif()
