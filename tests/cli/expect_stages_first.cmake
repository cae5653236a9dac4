# Runs three series with --jobs 2 and checks from the parent's "[run] started JOB" lines that
# every series' stages started before any test (a test's id is SERIES/TEST), that the jobs
# are queued with the longer tests first (the half-rate one, then by wear coefficient, the
# larger first; each starts once its series' stages are done), and that the
# test restricted to k = 0 ran there only and is in run.json there only, with its rate, and
# that each test ended with its cost (steps, full and partial contact-list builds, wall time,
# ms per step). The test marked on_request does not run then, but does by its --job, and
# --on-request runs it alone, then the report; a resumed run keeps its output (and no longer
# asks for it), a fresh run removes it.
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
if(NOT count EQUAL 7)
  message(FATAL_ERROR "expected 7 jobs started (3 series, 3 + 1 tests), found ${count}:\n"
                      "${messages}")
endif()
set(cost "done: axial strain [0-9.]+% after [0-9.]+ s simulated, ")
string(APPEND cost "this process [1-9][0-9]* steps \\([0-9]+ full contact-list builds, [0-9]+ partial\\) in [0-9.]+ min, ")
string(APPEND cost "[0-9.]+ ms per step")
string(REGEX MATCHALL "${cost}" dones "${messages}")
list(LENGTH dones count)
if(NOT count EQUAL 4)
  message(FATAL_ERROR "expected a cost line from each of the 4 tests, found ${count}:\n"
                      "${messages}")
endif()
set(test_seen FALSE)
foreach(start IN LISTS starts)
  if(start MATCHES "/")
    set(test_seen TRUE)
  elseif(test_seen)
    message(FATAL_ERROR "a series' stages started after a test:\n${starts}")
  endif()
endforeach()
set(queue "k0, k1e-07, k1e-06, k0/shear5-half-rate, k1e-06/shear5, k1e-07/shear5, k0/shear5")
string(FIND "${messages}" "[run] jobs in order: ${queue}\n" at)
if(at EQUAL -1)
  message(FATAL_ERROR "expected the jobs in order: ${queue}\n${messages}")
endif()

if(NOT EXISTS "${OUT}/k0/shear5-half-rate/series.csv")
  message(FATAL_ERROR "the k = 0 series did not run shear5-half-rate")
endif()
foreach(series k1e-07 k1e-06)
  if(EXISTS "${OUT}/${series}/shear5-half-rate")
    message(FATAL_ERROR "${series} ran shear5-half-rate, a test of the k = 0 series only")
  endif()
endforeach()
file(READ "${OUT}/run.json" manifest)
string(REGEX MATCHALL "\"name\": \"shear5-half-rate\"[^}]*" entries "${manifest}")
list(LENGTH entries count)
if(NOT count EQUAL 1 OR NOT entries MATCHES "\"from\": \"iso5\"" OR
   NOT entries MATCHES "\"axial_strain_rate\": 0.1,")
  message(FATAL_ERROR "expected one run.json entry of shear5-half-rate, from iso5 at 0.1 /s:\n"
                      "${manifest}")
endif()

set(hint "\\[run\\] on request only, not run: k0/shear5-on-request; run them with [^\n]+ ")
string(APPEND hint "--on-request, or one with --job SERIES/TEST and then abrade plot ")
if(EXISTS "${OUT}/k0/shear5-on-request" OR NOT messages MATCHES "${hint}")
  message(FATAL_ERROR "the test on request ran, or its message is missing:\n${messages}")
endif()
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --job k0/shear5-on-request
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 0 OR NOT EXISTS "${OUT}/k0/shear5-on-request/series.csv")
  message(FATAL_ERROR "the test on request did not run by its --job (${code}):\n${messages}")
endif()
# --on-request runs the tests on request alone (not even the sample again), then the report.
file(REMOVE_RECURSE "${OUT}/k0/shear5-on-request")
file(REMOVE "${OUT}/report.md")
file(TIMESTAMP "${OUT}/k0/shear5/series.csv" before)
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --on-request --jobs 2
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
file(TIMESTAMP "${OUT}/k0/shear5/series.csv" after)
string(REGEX MATCHALL "\\[run\\] started [^\n]+" starts "${messages}")
if(NOT code EQUAL 0 OR NOT EXISTS "${OUT}/k0/shear5-on-request/series.csv" OR
   NOT EXISTS "${OUT}/report.md" OR NOT starts STREQUAL "[run] started k0/shear5-on-request" OR
   NOT before STREQUAL after OR messages MATCHES "\\[sample\\]")
  message(FATAL_ERROR "--on-request did not run the test on request alone, then the report "
                      "(${code}; started: ${starts}):\n${messages}")
endif()
# Without the states of a run of the whole file it says so, and runs nothing.
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}-empty" --on-request
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 2 OR NOT messages MATCHES "--on-request: k0/shear5-on-request starts from [^\n]+iso5.ckpt, which does not exist" OR
   EXISTS "${OUT}-empty/k0/shear5-on-request")
  message(FATAL_ERROR "--on-request without states did not fail clearly (${code}):\n${messages}")
endif()
file(REMOVE_RECURSE "${OUT}-empty")
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --on-request --job k0
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 2 OR NOT messages MATCHES "--job excludes --on-request")
  message(FATAL_ERROR "--on-request with --job was accepted (${code}):\n${messages}")
endif()

execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --jobs 2 --resume
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 0 OR NOT EXISTS "${OUT}/k0/shear5-on-request/series.csv" OR
   messages MATCHES "runs on request only")
  message(FATAL_ERROR "a resumed run lost the test on request's output, or asked for it "
                      "again (${code}):\n${messages}")
endif()
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --jobs 2
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 0 OR EXISTS "${OUT}/k0/shear5-on-request")
  message(FATAL_ERROR "a fresh run kept the output of the test on request, made from the "
                      "states it replaced (${code}):\n${messages}")
endif()
