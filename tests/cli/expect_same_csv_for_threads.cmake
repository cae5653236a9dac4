# Runs `ABRADE run INPUT --threads 1` and `--threads 2` into two folders and checks that the
# two series.csv files are identical byte for byte (results never depend on the threads).
#
#   cmake -DABRADE=<program> -DINPUT=<file.toml> -DOUT=<dir> -P expect_same_csv_for_threads.cmake

foreach(variable ABRADE INPUT OUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "expect_same_csv_for_threads.cmake: -D${variable}=... is required")
  endif()
endforeach()

foreach(threads 1 2)
  file(REMOVE_RECURSE "${OUT}/threads${threads}")
  execute_process(
    COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}/threads${threads}" --threads ${threads}
    RESULT_VARIABLE exit_code
    OUTPUT_VARIABLE output
    ERROR_VARIABLE output
    TIMEOUT 300)
  if(NOT exit_code STREQUAL "0")
    message(FATAL_ERROR "run with ${threads} thread(s) failed (${exit_code}):\n${output}")
  endif()
endforeach()

file(READ "${OUT}/threads1/series.csv" one)
file(READ "${OUT}/threads2/series.csv" two)
string(LENGTH "${one}" length)
if(length LESS 200)
  message(FATAL_ERROR "series.csv is suspiciously short (${length} bytes)")
endif()
if(NOT one STREQUAL two)
  message(FATAL_ERROR "series.csv differs between 1 and 2 threads")
endif()
message(STATUS "series.csv identical for 1 and 2 threads (${length} bytes)")
