# `abrade plot`: on a synthetic run (written by tools/test_abrade_plot.py --write-run) it exits 0
# and writes report.md and the figures; on a folder without run.json it exits 2 naming the file
# and writes nothing; with ABRADE_TOOLS_DIR pointing where the tool is not, it exits 2 naming it.
#
#   cmake -DABRADE=<program> -DTOOLS=<tools dir> -DOUT=<dir> -P expect_plot.cmake

foreach(variable ABRADE TOOLS OUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "expect_plot.cmake: -D${variable}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")

# Runs `abrade plot DIR` with the given environment; sets code and output in the caller.
function(plot dir)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env ${ARGN} "${ABRADE}" plot "${dir}"
    RESULT_VARIABLE exit_code
    OUTPUT_VARIABLE standard_output
    ERROR_VARIABLE standard_error
    TIMEOUT 60)
  set(code "${exit_code}" PARENT_SCOPE)
  set(output "${standard_output}${standard_error}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND /usr/bin/python3 "${TOOLS}/test_abrade_plot.py" --write-run "${OUT}/run"
                RESULT_VARIABLE exit_code)
if(NOT exit_code STREQUAL "0")
  message(FATAL_ERROR "could not write the synthetic run (exit ${exit_code})")
endif()

plot("${OUT}/run")
if(NOT code STREQUAL "0")
  message(FATAL_ERROR "expected exit code 0 on the synthetic run, got '${code}'. Output:\n${output}")
endif()
foreach(file report.md figures/series_k0.png figures/friction.png figures/wear.png)
  if(NOT EXISTS "${OUT}/run/${file}")
    message(FATAL_ERROR "expected ${OUT}/run/${file}. Output:\n${output}")
  endif()
endforeach()

file(MAKE_DIRECTORY "${OUT}/empty")
plot("${OUT}/empty")
if(NOT code STREQUAL "2" OR NOT output MATCHES "abrade: error: .*empty/run\\.json: cannot read")
  message(FATAL_ERROR "expected exit 2 naming run.json, got '${code}'. Output:\n${output}")
endif()
file(GLOB left "${OUT}/empty/*" "${OUT}/empty/.*")
if(left)
  message(FATAL_ERROR "expected nothing written on bad input, found ${left}")
endif()

plot("${OUT}/run" ABRADE_TOOLS_DIR=${OUT}/no-tools)
if(NOT code STREQUAL "2" OR NOT output MATCHES "no-tools/abrade_plot.py: the plot tool is missing")
  message(FATAL_ERROR "expected exit 2 naming the missing tool, got '${code}'. Output:\n${output}")
endif()
