find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE ABRADE_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp verification/*.cpp)
add_executable(abrade_tests ${ABRADE_TEST_SOURCES})
target_link_libraries(abrade_tests PRIVATE abrade_lib GTest::gtest GTest::gtest_main)
# In batches of 8 sources, as the library (CMakeLists.txt): most of a test file's compile time
# is parsing GoogleTest, Eigen and fmt. Each file's helpers and tests live in a namespace
# named after the file (abrade::<file_name>), not an anonymous one, since a batch is one
# translation unit; a file-scope `using namespace` would reach the next files of its batch.
set_target_properties(abrade_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# The fixtures, whose file-local helpers serve functions of abrade::test, compile alone.
set_source_files_properties(unit/contact/MeshFixtures.cpp unit/io/CheckpointTestSupport.cpp
                            unit/shape/SolidFixtures.cpp verification/TestScenes.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(abrade_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Tests that write files (CSV curves for docs/) put them under the build tree.
target_compile_definitions(abrade_tests PRIVATE
    ABRADE_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
    ABRADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Passive waiting: a spinning OpenMP thread on a busy 2-core machine slows the 2-thread
# determinism tests tenfold; results do not depend on it.
gtest_discover_tests(abrade_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# Command-line tests: each runs the real program on a file under tests/cli/.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake)
endif()
