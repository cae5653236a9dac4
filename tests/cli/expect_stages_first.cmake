# Runs three series with --jobs 2 and checks from the parent's "[run] started JOB" lines that
# every series' stages started before any test (a test's id is SERIES/TEST).
#
#   cmake -DABRADE=<program> -DINPUT=<file.toml> -DOUT=<dir> -P expect_stages_first.cmake

file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --jobs 2
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "the run failed (${code}):\n${messages}")
endif()
string(REGEX MATCHALL "\\[run\\] started [^\n]+" starts "${messages}")
list(LENGTH starts count)
if(NOT count EQUAL 6)
  message(FATAL_ERROR "expected 6 jobs started (3 series, 3 tests), found ${count}:\n${messages}")
endif()
set(test_seen FALSE)
foreach(start IN LISTS starts)
  if(start MATCHES "/")
    set(test_seen TRUE)
  elseif(test_seen)
    message(FATAL_ERROR "a series' stages started after a test:\n${starts}")
  endif()
endforeach()
