# The unit tests under AddressSanitizer and UndefinedBehaviorSanitizer, built with clang in
# the fuzz build beside the fuzz targets (scripts/sanitize.sh; CI runs them while the fuzzers
# run, docs/reliability.md): every unit test but the five files that run the lab's stages
# (sample preparation, isotropic compression, shear, wear in shear, stage faults), which take
# minutes under the sanitizers. The parsers' objects are the fuzz targets' own
# (abrade_parsers, ASan + UBSan already); the engine sources are compiled here with the same
# sanitizers and the fuzzer's coverage (for FuzzCheckpoint). Every test is labelled
# `sanitize`. scripts/sanitize.sh sets ASAN_OPTIONS, UBSAN_OPTIONS and OMP_WAIT_POLICY.
find_package(GTest REQUIRED)
find_package(OpenMP REQUIRED)
include(GoogleTest)

set(ABRADE_SRC ${PROJECT_SOURCE_DIR}/src/abrade)
add_library(abrade_sanitized_engine STATIC
  ${ABRADE_SRC}/contact/BodyGrid.cpp
  ${ABRADE_SRC}/contact/ClosestPointOnTriangle.cpp
  ${ABRADE_SRC}/contact/ContactSet.cpp
  ${ABRADE_SRC}/contact/ForcePartitions.cpp
  ${ABRADE_SRC}/contact/MeshContactList.cpp
  ${ABRADE_SRC}/contact/SphereMeshContacts.cpp
  ${ABRADE_SRC}/contact/TriangleGrid.cpp
  ${ABRADE_SRC}/core/Error.cpp
  ${ABRADE_SRC}/io/Base64.cpp
  ${ABRADE_SRC}/io/CheckpointFormat.cpp
  ${ABRADE_SRC}/io/CheckpointReader.cpp
  ${ABRADE_SRC}/io/CheckpointWriter.cpp
  ${ABRADE_SRC}/io/CsvSeries.cpp
  ${ABRADE_SRC}/io/FaultFiles.cpp
  ${ABRADE_SRC}/io/PvdSeries.cpp
  ${ABRADE_SRC}/io/SimulationFrame.cpp
  ${ABRADE_SRC}/io/SimulationOutput.cpp
  ${ABRADE_SRC}/io/StlWriter.cpp
  ${ABRADE_SRC}/io/VtkWriter.cpp
  ${ABRADE_SRC}/io/XmlEscape.cpp
  ${ABRADE_SRC}/lab/DepositionPacking.cpp
  ${ABRADE_SRC}/lab/TriaxialCell.cpp
  ${ABRADE_SRC}/law/Material.cpp
  ${ABRADE_SRC}/shape/BallastShapeGenerator.cpp
  ${ABRADE_SRC}/shape/ClumpFitter.cpp
  ${ABRADE_SRC}/shape/ClumpTemplate.cpp
  ${ABRADE_SRC}/shape/ConvexPolytope.cpp
  ${ABRADE_SRC}/shape/CylinderMesh.cpp
  ${ABRADE_SRC}/shape/MeshRefinement.cpp
  ${ABRADE_SRC}/shape/OrientationSearch.cpp
  ${ABRADE_SRC}/shape/ParticleShape.cpp
  ${ABRADE_SRC}/sim/BuildStage.cpp
  ${ABRADE_SRC}/sim/ContactStage.cpp
  ${ABRADE_SRC}/sim/MeshWallStage.cpp
  ${ABRADE_SRC}/sim/MotionStage.cpp
  ${ABRADE_SRC}/sim/PartialRebuild.cpp
  ${ABRADE_SRC}/sim/Simulation.cpp
  ${ABRADE_SRC}/sim/SimulationCheckpoint.cpp
  ${ABRADE_SRC}/sim/StateCheck.cpp
  ${ABRADE_SRC}/sim/WearStage.cpp
  ${ABRADE_SRC}/wear/ClumpWear.cpp
  ${ABRADE_SRC}/wear/ExposedShell.cpp
  ${ABRADE_SRC}/wear/RemovedRegion.cpp
  ${ABRADE_SRC}/wear/SphereRecession.cpp)
target_include_directories(abrade_sanitized_engine PUBLIC ${ABRADE_SRC}/..)
target_link_libraries(abrade_sanitized_engine PUBLIC Eigen3::Eigen fmt::fmt ZLIB::ZLIB
                                                     OpenMP::OpenMP_CXX)
target_compile_options(abrade_sanitized_engine PUBLIC ${ABRADE_SANITIZERS})
# Coverage for the checkpoint fuzz target (fuzz/FuzzCheckpoint.cpp), which restores through it.
target_compile_options(abrade_sanitized_engine PRIVATE -fsanitize=fuzzer-no-link)
# At -O1 with the sanitizers clang cannot honour the contact loop's `omp simd`, and says so.
target_compile_options(abrade_sanitized_engine PRIVATE -Wno-pass-failed)
target_link_options(abrade_sanitized_engine PUBLIC ${ABRADE_SANITIZERS})
target_precompile_headers(abrade_sanitized_engine PRIVATE <Eigen/Core> <Eigen/Geometry>
                                                          <fmt/format.h> <algorithm> <vector>)
# In batches, as the release library (CMakeLists.txt).
set_target_properties(abrade_sanitized_engine PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)

set(ABRADE_UNIT ${PROJECT_SOURCE_DIR}/tests/unit)
add_executable(abrade_sanitized_tests
  ${ABRADE_UNIT}/config/ExperimentFilesTest.cpp
  ${ABRADE_UNIT}/config/ExperimentLoaderTest.cpp
  ${ABRADE_UNIT}/config/TomlCharactersTest.cpp
  ${ABRADE_UNIT}/config/TriaxialExperimentLoaderTest.cpp
  ${ABRADE_UNIT}/contact/ClosestPointOnTriangleTest.cpp
  ${ABRADE_UNIT}/contact/ContactSetTest.cpp
  ${ABRADE_UNIT}/contact/MeshContactListTest.cpp
  ${ABRADE_UNIT}/contact/MeshFixtures.cpp
  ${ABRADE_UNIT}/contact/SphereMeshContactsFlatTest.cpp
  ${ABRADE_UNIT}/contact/SphereMeshContactsShapeTest.cpp
  ${ABRADE_UNIT}/contact/TriangleGridTest.cpp
  ${ABRADE_UNIT}/core/RowsToLanesTest.cpp
  ${ABRADE_UNIT}/core/SeededRandomTest.cpp
  ${ABRADE_UNIT}/core/SpatialOrderTest.cpp
  ${ABRADE_UNIT}/io/AtomicFileTest.cpp
  ${ABRADE_UNIT}/io/Base64Test.cpp
  ${ABRADE_UNIT}/io/BenchStateTest.cpp
  ${ABRADE_UNIT}/io/CheckpointFileTest.cpp
  ${ABRADE_UNIT}/io/CheckpointTestSupport.cpp
  ${ABRADE_UNIT}/io/ClumpTemplateFileTest.cpp
  ${ABRADE_UNIT}/io/CsvSeriesTest.cpp
  ${ABRADE_UNIT}/io/FaultFilesTest.cpp
  ${ABRADE_UNIT}/io/IoTestSupport.cpp
  ${ABRADE_UNIT}/io/LineReaderTest.cpp
  ${ABRADE_UNIT}/io/StlReaderTest.cpp
  ${ABRADE_UNIT}/io/StlWriterTest.cpp
  ${ABRADE_UNIT}/io/VtkWriterTest.cpp
  ${ABRADE_UNIT}/lab/DepositionPackingTest.cpp
  ${ABRADE_UNIT}/lab/GradingTest.cpp
  ${ABRADE_UNIT}/lab/TriaxialCellTest.cpp
  ${ABRADE_UNIT}/law/RayleighTimeStepTest.cpp
  ${ABRADE_UNIT}/shape/BallastShapeGeneratorTest.cpp
  ${ABRADE_UNIT}/shape/ClumpFitterTest.cpp
  ${ABRADE_UNIT}/shape/ClumpTemplateTest.cpp
  ${ABRADE_UNIT}/shape/ConvexPolytopeTest.cpp
  ${ABRADE_UNIT}/shape/CylinderMeshTest.cpp
  ${ABRADE_UNIT}/shape/MeshRefinementTest.cpp
  ${ABRADE_UNIT}/shape/MeshSolidTest.cpp
  ${ABRADE_UNIT}/shape/OrientationSearchTest.cpp
  ${ABRADE_UNIT}/shape/ParticleShapeTest.cpp
  ${ABRADE_UNIT}/shape/ShapeFixtures.cpp
  ${ABRADE_UNIT}/shape/SolidFixtures.cpp
  ${ABRADE_UNIT}/shape/TriangleMeshTest.cpp
  ${ABRADE_UNIT}/shape/UnionMassPropertiesTest.cpp
  ${ABRADE_UNIT}/sim/BodyMotionTest.cpp
  ${ABRADE_UNIT}/sim/BodyNumberingTest.cpp
  ${ABRADE_UNIT}/sim/MeshClearanceTest.cpp
  ${ABRADE_UNIT}/sim/MeshWallLoadsTest.cpp
  ${ABRADE_UNIT}/sim/MeshWallTest.cpp
  ${ABRADE_UNIT}/sim/ParallelLoopsTest.cpp
  ${ABRADE_UNIT}/sim/PairContactBlocksTest.cpp
  ${ABRADE_UNIT}/sim/PartialRebuildTest.cpp
  ${ABRADE_UNIT}/sim/PlaneContactBlocksTest.cpp
  ${ABRADE_UNIT}/sim/SimulationCheckpointTest.cpp
  ${ABRADE_UNIT}/sim/StateCheckTest.cpp
  ${ABRADE_UNIT}/sim/VerletSkinTest.cpp
  ${ABRADE_UNIT}/wear/ClumpWearTest.cpp
  ${ABRADE_UNIT}/wear/RemovedRegionTest.cpp
  ${ABRADE_UNIT}/wear/SphereRecessionTest.cpp)
# What a sanitized test binary needs beside its sources: the library, GoogleTest, the tests'
# include root and the folders the tests read and write (output under `output`).
function(abrade_sanitized_test_binary target library output)
  target_link_libraries(${target} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${target} PRIVATE ABRADE_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/${output}"
                                               ABRADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # In batches, as the release tests, the fixtures alone (tests/CMakeLists.txt).
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endfunction()
set_source_files_properties(${ABRADE_UNIT}/contact/MeshFixtures.cpp
                            ${ABRADE_UNIT}/io/CheckpointTestSupport.cpp
                            ${ABRADE_UNIT}/shape/SolidFixtures.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
abrade_sanitized_test_binary(abrade_sanitized_tests abrade_sanitized_engine test-output)
target_link_libraries(abrade_sanitized_tests PRIVATE abrade_parsers)
target_precompile_headers(abrade_sanitized_tests PRIVATE <gtest/gtest.h> <Eigen/Core>
                                                         <Eigen/Geometry> <fmt/format.h>)

enable_testing()
gtest_discover_tests(abrade_sanitized_tests TEST_PREFIX "sanitized." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS sanitize TIMEOUT 300)

# The six lab-stage files, which take minutes under the sanitizers: built and run by hand
# (`cmake --build --preset fuzz --target abrade_sanitized_lab_tests`, then `ctest --test-dir
# build/fuzz -L long-asan`), not by CI (docs/reliability.md, "Sanitizers").
add_library(abrade_sanitized_lab STATIC EXCLUDE_FROM_ALL
  ${ABRADE_SRC}/lab/CellServo.cpp
  ${ABRADE_SRC}/lab/IsotropicCompression.cpp
  ${ABRADE_SRC}/lab/SampleCheckpoint.cpp
  ${ABRADE_SRC}/lab/SamplePreparation.cpp
  ${ABRADE_SRC}/lab/ShearTest.cpp
  ${ABRADE_SRC}/lab/StageFault.cpp
  ${ABRADE_SRC}/lab/TriaxialSequence.cpp)
target_link_libraries(abrade_sanitized_lab PUBLIC abrade_sanitized_engine abrade_parsers)
target_compile_options(abrade_sanitized_lab PRIVATE -Wno-pass-failed)
add_executable(abrade_sanitized_lab_tests EXCLUDE_FROM_ALL
  ${ABRADE_UNIT}/lab/CellServoTest.cpp
  ${ABRADE_UNIT}/lab/IsotropicCompressionTest.cpp
  ${ABRADE_UNIT}/lab/SamplePreparationTest.cpp
  ${ABRADE_UNIT}/lab/ShearTestTest.cpp
  ${ABRADE_UNIT}/lab/StageFaultTest.cpp
  ${ABRADE_UNIT}/lab/TriaxialSequenceTest.cpp
  ${ABRADE_UNIT}/lab/WearInShearTest.cpp
  ${ABRADE_UNIT}/io/IoTestSupport.cpp)
abrade_sanitized_test_binary(abrade_sanitized_lab_tests abrade_sanitized_lab test-output-lab)
# One ctest entry for the whole binary: discovering its tests would need it built, and CI
# does not build it. The label must not contain "sanitize", which `ctest -L` would match.
add_test(NAME sanitized-lab-stages COMMAND abrade_sanitized_lab_tests)
set_tests_properties(sanitized-lab-stages PROPERTIES LABELS long-asan TIMEOUT 3600)
