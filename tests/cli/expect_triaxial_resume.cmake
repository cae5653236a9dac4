# Runs the tiny triaxial sequence with --jobs 2, then removes the last stage's checkpoint and
# one test's series, resumes, and checks that the series come back bit for bit.
#
#   cmake -DABRADE=<program> -DINPUT=<file.toml> -DOUT=<dir> -P expect_triaxial_resume.cmake

file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --jobs 2
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "first run failed (${code}):\n${messages}")
endif()
foreach(test shear5 shear10)
  if(NOT EXISTS "${OUT}/${test}/series.csv")
    message(FATAL_ERROR "no ${OUT}/${test}/series.csv after the run")
  endif()
  file(READ "${OUT}/${test}/series.csv" first_${test})
endforeach()

file(REMOVE "${OUT}/iso10.ckpt" "${OUT}/shear10/series.csv")
execute_process(COMMAND "${ABRADE}" run "${INPUT}" --out "${OUT}" --resume
                RESULT_VARIABLE code ERROR_VARIABLE messages TIMEOUT 300)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "resumed run failed (${code}):\n${messages}")
endif()
if(NOT messages MATCHES "iso5\\] resumed from")
  message(FATAL_ERROR "the resumed run did not reuse iso5.ckpt:\n${messages}")
endif()
foreach(test shear5 shear10)
  file(READ "${OUT}/${test}/series.csv" second)
  if(NOT second STREQUAL first_${test})
    message(FATAL_ERROR "${test}/series.csv differs after the resume")
  endif()
endforeach()
