#include "abrade/lab/TriaxialSequence.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/AtomicFile.hpp"
#include "abrade/io/CsvSeries.hpp"
#include "abrade/io/SimulationFrame.hpp"
#include "abrade/lab/IsotropicCompression.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "abrade/lab/ShearTest.hpp"
#include "abrade/lab/StageFault.hpp"
#include "abrade/lab/StateSettings.hpp"
#include "abrade/lab/WearSetup.hpp"

#include <fmt/format.h>

namespace abrade {

namespace {

int threadsOf(const RunConfig& run) {
    return runSettings(run).threads;
}

/// Sets the Verlet skin of the isotropic stages and the tests (CellConfig::skin) at the start
/// of one: the sample's was chosen for its deposition. The safety factor of the time step is
/// the file's, not the one the sample or the stage before was made with.
void useStageSettings(Simulation& sim, const TriaxialExperimentConfig& config) {
    sim.setSkin(config.cell.skin.value_or(kStageSkinOfMedianRadius * sim.medianSphereRadius()));
    sim.setSafetyFactor(config.run.safetyFactor);
}

/// Writes particles.vtu and walls.vtu of a frame into `folder` (with `prefix` before the
/// names when given).
void writeFrame(Simulation& sim, const TriaxialCell& cell, const std::filesystem::path& folder,
                const std::string& prefix = {}, std::span<const Real> wornVolume = {}) {
    std::filesystem::create_directories(folder);
    writeSimulationFrame(sim, folder / (prefix + "particles.vtu"), folder / (prefix + "walls.vtu"),
                         cellWallView(sim, cell), wornVolume);
}

/// SERIES/<test>/particles.csv: initial and current volume and the recession events of
/// every particle (the wear map of docs/wear.md).
void writeParticleWear(const Simulation& sim, const ClumpWear& wear,
                       const std::filesystem::path& path) {
    CsvSeries file(path, {"body", "initial_volume", "volume", "volume_lost_pct", "events"});
    const BodyStore& b = sim.bodies();
    for (std::size_t i = 0; i < b.size(); ++i) {
        const Real density = sim.bodyDensity(BodyId(i));
        const Real initial = wear.initialMass(BodyId(i)) / density, now = b.mass[i] / density;
        file.addRow(std::vector<double>{double(i), initial, now, 100 * (initial - now) / initial,
                                        double(wear.events(BodyId(i)))});
    }
    file.finish();
}

/// Progress lines that say which series they come from (series run side by side).
ProgressSink seriesProgress(const SeriesLayout& series, const ProgressSink& progress) {
    return [name = series.name, progress](const std::string& line) {
        progress(fmt::format("[{}] {}", name, line));
    };
}

std::string jsonString(const std::string& text) {
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') quoted += '\\';
        if (static_cast<unsigned char>(c) < 0x20)
            quoted += fmt::format("\\u{:04x}", int(c));
        else
            quoted += c;
    }
    return quoted + '"';
}

} // namespace

WallView cellWallView(const Simulation& sim, const TriaxialCell& cell) {
    return WallView{Vec3(0, 0, 0.5 * cellHeight(sim, cell)), 2.4 * cell.radius};
}

std::vector<SeriesLayout> seriesLayouts(const TriaxialExperimentConfig& config,
                                        const std::filesystem::path& out) {
    std::vector<SeriesLayout> layouts;
    const bool single = config.wear.coefficients.size() == 1;
    for (Real k : config.wear.coefficients) {
        const std::string name = fmt::format("k{:g}", k);
        const std::filesystem::path subfolder = single ? "" : name;
        layouts.push_back(SeriesLayout{name, k, out / subfolder, subfolder});
    }
    return layouts;
}

std::filesystem::path sampleCheckpointPath(const std::filesystem::path& out) {
    return out / kSampleFolder / "sample.ckpt";
}

std::filesystem::path preparationCheckpointPath(const std::filesystem::path& out) {
    return out / kSampleFolder / "preparation.ckpt";
}

std::filesystem::path stageCheckpointPath(const SeriesLayout& series,
                                          const IsotropicStageConfig& stage) {
    return series.folder / (stage.name + ".ckpt");
}

std::filesystem::path runningStageCheckpointPath(const SeriesLayout& series,
                                                 const IsotropicStageConfig& stage) {
    return series.folder / (stage.name + ".running.ckpt");
}

std::filesystem::path testSeriesPath(const SeriesLayout& series, const ShearTestConfig& test) {
    return series.folder / test.name / "series.csv";
}

std::filesystem::path testCheckpointPath(const SeriesLayout& series, const ShearTestConfig& test) {
    return series.folder / test.name / "test.ckpt";
}

void prepareSampleOnDisk(const TriaxialExperimentConfig& config, const std::filesystem::path& out,
                         bool resume, const ProgressSink& progress) {
    const std::filesystem::path sampleFile = sampleCheckpointPath(out);
    const std::string settings = sampleSettings(config);
    if (resume && std::filesystem::exists(sampleFile)) {
        checkStateSettings(sampleFile, recordedSettings(sampleFile), settings);
        progress(fmt::format("[sample] resumed from {}", sampleFile.string()));
        return;
    }
    PreparedSample sample = prepareSample(
        config, progress,
        PreparationCheckpoint{preparationCheckpointPath(out), config.output.checkpointInterval,
                              resume});
    std::filesystem::create_directories(sampleFile.parent_path());
    saveSampleCheckpoint(sampleFile, *sample.sim, sample.cell, nullptr, nullptr, nullptr, settings);
    writeGradingCsv(out / kSampleFolder / "grading.csv", sample.report.grading);
    writeFileAtomically(out / kSampleFolder / "sample.md",
                        formatSampleReport(sample.report, config.particles.grading.name));
    if (config.output.vtk) writeFrame(*sample.sim, sample.cell, out / kSampleFolder);
}

namespace {

/// The number of stages of `series` already done: those up to the last one whose checkpoint
/// is on disk (the stages before it are not needed).
std::size_t stagesOnDisk(const TriaxialExperimentConfig& config, const SeriesLayout& series,
                         const ProgressSink& progress) {
    for (std::size_t i = config.stages.size(); i-- > 0;) {
        const std::filesystem::path file = stageCheckpointPath(series, config.stages[i]);
        if (!std::filesystem::exists(file)) continue;
        progress(fmt::format("[{}/{}] resumed from {}", series.name, config.stages[i].name,
                             file.string()));
        // Left by a run stopped between the stage's last two writes.
        std::filesystem::remove(runningStageCheckpointPath(series, config.stages[i]));
        return i + 1;
    }
    return 0;
}

} // namespace

void runIsotropicStages(const TriaxialExperimentConfig& config, const SeriesLayout& series,
                        const std::filesystem::path& out, bool resume, const ServoSettings& servo,
                        const ProgressSink& progress) {
    std::filesystem::create_directories(series.folder);
    const std::size_t first = resume ? stagesOnDisk(config, series, progress) : 0;
    if (first == config.stages.size()) {
        // Nothing to load: the last stage's record, which holds the stages before it too (the
        // tests take up their checkpoints), is checked here.
        if (first > 0) {
            const std::filesystem::path last = stageCheckpointPath(series, config.stages.back());
            checkStateSettings(last, recordedSettings(last),
                               stageSettings(config, series.coefficient, first - 1));
        }
        return;
    }
    // The next stage continues from its own checkpoint when a run stopped inside it.
    const IsotropicStageConfig& next = config.stages[first];
    const std::filesystem::path midway = runningStageCheckpointPath(series, next);
    const bool continued = resume && std::filesystem::exists(midway);
    const std::filesystem::path from = continued ? midway
                                       : first > 0
                                           ? stageCheckpointPath(series, config.stages[first - 1])
                                           : sampleCheckpointPath(out);
    WornSample state =
        loadWornSample(from, threadsOf(config.run), wearSettings(config.wear, series.coefficient));
    if (continued && (!state.stage || state.stage->stage != next.name))
        throw InputError(fmt::format("{}: not a checkpoint of stage '{}' (it holds no state of "
                                     "that stage); remove it to make the stage again",
                                     midway.string(), next.name));
    // Checked where it is taken up, whoever calls: also a series run alone (`--job`), whose
    // sample the parent process did not check.
    checkStateSettings(from, state.settings,
                       continued ? stageSettings(config, series.coefficient, first, PhaseEnd::Open)
                       : first > 0 ? stageSettings(config, series.coefficient, first - 1)
                                   : sampleSettings(config));
    if (continued) {
        progress(fmt::format("[{}/{}] continued from {} (step {}, {:.4f} s into the stage)",
                             series.name, next.name, midway.string(), state.sample.sim->stepCount(),
                             state.sample.sim->time() - state.stage->startTime));
    }
    const ProgressSink inSeries = seriesProgress(series, progress);
    for (std::size_t i = first; i < config.stages.size(); ++i) {
        const IsotropicStageConfig& stage = config.stages[i];
        Simulation& sim = *state.sample.sim;
        const std::filesystem::path folder = series.folder / stage.name;
        const std::filesystem::path running = runningStageCheckpointPath(series, stage);
        const std::string runningSettings =
            stageSettings(config, series.coefficient, i, PhaseEnd::Open);
        const IsotropicCheckpoints checkpoints{
            [&](const IsotropicStageState& now) {
                saveSampleCheckpoint(running, sim, state.sample.cell, state.wear.get(), nullptr,
                                     &now, runningSettings);
            },
            config.output.checkpointInterval};
        const bool goesOn = i == first && continued;
        const IsotropicStageState start = goesOn ? *state.stage : IsotropicStageState{};
        if (!goesOn) useStageSettings(sim, config);
        const IsotropicResult r =
            runStage(fmt::format("stage '{}'", stage.name),
                     (series.subfolder / stage.name).string(), state.sample, [&] {
                         return compressIsotropically(sim, state.sample.cell, stage, servo,
                                                      *state.wear, inSeries, start, checkpoints);
                     });
        saveSampleCheckpoint(stageCheckpointPath(series, stage), sim, state.sample.cell,
                             state.wear.get(), nullptr, nullptr,
                             stageSettings(config, series.coefficient, i));
        std::filesystem::remove(running);
        progress(fmt::format("[{}/{}] done in {:.4f} s ({} steps): membrane {:.5g} Pa (vertices "
                             "{:.4g} to {:.4g}, sd {:.3g}), platens {:.5g} / {:.5g} Pa, mass "
                             "lost {:.4g}%",
                             series.name, stage.name, r.time, r.steps, r.membrane.mean,
                             r.membrane.least, r.membrane.largest, r.membrane.deviation,
                             r.bottomStress, r.topStress, state.wear->massLostPercent(sim)));
        if (config.output.vtk)
            writeFrame(sim, state.sample.cell, folder, {}, state.wear->wornVolume());
    }
}

void runShearTestFromCheckpoint(const TriaxialExperimentConfig& config, const SeriesLayout& series,
                                std::size_t index, bool resume, const ServoSettings& servo,
                                const ProgressSink& progress) {
    const ShearTestConfig& test = config.tests.at(index);
    const IsotropicStageConfig& stage = config.stages.at(test.fromStage);
    const std::filesystem::path checkpoint = testCheckpointPath(series, test);
    const bool midway = resume && std::filesystem::exists(checkpoint);
    const std::filesystem::path from = midway ? checkpoint : stageCheckpointPath(series, stage);
    WornSample state =
        loadWornSample(from, threadsOf(config.run), wearSettings(config.wear, series.coefficient));
    const std::string settings = testSettings(config, series.coefficient, index);
    checkStateSettings(from, state.settings,
                       midway ? settings
                              : stageSettings(config, series.coefficient, test.fromStage));
    Simulation& sim = *state.sample.sim;
    // From its stage's checkpoint: that stage set the skin and the safety factor already, but
    // a checkpoint made before the file changed them takes the file's.
    if (!midway) useStageSettings(sim, config);
    const TriaxialCell& cell = state.sample.cell;
    const std::filesystem::path folder = series.folder / test.name;
    std::filesystem::create_directories(folder);
    CsvSeries csv(testSeriesPath(series, test), shearColumns());
    // The rows made before the checkpoint, as they were.
    const std::size_t columns = csv.columns().size();
    for (std::size_t at = 0; at < state.test.rows.size(); at += columns)
        csv.addRow(std::span<const double>(state.test.rows).subspan(at, columns));
    if (midway)
        progress(fmt::format("[{}] {}: resumed from {} ({} rows)", series.name, test.name,
                             checkpoint.string(), state.test.rows.size() / columns));
    ShearTestOutputs outputs;
    outputs.measure = [&](const ShearMeasurement& m) { csv.addRow(shearRow(m)); };
    outputs.progress = seriesProgress(series, progress);
    if (config.output.vtkInterval) {
        outputs.frameInterval = *config.output.vtkInterval;
        outputs.frame = [&](int frame) {
            writeFrame(sim, cell, folder / "frames", fmt::format("{:04d}-", frame),
                       state.wear->wornVolume());
        };
    }
    outputs.checkpointInterval = config.output.checkpointInterval;
    outputs.checkpoint = [&](const ShearTestState& now) {
        saveSampleCheckpoint(checkpoint, sim, cell, state.wear.get(), &now, nullptr, settings);
    };
    runStage(fmt::format("test '{}'", test.name), (series.subfolder / test.name).string(),
             state.sample, [&] {
                 runShearTest(sim, cell, test, stage.pressure, servo, *state.wear, state.test,
                              outputs);
             });
    if (state.wear->active()) writeParticleWear(sim, *state.wear, folder / "particles.csv");
    if (config.output.vtk) writeFrame(sim, cell, folder, {}, state.wear->wornVolume());
    // A complete series.csv marks the test done (resume skips it); its checkpoint is then
    // of no more use.
    csv.finish();
    std::filesystem::remove(checkpoint);
}

void writeRunManifest(const TriaxialExperimentConfig& config, const std::filesystem::path& out,
                      const std::string& experiment) {
    std::string json = fmt::format("{{\"experiment\": {},\n \"series\": [", jsonString(experiment));
    const std::vector<SeriesLayout> layouts = seriesLayouts(config, out);
    for (std::size_t s = 0; s < layouts.size(); ++s) {
        json += fmt::format("{}\n  {{\"name\": {}, \"wear_coefficient\": {},\n   \"tests\": [",
                            s ? "," : "", jsonString(layouts[s].name), layouts[s].coefficient);
        bool first = true;
        for (const ShearTestConfig& test : config.tests) {
            if (!test.runsInSeries(layouts[s].coefficient)) continue;
            const std::string csv =
                std::filesystem::relative(testSeriesPath(layouts[s], test), out).generic_string();
            const IsotropicStageConfig& stage = config.stages[test.fromStage];
            json += fmt::format("{}\n    {{\"name\": {}, \"from\": {}, \"confining_pressure\": "
                                "{}, \"axial_strain_rate\": {}, \"csv\": {}}}",
                                first ? "" : ",", jsonString(test.name), jsonString(stage.name),
                                stage.pressure, test.axialStrainRate, jsonString(csv));
            first = false;
        }
        json += "]}";
    }
    json += "]}\n";
    std::filesystem::create_directories(out);
    writeFileAtomically(out / "run.json", json);
}

} // namespace abrade
