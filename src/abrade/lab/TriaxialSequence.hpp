#pragma once
/// The paper's sequence on disk: one sample; for each Archard coefficient of the experiment a
/// series that compresses that sample through the isotropic stages in order, with a
/// checkpoint after each, and shear tests that each start from a stage's checkpoint (so they
/// can run as separate processes). Layout of OUT in docs/triaxial-cell.md.

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/io/SimulationFrame.hpp"
#include "abrade/lab/CellServo.hpp"
#include "abrade/lab/SamplePreparation.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace abrade {

/// One series: the stages and tests of the experiment run with one wear coefficient.
struct SeriesLayout {
    /// "k0", "k1e-08", ...: the coefficient in the shortest form.
    std::string name;
    /// Archard coefficient k, m²/N.
    Real coefficient = 0;
    /// Where its checkpoints and test folders go: OUT itself when the experiment has one
    /// series, else OUT/<name>.
    std::filesystem::path folder;
    /// The same relative to OUT: empty, or <name>.
    std::filesystem::path subfolder;
};

/// The series of `config` (one per wear coefficient, in file order) under `out`.
std::vector<SeriesLayout> seriesLayouts(const TriaxialExperimentConfig& config,
                                        const std::filesystem::path& out);

/// How the walls of a frame of the cell are drawn: the platens as squares of 2.4 cell radii
/// centred on the sample's axis at mid-height.
WallView cellWallView(const Simulation& sim, const TriaxialCell& cell);

/// OUT/sample/sample.ckpt.
std::filesystem::path sampleCheckpointPath(const std::filesystem::path& out);
/// OUT/sample/preparation.ckpt: the checkpoint of a sample being made.
std::filesystem::path preparationCheckpointPath(const std::filesystem::path& out);
/// SERIES/<stage>.ckpt.
std::filesystem::path stageCheckpointPath(const SeriesLayout& series,
                                          const IsotropicStageConfig& stage);
/// SERIES/<stage>.running.ckpt: the checkpoint of a running isotropic stage.
std::filesystem::path runningStageCheckpointPath(const SeriesLayout& series,
                                                 const IsotropicStageConfig& stage);
/// SERIES/<test>/series.csv: the complete series of a test.
std::filesystem::path testSeriesPath(const SeriesLayout& series, const ShearTestConfig& test);

/// Makes the sample (OUT/sample/: checkpoint, report, grading, VTK), writing
/// preparation.ckpt every output.checkpointInterval steps meanwhile. With `resume`, a sample
/// checkpoint already on disk is kept instead, and a preparation checkpoint is continued.
void prepareSampleOnDisk(const TriaxialExperimentConfig& config, const std::filesystem::path& out,
                         bool resume, const ProgressSink& progress);

/// Runs the isotropic stages of series `series` in order from the sample checkpoint, with
/// that series' wear, writing each stage's checkpoint, and meanwhile its running checkpoint
/// every output.checkpointInterval steps (removed once the stage is done). With `resume`, a
/// stage checkpoint already on disk is loaded instead of being made again, and a stage
/// stopped midway continues from its running checkpoint (the run is deterministic, so the
/// result is the same bit for bit; InputError for a running checkpoint of another stage). A
/// NumericalFault becomes a StageFault naming the stage (lab/StageFault.hpp).
void runIsotropicStages(const TriaxialExperimentConfig& config, const SeriesLayout& series,
                        const std::filesystem::path& out, bool resume, const ServoSettings& servo,
                        const ProgressSink& progress);

/// SERIES/<test>/test.ckpt: the checkpoint of a running test.
std::filesystem::path testCheckpointPath(const SeriesLayout& series, const ShearTestConfig& test);

/// Runs shear test `index` of `config` in `series` from its stage's checkpoint — or, with
/// `resume`, from the test's own checkpoint when there is one — writing
/// SERIES/<test>/series.csv (as series.csv.partial until complete), a checkpoint every
/// output.checkpointInterval steps (removed once the test is complete), a VTK frame of the
/// end state if output.vtk, frames during the test every output.vtkInterval, and
/// SERIES/<test>/particles.csv (per-particle wear: docs/wear.md). A NumericalFault becomes a
/// StageFault naming the test.
void runShearTestFromCheckpoint(const TriaxialExperimentConfig& config, const SeriesLayout& series,
                                std::size_t index, bool resume, const ServoSettings& servo,
                                const ProgressSink& progress);

/// Writes OUT/run.json (atomically): the experiment file and, per series, its coefficient and
/// tests with their confining pressures and series.csv paths relative to OUT — what
/// `abrade plot` reads (docs/plots-and-report.md).
void writeRunManifest(const TriaxialExperimentConfig& config, const std::filesystem::path& out,
                      const std::string& experiment);

} // namespace abrade
