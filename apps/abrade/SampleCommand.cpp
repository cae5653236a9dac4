/// `abrade sample EXPERIMENT.toml [--out DIR] [--threads N]`: makes the graded sample of a
/// triaxial experiment and writes it to OUT/sample/: sample.ckpt (the checkpoint the triaxial
/// stages start from), sample.md (the report), grading.csv
/// (achieved curve and envelope), and a VTK frame of particles and cell walls. The file and
/// the template are read and checked before anything is written. A numerical fault writes
/// OUT/sample/fault.ckpt and a VTK frame of the state instead (exit code 3).

#include "Commands.hpp"
#include "OptionChecks.hpp"

#include "abrade/config/TriaxialExperimentLoader.hpp"
#include "abrade/io/AtomicFile.hpp"
#include "abrade/io/SimulationFrame.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "abrade/lab/SamplePreparation.hpp"
#include "abrade/lab/StageFault.hpp"
#include "abrade/lab/StateSettings.hpp"
#include "abrade/lab/TriaxialSequence.hpp"

#include <fmt/core.h>

#include <filesystem>

namespace abrade::app {

namespace {

struct SampleOptions {
    std::string experiment;
    std::string outDir; ///< overrides output.directory when given
    int threads = 0;    ///< overrides run.threads when > 0
    bool resume = false; ///< continue from OUT/sample/preparation.ckpt
};

void makeSample(const SampleOptions& o) {
    TriaxialExperimentConfig config = loadTriaxialExperiment(o.experiment);
    if (o.threads > 0) config.run.threads = o.threads;
    const std::filesystem::path base =
        o.outDir.empty() ? config.output.directory : std::filesystem::path(o.outDir);
    const std::filesystem::path out = base / kSampleFolder;
    PreparedSample sample;
    try {
        sample = prepareSample(
            config, [](const std::string& line) { fmt::print(stderr, "{}\n", line); },
            PreparationCheckpoint{preparationCheckpointPath(base),
                                  config.output.checkpointInterval, o.resume});
    } catch (const StageFault& fault) {
        throwWithStageFaultFiles(fault, base);
    }

    std::filesystem::create_directories(out);
    saveSampleCheckpoint(out / "sample.ckpt", *sample.sim, sample.cell, nullptr, nullptr, nullptr,
                         sampleSettings(config));
    writeGradingCsv(out / "grading.csv", sample.report.grading);
    writeSimulationFrame(*sample.sim, out / "particles.vtu", out / "walls.vtu",
                         cellWallView(*sample.sim, sample.cell));
    const std::string report = formatSampleReport(sample.report, config.particles.grading.name);
    writeFileAtomically(out / "sample.md", report);
    fmt::print("{}\n[sample] written to {}\n", report, out.string());
}

} // namespace

void registerSampleCommand(CLI::App& app) {
    auto options = std::make_shared<SampleOptions>();
    CLI::App* cmd = app.add_subcommand("sample", "Make the graded sample of a triaxial experiment");
    cmd->add_option("experiment", options->experiment, "triaxial experiment file (TOML)")
        ->required();
    cmd->add_option("--out", options->outDir, "output folder (default: output.directory)");
    cmd->add_flag("--resume", options->resume,
                  "continue an interrupted preparation from OUT/sample/preparation.ckpt");
    cmd->add_option("--threads", options->threads, "OpenMP threads (default: run.threads)")
        ->check(kPositive);
    cmd->callback([options] { makeSample(*options); });
}

} // namespace abrade::app
