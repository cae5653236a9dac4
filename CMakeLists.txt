cmake_minimum_required(VERSION 3.25)
project(abrade VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ABRADE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ABRADE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ABRADE_FUZZ "Build only the libFuzzer targets of the input parsers (fuzz/; clang)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)

# Warnings everywhere; -ffp-contract=off keeps results independent of where the
# compiler chooses to fuse multiply-adds, so a change of flags does not change physics.
# No errno from math functions and no FP traps: neither is used, and both stop the
# compiler from vectorising the contact loop (docs/performance.md).
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno -fno-trapping-math)

# The fuzz build is the parsers and their fuzz targets, and a fast subset of the unit tests
# under the same sanitizers (tests/sanitized/), nothing else (docs/reliability.md).
if(ABRADE_FUZZ)
  add_subdirectory(fuzz)
  enable_testing()
  add_subdirectory(tests/sanitized)
  return()
endif()

find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)

# Vector instructions: the widest of x86-64-v4 (AVX-512) and x86-64-v3 (AVX2) that this
# machine runs, else the compiler default; ABRADE_ARCH forces a level (empty: default).
set(ABRADE_ARCH "auto" CACHE STRING "-march level: auto, x86-64-v4, x86-64-v3, or empty")
include(CheckCXXSourceRuns)
function(abrade_host_runs level features result)
  set(CMAKE_REQUIRED_FLAGS "-march=${level}")
  set(test "int main() { return (${features}) ? 0 : 1; }")
  check_cxx_source_runs("${test}" ${result})
endfunction()
if(ABRADE_ARCH STREQUAL "auto")
  abrade_host_runs(x86-64-v4 "__builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512vl\") && __builtin_cpu_supports(\"avx512bw\") && __builtin_cpu_supports(\"avx512dq\")" ABRADE_HOST_RUNS_V4)
  abrade_host_runs(x86-64-v3 "__builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\")" ABRADE_HOST_RUNS_V3)
  if(ABRADE_HOST_RUNS_V4)
    set(ABRADE_MARCH x86-64-v4)
  elseif(ABRADE_HOST_RUNS_V3)
    set(ABRADE_MARCH x86-64-v3)
  endif()
else()
  set(ABRADE_MARCH "${ABRADE_ARCH}")
endif()
if(ABRADE_MARCH)
  message(STATUS "abrade: building for -march=${ABRADE_MARCH}")
  add_compile_options(-march=${ABRADE_MARCH})
endif()

file(GLOB_RECURSE ABRADE_SOURCES CONFIGURE_DEPENDS src/abrade/*.cpp)
# The stages of a step first, so that they make one unity batch (below) whatever files are
# added: a new source that moved MotionStage.cpp into the next batch made B1 20% slower and
# B1d 1000 4% (docs/performance.md, "A numbering that follows space").
set(ABRADE_STEP_STAGES BuildStage ContactStage MeshWallStage MotionStage)
list(TRANSFORM ABRADE_STEP_STAGES PREPEND ${PROJECT_SOURCE_DIR}/src/abrade/sim/)
list(TRANSFORM ABRADE_STEP_STAGES APPEND .cpp)
list(REMOVE_ITEM ABRADE_SOURCES ${ABRADE_STEP_STAGES})
list(PREPEND ABRADE_SOURCES ${ABRADE_STEP_STAGES})
add_library(abrade_lib ${ABRADE_SOURCES})
target_include_directories(abrade_lib PUBLIC src)
target_link_libraries(abrade_lib PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt
                                        OpenMP::OpenMP_CXX ZLIB::ZLIB)

add_executable(abrade apps/abrade/main.cpp)
file(GLOB ABRADE_APP_SOURCES CONFIGURE_DEPENDS apps/abrade/*.cpp)
target_sources(abrade PRIVATE ${ABRADE_APP_SOURCES})
target_link_libraries(abrade PRIVATE abrade_lib CLI11::CLI11)
# The library and the program compile in batches of 8 sources (unity builds): most of a
# source's compile time is parsing Eigen, fmt and toml++, so 9 batches build in 54 s where
# 72 files took 150 s (docs/performance.md, "Build time"). With -ffp-contract=off the inlining
# this allows cannot change a result (the 0.3% wear shear test's series.csv is identical).
# A batch is one translation unit: names in the sources' anonymous namespaces must differ.
set_target_properties(abrade_lib abrade PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# `abrade plot` runs tools/abrade_plot.py from here unless ABRADE_TOOLS_DIR is set at run time.
target_compile_definitions(abrade PRIVATE ABRADE_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tools")

if(ABRADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ABRADE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
