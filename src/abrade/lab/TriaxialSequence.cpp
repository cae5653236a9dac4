#include "abrade/lab/TriaxialSequence.hpp"

#include "abrade/io/AtomicFile.hpp"
#include "abrade/io/CsvSeries.hpp"
#include "abrade/io/SimulationFrame.hpp"
#include "abrade/lab/IsotropicCompression.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "abrade/lab/ShearTest.hpp"
#include "abrade/lab/StageFault.hpp"

#include <fmt/format.h>

namespace abrade {

namespace {

int threadsOf(const RunConfig& run) {
    return runSettings(run).threads;
}

void writeFrame(Simulation& sim, const TriaxialCell& cell, const std::filesystem::path& folder) {
    std::filesystem::create_directories(folder);
    writeSimulationFrame(sim, folder / "particles.vtu", folder / "walls.vtu",
                         cellWallView(sim, cell));
}

} // namespace

WallView cellWallView(const Simulation& sim, const TriaxialCell& cell) {
    return WallView{Vec3(0, 0, 0.5 * cellHeight(sim, cell)), 2.4 * cell.radius};
}

std::filesystem::path sampleCheckpointPath(const std::filesystem::path& out) {
    return out / kSampleFolder / "sample.ckpt";
}

std::filesystem::path stageCheckpointPath(const std::filesystem::path& out,
                                          const IsotropicStageConfig& stage) {
    return out / (stage.name + ".ckpt");
}

void runIsotropicStages(const TriaxialExperimentConfig& config, const std::filesystem::path& out,
                        bool resume, const ServoSettings& servo, const ProgressSink& progress) {
    const int threads = threadsOf(config.run);
    PreparedSample sample;
    const std::filesystem::path sampleFile = sampleCheckpointPath(out);
    if (resume && std::filesystem::exists(sampleFile)) {
        sample = loadSampleCheckpoint(sampleFile, threads);
        progress(fmt::format("[sample] resumed from {}", sampleFile.string()));
    } else {
        sample = prepareSample(config, progress);
        std::filesystem::create_directories(sampleFile.parent_path());
        saveSampleCheckpoint(sampleFile, *sample.sim, sample.cell);
        writeGradingCsv(out / kSampleFolder / "grading.csv", sample.report.grading);
        writeFileAtomically(out / kSampleFolder / "sample.md",
                            formatSampleReport(sample.report, config.particles.grading.name));
        if (config.output.vtk) writeFrame(*sample.sim, sample.cell, out / kSampleFolder);
    }
    for (const IsotropicStageConfig& stage : config.stages) {
        const std::filesystem::path file = stageCheckpointPath(out, stage);
        if (resume && std::filesystem::exists(file)) {
            sample = loadSampleCheckpoint(file, threads);
            progress(fmt::format("[{}] resumed from {}", stage.name, file.string()));
            continue;
        }
        const IsotropicResult r =
            runStage(fmt::format("stage '{}'", stage.name), stage.name, sample, [&] {
                return compressIsotropically(*sample.sim, sample.cell, stage, servo, progress);
            });
        saveSampleCheckpoint(file, *sample.sim, sample.cell);
        progress(fmt::format("[{}] done in {:.4f} s ({} steps): membrane {:.5g} Pa (vertices "
                             "{:.4g} to {:.4g}, sd {:.3g}), platens {:.5g} / {:.5g} Pa",
                             stage.name, r.time, r.steps, r.membrane.mean, r.membrane.least,
                             r.membrane.largest, r.membrane.deviation, r.bottomStress,
                             r.topStress));
        if (config.output.vtk) writeFrame(*sample.sim, sample.cell, out / stage.name);
    }
}

void runShearTestFromCheckpoint(const TriaxialExperimentConfig& config, std::size_t index,
                                const std::filesystem::path& out, const ServoSettings& servo,
                                const ProgressSink& progress) {
    const ShearTestConfig& test = config.tests.at(index);
    const IsotropicStageConfig& stage = config.stages.at(test.fromStage);
    PreparedSample sample =
        loadSampleCheckpoint(stageCheckpointPath(out, stage), threadsOf(config.run));
    const std::filesystem::path folder = out / test.name;
    std::filesystem::create_directories(folder);
    CsvSeries series(folder / "series.csv", shearColumns());
    runStage(fmt::format("test '{}'", test.name), test.name, sample, [&] {
        runShearTest(
            *sample.sim, sample.cell, test, stage.pressure, servo,
            [&](const ShearMeasurement& m) { series.addRow(shearRow(m)); }, progress);
    });
    series.finish();
    if (config.output.vtk) writeFrame(*sample.sim, sample.cell, folder);
}

} // namespace abrade
