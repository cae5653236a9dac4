# Runs `ABRADE COMMAND INPUT --out OUT` (COMMAND: run unless given) and checks the three promises the program makes on bad
# input: exit code 2, one message "abrade: error: ..." matching EXPECT, and nothing created at
# OUT. When EXPECT is not given, it is the regular expression on INPUT's "# expect: " line.
#
#   cmake -DABRADE=<program> -DINPUT=<file.toml> -DOUT=<dir> [-DEXPECT=<regex>] [-DCOMMAND=sample]
#         -P expect_input_error.cmake

foreach(variable ABRADE INPUT OUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "expect_input_error.cmake: -D${variable}=... is required")
  endif()
endforeach()

if(NOT DEFINED COMMAND)
  set(COMMAND run)
endif()

if(NOT DEFINED EXPECT)
  file(STRINGS "${INPUT}" EXPECT LIMIT_COUNT 1 REGEX "^# expect: ")
  if(EXPECT STREQUAL "")
    message(FATAL_ERROR "${INPUT} has no '# expect: <regex>' line")
  endif()
  string(REGEX REPLACE "^# expect: " "" EXPECT "${EXPECT}")
endif()

# A fresh output directory: it must still not exist when the program has failed.
file(REMOVE_RECURSE "${OUT}")

set(ARGS "${COMMAND}|${INPUT}|--out|${OUT}")
include(${CMAKE_CURRENT_LIST_DIR}/expect_bad_input_exit.cmake)
if(NOT output MATCHES "abrade: error: ")
  message(FATAL_ERROR "expected a line 'abrade: error: ...'. Output:\n${output}")
endif()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "expected nothing written on bad input, but ${OUT} exists")
endif()
