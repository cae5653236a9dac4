# Runs `ABRADE ARGS...` (ARGS separated by |) and checks that it is refused as bad input: exit
# code 2 and a message matching EXPECT (the output is left in `output` for a script that
# includes this one and checks more).
#
#   cmake -DABRADE=<program> "-DARGS=bench|b1d|..." -DEXPECT=<regex> -P expect_bad_input_exit.cmake

foreach(variable ABRADE ARGS EXPECT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "expect_bad_input_exit.cmake: -D${variable}=... is required")
  endif()
endforeach()

string(REPLACE "|" ";" ARGS "${ARGS}")
execute_process(
  COMMAND "${ABRADE}" ${ARGS}
  RESULT_VARIABLE exit_code
  OUTPUT_VARIABLE standard_output
  ERROR_VARIABLE standard_error
  TIMEOUT 60)
set(output "${standard_output}${standard_error}")

if(NOT exit_code STREQUAL "2")
  message(FATAL_ERROR "expected exit code 2 (bad input), got '${exit_code}'. Output:\n${output}")
endif()
if(NOT output MATCHES "${EXPECT}")
  message(FATAL_ERROR "expected the message to match\n  ${EXPECT}\nOutput:\n${output}")
endif()
