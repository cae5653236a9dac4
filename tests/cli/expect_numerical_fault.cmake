# Runs a legal input made to blow up and checks what a numerical fault gives: exit code 3, the
# message of the file's first line ("# expect: <regex>"), and the diagnostic files fault.ckpt
# (a checkpoint: it begins with the magic ABRADECK) and the VTK frame in OUT/FOLDER. With
# -DRESUME=ON (a triaxial file), fault.ckpt must also restore: copied to a fresh output
# folder as sample/sample.ckpt, `run --resume` takes it and meets the fault again one step
# later, in the first isotropic stage.
#
#   cmake -DABRADE=<program> -DCOMMAND=run|sample -DINPUT=<file.toml> -DOUT=<dir>
#         [-DFOLDER=<dir of the fault files inside OUT>] [-DRESUME=ON]
#         -P expect_numerical_fault.cmake

file(REMOVE_RECURSE "${OUT}")
file(STRINGS "${INPUT}" first LIMIT_COUNT 1)
string(REGEX REPLACE "^# expect: " "" expected "${first}")

execute_process(COMMAND "${ABRADE}" ${COMMAND} "${INPUT}" --out "${OUT}"
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 3)
  message(FATAL_ERROR "expected exit code 3, got ${code}:\n${messages}")
endif()
if(NOT messages MATCHES "abrade: numerical fault: ${expected}")
  message(FATAL_ERROR "the message does not match '${expected}':\n${messages}")
endif()
set(dir "${OUT}")
if(FOLDER)
  set(dir "${OUT}/${FOLDER}")
endif()
foreach(file fault.ckpt fault-particles.vtu fault-walls.vtu)
  if(NOT EXISTS "${dir}/${file}")
    message(FATAL_ERROR "no ${dir}/${file} after the fault:\n${messages}")
  endif()
  string(FIND "${messages}" "${dir}/${file}" named)
  if(named EQUAL -1)
    message(FATAL_ERROR "the message does not name ${dir}/${file}:\n${messages}")
  endif()
endforeach()
file(READ "${dir}/fault.ckpt" magic LIMIT 8 HEX)
if(NOT magic STREQUAL "414252414445434b") # "ABRADECK"
  message(FATAL_ERROR "${dir}/fault.ckpt is not a checkpoint (it begins with bytes ${magic})")
endif()
file(READ "${dir}/fault-particles.vtu" frame LIMIT 200)
if(NOT frame MATCHES "<VTKFile")
  message(FATAL_ERROR "${dir}/fault-particles.vtu is not a VTK file")
endif()

if(RESUME)
  string(REGEX MATCH "step ([0-9]+) \\(t =" found "${messages}")
  math(EXPR next "${CMAKE_MATCH_1} + 1")
  set(again "${OUT}/resumed")
  file(MAKE_DIRECTORY "${again}/sample")
  file(COPY_FILE "${dir}/fault.ckpt" "${again}/sample/sample.ckpt")
  execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${again}" --resume
                  RESULT_VARIABLE code ERROR_VARIABLE resumed TIMEOUT 300)
  if(NOT code EQUAL 3 OR NOT resumed MATCHES "\\[sample\\] resumed from")
    message(FATAL_ERROR "fault.ckpt was not resumed (${code}):\n${resumed}")
  endif()
  if(NOT resumed MATCHES "numerical fault: stage '[a-z0-9]+', step ${next} \\(t = ")
    message(FATAL_ERROR "the resumed run did not meet the fault in step ${next}:\n${resumed}")
  endif()
endif()
