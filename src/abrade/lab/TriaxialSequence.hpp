#pragma once
/// The paper's sequence on disk: one sample, compressed through the isotropic stages in order
/// with a checkpoint after each, and shear tests that each start from a stage's checkpoint
/// (so they can run as separate processes). Layout of OUT in docs/triaxial-cell.md.

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/io/SimulationFrame.hpp"
#include "abrade/lab/CellServo.hpp"
#include "abrade/lab/SamplePreparation.hpp"

#include <filesystem>

namespace abrade {

/// How the walls of a frame of the cell are drawn: the platens as squares of 2.4 cell radii
/// centred on the sample's axis at mid-height.
WallView cellWallView(const Simulation& sim, const TriaxialCell& cell);

/// OUT/sample/sample.ckpt.
std::filesystem::path sampleCheckpointPath(const std::filesystem::path& out);
/// OUT/<stage>.ckpt.
std::filesystem::path stageCheckpointPath(const std::filesystem::path& out,
                                          const IsotropicStageConfig& stage);

/// Makes the sample and runs the isotropic stages in order, writing each checkpoint. With
/// `resume`, a checkpoint already on disk is loaded instead of being made again (the run is
/// deterministic, so the result is the same bit for bit). A NumericalFault becomes a
/// StageFault naming the phase or the stage (lab/StageFault.hpp).
void runIsotropicStages(const TriaxialExperimentConfig& config, const std::filesystem::path& out,
                        bool resume, const ServoSettings& servo, const ProgressSink& progress);

/// Runs shear test `index` of `config` from its stage's checkpoint, writing
/// OUT/<test>/series.csv (as series.csv.partial until complete) and, if output.vtk, a VTK
/// frame of the end state. A NumericalFault becomes a StageFault naming the test.
void runShearTestFromCheckpoint(const TriaxialExperimentConfig& config, std::size_t index,
                                const std::filesystem::path& out, const ServoSettings& servo,
                                const ProgressSink& progress);

} // namespace abrade
