# Runs `ABRADE run INPUT --out OUT` on a valid file and checks that it exits with code 0 and
# creates OUT.
#
#   cmake -DABRADE=<program> -DINPUT=<file.toml> -DOUT=<dir> -P expect_success.cmake

foreach(variable ABRADE INPUT OUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "expect_success.cmake: -D${variable}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")

execute_process(
  COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}"
  RESULT_VARIABLE exit_code
  OUTPUT_VARIABLE standard_output
  ERROR_VARIABLE standard_error
  TIMEOUT 300)

if(NOT exit_code STREQUAL "0")
  message(FATAL_ERROR "expected exit code 0, got '${exit_code}'. Output:\n"
                      "${standard_output}${standard_error}")
endif()
if(NOT IS_DIRECTORY "${OUT}")
  message(FATAL_ERROR "expected the run to create ${OUT}")
endif()
