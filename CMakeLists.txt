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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(ZLIB REQUIRED)

# Warnings everywhere; -ffp-contract=off keeps results independent of where the
# compiler chooses to fuse multiply-adds, so a change of flags does not change physics.
# No errno from math functions and no FP traps: neither is used, and both stop the
# compiler from vectorising the contact loop (docs/performance.md).
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno -fno-trapping-math)

# Vector instructions: x86-64-v3 (AVX2) when this machine runs it, else the default.
set(ABRADE_ARCH "x86-64-v3" CACHE STRING "-march level for the build (empty: compiler default)")
if(ABRADE_ARCH)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=${ABRADE_ARCH}")
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }"
                        ABRADE_HOST_RUNS_ARCH)
  unset(CMAKE_REQUIRED_FLAGS)
  if(ABRADE_HOST_RUNS_ARCH)
    add_compile_options(-march=${ABRADE_ARCH})
  else()
    message(STATUS "abrade: this machine cannot run -march=${ABRADE_ARCH}; using the default")
  endif()
endif()

file(GLOB_RECURSE ABRADE_SOURCES CONFIGURE_DEPENDS src/abrade/*.cpp)
add_library(abrade_lib ${ABRADE_SOURCES})
target_include_directories(abrade_lib PUBLIC src)
target_link_libraries(abrade_lib PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt
                                        OpenMP::OpenMP_CXX ZLIB::ZLIB)

add_executable(abrade apps/abrade/main.cpp)
file(GLOB ABRADE_APP_SOURCES CONFIGURE_DEPENDS apps/abrade/*.cpp)
target_sources(abrade PRIVATE ${ABRADE_APP_SOURCES})
target_link_libraries(abrade PRIVATE abrade_lib CLI11::CLI11)

if(ABRADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ABRADE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
