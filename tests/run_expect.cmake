# Runs COMMAND (a ;-list) and checks its exit code (EXPECT_CODE) and that its stdout + stderr
# match EXPECT_REGEX. Optional: a second command THEN (run after the first succeeds) with
# THEN_REGEX, for round trips such as solve --solution, then --evaluate.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT code STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_CODE}\n${all}")
endif()
if(NOT all MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "output does not match '${EXPECT_REGEX}':\n${all}")
endif()
if(NOT THEN STREQUAL "")
  execute_process(COMMAND ${THEN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code STREQUAL "0" OR NOT "${out}${err}" MATCHES "${THEN_REGEX}")
    message(FATAL_ERROR "second command: exit code ${code}, output does not match '${THEN_REGEX}':\n${out}${err}")
  endif()
endif()
