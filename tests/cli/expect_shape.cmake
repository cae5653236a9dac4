# Runs `ABRADE shape --seed 3 --out OUT/stone.stl` and checks that it exits with code 0,
# prints the sieve size, and writes a binary STL of the expected size (84 + 50 bytes per
# triangle; the default stone has 4000 vertices, so 7996 triangles).
#
#   cmake -DABRADE=<program> -DOUT=<dir> -P expect_shape.cmake

foreach(variable ABRADE OUT)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "expect_shape.cmake: -D${variable}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

execute_process(
  COMMAND "${ABRADE}" shape --seed 3 --out "${OUT}/stone.stl"
  RESULT_VARIABLE exit_code
  OUTPUT_VARIABLE standard_output
  ERROR_VARIABLE standard_error
  TIMEOUT 120)

if(NOT exit_code STREQUAL "0")
  message(FATAL_ERROR "expected exit code 0, got '${exit_code}'. Output:\n"
                      "${standard_output}${standard_error}")
endif()
if(NOT standard_output MATCHES "sieve size a +0\\.[0-9]+")
  message(FATAL_ERROR "expected the sieve size in the output:\n${standard_output}")
endif()
file(SIZE "${OUT}/stone.stl" size)
math(EXPR expected "84 + 50 * 7996")
if(NOT size EQUAL expected)
  message(FATAL_ERROR "expected ${OUT}/stone.stl of ${expected} bytes, got ${size}")
endif()
