/// `abrade run EXPERIMENT.toml [--out DIR]`: runs an experiment. The file is loaded and
/// validated, and the simulation built, before anything is written: bad input leaves no
/// output behind (exit code 2). A numerical fault writes OUT/fault.ckpt and a VTK frame of
/// the state (exit code 3).

#include "Commands.hpp"
#include "OptionChecks.hpp"

#include "TriaxialRun.hpp"

#include "abrade/config/ExperimentFile.hpp"
#include "abrade/config/ExperimentLoader.hpp"
#include "abrade/io/FaultFiles.hpp"
#include "abrade/io/SimulationOutput.hpp"
#include "abrade/lab/BoxDrop.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace abrade::app {

namespace {

struct RunOptions {
    std::string experiment;
    std::string outDir;  ///< overrides output.directory when given
    int threads = 0;     ///< overrides simulation.threads when > 0
    int jobs = 1;        ///< triaxial: jobs (series, tests) at once
    bool resume = false; ///< triaxial: reuse checkpoints in the output folder
    std::string job;     ///< triaxial: only this job (how --jobs starts its processes)
    bool onRequest = false; ///< triaxial: only the tests marked on_request
};

using Clock = std::chrono::steady_clock;

// One progress line every few seconds on stderr: plain lines, readable in a log file.
class ProgressLine {
public:
    explicit ProgressLine(Real duration) : m_duration(duration), m_start(Clock::now()) {}

    void update(const Simulation& sim, bool force = false) {
        const auto now = Clock::now();
        if (!force && now - m_last < std::chrono::seconds(5)) return;
        const double elapsed = std::chrono::duration<double>(now - m_start).count();
        const double rate = elapsed > 0 ? double(sim.stepCount()) / elapsed : 0;
        const double fraction = sim.time() / m_duration;
        const double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
        fmt::print(stderr,
                   "[run] t = {:.4g} / {:.4g} s ({:5.1f}%)  step {}  {:.0f} steps/s  "
                   "{:.0f} s left\n",
                   sim.time(), m_duration, 100 * std::min(1.0, fraction), sim.stepCount(), rate,
                   std::max(0.0, left));
        m_last = now;
    }

private:
    Real m_duration;
    Clock::time_point m_start, m_last;
};

void runExperiment(const RunOptions& o) {
    if (isTriaxialExperiment(o.experiment))
        return runTriaxial(TriaxialRunOptions{o.experiment, o.outDir, o.threads, o.jobs, o.resume,
                                              o.job, o.onRequest});
    ExperimentConfig config = loadExperiment(o.experiment);
    if (o.threads > 0) config.simulation.threads = o.threads;
    std::unique_ptr<Simulation> sim = buildBoxDrop(config, o.experiment);
    const std::filesystem::path out =
        o.outDir.empty() ? config.output.directory : std::filesystem::path(o.outDir);

    std::filesystem::create_directories(out);
    const Vec3 size = config.box.size;
    SimulationOutput output(out, config.output.vtkInterval.has_value(), 0.5 * size,
                            1.2 * size.maxCoeff());
    fmt::print(stderr, "[run] {}: {} bodies, {} spheres, time step {:.4g} s, output in {}\n",
               o.experiment, sim->bodies().size(), sim->spheres().size(), sim->timeStep(),
               out.string());

    const Real duration = config.simulation.duration;
    const Real csvEvery = config.output.csvInterval;
    const Real vtkEvery = config.output.vtkInterval.value_or(0);
    Real nextCsv = 0, nextVtk = 0;
    ProgressLine progress(duration);
    try {
        while (true) {
            if (sim->time() >= nextCsv) {
                output.writeSeriesRow(*sim);
                nextCsv += csvEvery;
            }
            if (vtkEvery > 0 && sim->time() >= nextVtk) {
                output.writeFrame(*sim);
                nextVtk += vtkEvery;
            }
            if (sim->time() >= duration) break;
            sim->step();
            progress.update(*sim);
        }
    } catch (const NumericalFault& fault) {
        CheckpointWriter state;
        sim->save(state);
        throwWithFaultFiles(fault, out, state, *sim, WallView{0.5 * size, 1.2 * size.maxCoeff()});
    }
    output.finish();
    progress.update(*sim, true);
    fmt::print(stderr, "[run] done: {}\n", (out / "series.csv").string());
}

} // namespace

void registerRunCommand(CLI::App& app) {
    auto options = std::make_shared<RunOptions>();
    CLI::App* cmd = app.add_subcommand("run", "Run an experiment file");
    cmd->add_option("experiment", options->experiment, "experiment file (TOML)")->required();
    cmd->add_option("--out", options->outDir, "output folder (default: output.directory)");
    cmd->add_option("--threads", options->threads, "OpenMP threads (default: simulation.threads)")
        ->check(kPositive);
    cmd->add_option("--jobs", options->jobs,
                    "triaxial: series and shear tests run at once (processes)")
        ->check(kPositive);
    cmd->add_flag("--resume", options->resume,
                  "triaxial: continue from the checkpoints and results in the output folder "
                  "(each checked against the settings it was made with)");
    CLI::Option* job =
        cmd->add_option("--job", options->job,
                        "triaxial: run only this job: SERIES (its isotropic stages) or "
                        "SERIES/TEST (a [[test]] from its stage's checkpoint)");
    cmd->add_flag("--on-request", options->onRequest,
                  "triaxial: run only the tests marked on_request, from the states of a run "
                  "already in the output folder (--jobs at once), then the figures and report")
        ->excludes(job);
    cmd->callback([options] { runExperiment(*options); });
}

} // namespace abrade::app
