# libFuzzer targets of the input parsers (preset `fuzz`, run by scripts/fuzz.sh). Only the
# library sources the parsers need are compiled, with coverage instrumentation and ASan +
# UBSan: about 80 s of CPU, not the twelve minutes of the sanitize preset on 2 cores.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ABRADE_FUZZ needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

set(ABRADE_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)

add_library(abrade_parsers STATIC
  ${PROJECT_SOURCE_DIR}/src/abrade/config/ExperimentFile.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/config/ExperimentLoader.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/config/MaterialSection.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/config/TriaxialExperimentLoader.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/core/SeededRandom.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/config/TomlCharacters.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/config/TomlReader.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/AtomicFile.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/BenchState.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/ClumpTemplateFile.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/FdOutputBuffer.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/GzFile.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/LineReader.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/StlReader.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/io/TextFields.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/lab/Grading.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/shape/MeshSolid.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/shape/Sphere.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/shape/TriangleMesh.cpp
  ${PROJECT_SOURCE_DIR}/src/abrade/shape/UnionMassProperties.cpp)
target_include_directories(abrade_parsers PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Debian's toml++ target links its parser as a shared library, built without coverage or
# sanitizers, where libFuzzer would see nothing; the same version's sources, compiled here
# (TomlImplementation.cpp), put the TOML parser under instrumentation too.
get_target_property(ABRADE_TOML_INCLUDE tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_sources(abrade_parsers PRIVATE TomlImplementation.cpp)
target_include_directories(abrade_parsers SYSTEM PUBLIC ${ABRADE_TOML_INCLUDE})
target_compile_definitions(abrade_parsers PUBLIC TOML_HEADER_ONLY=0)
target_compile_options(abrade_parsers PUBLIC -include ${CMAKE_CURRENT_SOURCE_DIR}/TomlAssert.hpp)
target_link_libraries(abrade_parsers PUBLIC Eigen3::Eigen fmt::fmt ZLIB::ZLIB)
target_compile_options(abrade_parsers PUBLIC ${ABRADE_SANITIZERS} -fsanitize=fuzzer-no-link)
target_link_options(abrade_parsers PUBLIC ${ABRADE_SANITIZERS})

# Parsed once for all files: these headers are about half of the build's time.
target_precompile_headers(abrade_parsers PRIVATE <Eigen/Core> <fmt/format.h> <algorithm> <string>
                                                 <string_view> <vector>)

foreach(target Experiment Stl ClumpTemplate BenchState)
  add_executable(Fuzz${target} Fuzz${target}.cpp)
  target_link_libraries(Fuzz${target} PRIVATE abrade_parsers)
  target_precompile_headers(Fuzz${target} REUSE_FROM abrade_parsers)
  target_link_options(Fuzz${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# The checkpoint reader and the engine's restore: the sanitized engine of tests/sanitized/,
# which this build compiles anyway, with the fuzzer's coverage there too.
add_executable(FuzzCheckpoint FuzzCheckpoint.cpp)
target_link_libraries(FuzzCheckpoint PRIVATE abrade_sanitized_engine abrade_parsers)
target_link_options(FuzzCheckpoint PRIVATE -fsanitize=fuzzer)
