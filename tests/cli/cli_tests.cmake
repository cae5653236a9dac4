# Command-line tests: each runs the real program on a file under tests/cli/. Included from
# tests/CMakeLists.txt.
#
# Every file under bad/ is good/tiny.toml with one defect, and its first line
# "# expect: <regex>" says what the error message must match; the unit test
# ExperimentBadFiles checks the same lines against the loader directly.

set(ABRADE_CLI_DIR ${CMAKE_CURRENT_LIST_DIR})
set(ABRADE_CLI_OUT ${CMAKE_BINARY_DIR}/cli-out)

file(GLOB ABRADE_CLI_BAD_FILES CONFIGURE_DEPENDS ${ABRADE_CLI_DIR}/bad/*.toml)
foreach(input IN LISTS ABRADE_CLI_BAD_FILES)
  get_filename_component(name ${input} NAME_WE)
  add_test(NAME cli_bad_${name}
           COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> -DINPUT=${input}
                   -DOUT=${ABRADE_CLI_OUT}/bad_${name}
                   -P ${ABRADE_CLI_DIR}/expect_input_error.cmake)
endforeach()

# Bad triaxial experiment files given to `abrade sample`: exit 2, nothing written.
file(GLOB ABRADE_CLI_BAD_SAMPLE_FILES CONFIGURE_DEPENDS ${ABRADE_CLI_DIR}/bad_sample/*.toml)
foreach(input IN LISTS ABRADE_CLI_BAD_SAMPLE_FILES)
  get_filename_component(name ${input} NAME_WE)
  add_test(NAME cli_bad_sample_${name}
           COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> -DINPUT=${input} -DCOMMAND=sample
                   -DOUT=${ABRADE_CLI_OUT}/bad_sample_${name}
                   -P ${ABRADE_CLI_DIR}/expect_input_error.cmake)
endforeach()

# A file that does not exist cannot carry its own expectation.
add_test(NAME cli_bad_missing_file
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade>
                 -DINPUT=${ABRADE_CLI_DIR}/bad/missing_file.toml
                 "-DEXPECT=missing_file.toml: cannot read the experiment file: no such file"
                 -DOUT=${ABRADE_CLI_OUT}/bad_missing_file
                 -P ${ABRADE_CLI_DIR}/expect_input_error.cmake)

add_test(NAME cli_good_tiny
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade>
                 -DINPUT=${ABRADE_CLI_DIR}/good/tiny.toml -DOUT=${ABRADE_CLI_OUT}/good_tiny
                 -P ${ABRADE_CLI_DIR}/expect_success.cmake)

# The same input gives the same CSV, bit for bit, with 1 and 2 threads.
add_test(NAME cli_same_csv_for_1_and_2_threads
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade>
                 -DINPUT=${ABRADE_CLI_DIR}/good/determinism.toml -DOUT=${ABRADE_CLI_OUT}/threads
                 -P ${ABRADE_CLI_DIR}/expect_same_csv_for_threads.cmake)
set_tests_properties(cli_same_csv_for_1_and_2_threads PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

add_test(NAME cli_shape_stl
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> -DOUT=${ABRADE_CLI_OUT}/shape
                 -P ${ABRADE_CLI_DIR}/expect_shape.cmake)

# The triaxial sequence: sample, two stages, two tests as parallel processes; resumed after
# losing a checkpoint and a result, the series are the same bit for bit.
add_test(NAME cli_triaxial_jobs_and_resume
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade>
                 -DINPUT=${ABRADE_CLI_DIR}/good/triaxial-tiny.toml -DOUT=${ABRADE_CLI_OUT}/triaxial
                 -P ${ABRADE_CLI_DIR}/expect_triaxial_resume.cmake)
set_tests_properties(cli_triaxial_jobs_and_resume PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# With --jobs 2, every series' stages start before any test, so no series waits behind the
# tests of another; a test restricted to one series runs in that one only.
add_test(NAME cli_triaxial_stages_before_tests
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade>
                 -DINPUT=${ABRADE_CLI_DIR}/good/triaxial-three-series.toml
                 -DOUT=${ABRADE_CLI_OUT}/three_series -P ${ABRADE_CLI_DIR}/expect_stages_first.cmake)
set_tests_properties(cli_triaxial_stages_before_tests PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The figures and report tool on synthetic runs whose verdicts are known (tools/, Python).
add_test(NAME plot_tool COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/test_abrade_plot.py)

# `abrade plot`: exit 0 with the outputs on a synthetic run, exit 2 without run.json or tool.
add_test(NAME cli_plot
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> -DTOOLS=${CMAKE_SOURCE_DIR}/tools
                 -DOUT=${ABRADE_CLI_OUT}/plot -P ${ABRADE_CLI_DIR}/expect_plot.cmake)

# Numerical faults (docs/reliability.md): legal inputs that blow up stop with exit code 3, a
# message naming the body, the quantity, the step (and the stage), fault.ckpt and a VTK frame.
add_test(NAME cli_fault_runaway_gravity
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> -DCOMMAND=run
                 -DINPUT=${ABRADE_CLI_DIR}/fault/runaway_gravity.toml
                 -DOUT=${ABRADE_CLI_OUT}/fault_gravity
                 -P ${ABRADE_CLI_DIR}/expect_numerical_fault.cmake)
add_test(NAME cli_fault_runaway_sample
         COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> -DCOMMAND=sample
                 -DINPUT=${ABRADE_CLI_DIR}/fault/runaway_sample.toml
                 -DOUT=${ABRADE_CLI_OUT}/fault_sample -DFOLDER=sample -DRESUME=ON
                 -P ${ABRADE_CLI_DIR}/expect_numerical_fault.cmake)

# SIGKILL at six points of the tiny triaxial sequence (one inside a checkpoint write), resumed
# after each: every checkpoint and series is the same byte for byte as without the kills.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_triaxial_sigkill_resume
           COMMAND ${Python3_EXECUTABLE} ${ABRADE_CLI_DIR}/expect_kill_resume.py
                   $<TARGET_FILE:abrade> ${ABRADE_CLI_DIR}/good/triaxial-tiny.toml
                   ${ABRADE_CLI_OUT}/sigkill)
  set_tests_properties(cli_triaxial_sigkill_resume PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                                                              TIMEOUT 600)
endif()

# Counts and lengths on the command line must be > 0, and the message says so (not CLI11's
# range with the largest double in 309 digits). ARGS: the program's arguments, separated by |.
function(abrade_option_test name args expect)
  add_test(NAME cli_option_${name}
           COMMAND ${CMAKE_COMMAND} -DABRADE=$<TARGET_FILE:abrade> "-DARGS=${args}"
                   "-DEXPECT=${expect}" -P ${ABRADE_CLI_DIR}/expect_bad_input_exit.cmake)
endfunction()
set(ABRADE_ANY_FILE ${ABRADE_CLI_DIR}/good/tiny.toml)
abrade_option_test(bench_steps_zero "bench|b1d|--state|${ABRADE_ANY_FILE}|--steps|0"
                   "--steps: expected a number > 0, got 0\n")
abrade_option_test(bench_skin_negative "bench|b1d|--state|${ABRADE_ANY_FILE}|--steps|5|--skin|-1e-3"
                   "--skin: expected a number > 0, got -1e-3")
abrade_option_test(run_threads_not_a_number "run|${ABRADE_ANY_FILE}|--threads|zero"
                   "--threads: expected a number > 0, got 'zero'")
