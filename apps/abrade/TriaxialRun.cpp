/// `abrade run TRIAXIAL.toml`: the sample, then for each wear coefficient a series — its
/// isotropic stages (a checkpoint after each), then its shear tests, each from its stage's
/// checkpoint — and at the end the figures and report. With --jobs N, up to N jobs (a
/// series' stages, or one test) run at once as separate processes of this program
/// (`run FILE --job SERIES[/TEST]`); a test starts once its series' stages are done. A
/// numerical fault writes fault.ckpt and a VTK frame in the folder of its stage or test
/// (exit code 3). A test marked `on_request` runs only by its --job.

#include "TriaxialRun.hpp"

#include "PlotCommand.hpp"

#include "abrade/config/TriaxialExperimentLoader.hpp"
#include "abrade/core/Error.hpp"
#include "abrade/lab/StageFault.hpp"
#include "abrade/lab/TriaxialSequence.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace abrade::app {

namespace {

void toStderr(const std::string& line) {
    fmt::print(stderr, "{}\n", line);
}

/// A unit of work of the run: the stages of a series (test < 0) or one test of it.
struct Job {
    std::size_t series;
    int test;
    std::string id; ///< "SERIES" or "SERIES/TEST", as --job takes it
};

/// Starts `program run FILE --out OUT --threads T --job ID`; returns its pid.
pid_t startJob(const TriaxialRunOptions& o, const std::filesystem::path& out, int threads,
               const std::string& id) {
    const std::string program = std::filesystem::read_symlink("/proc/self/exe").string();
    std::vector<std::string> args{program, "run",       o.experiment,           "--out",
                                  out.string(), "--threads", std::to_string(threads), "--job",
                                  id};
    if (o.resume) args.push_back("--resume");
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw NumericalError(fmt::format("cannot start the process of job '{}'", id));
    return pid;
}

class TriaxialRunner {
public:
    TriaxialRunner(const TriaxialRunOptions& o)
        : m_options(o), m_config(loadTriaxialExperiment(o.experiment)) {
        if (o.threads > 0) m_config.run.threads = o.threads;
        m_out = o.outDir.empty() ? m_config.output.directory : std::filesystem::path(o.outDir);
        m_servo = ServoSettings{m_config.cell.servoRelaxation, m_config.cell.membraneWrapSpeed,
                                m_config.cell.membraneContactSpeed, m_config.cell.platenMaxSpeed};
        m_series = seriesLayouts(m_config, m_out);
        for (std::size_t s = 0; s < m_series.size(); ++s) {
            m_jobs.push_back(Job{s, -1, m_series[s].name});
            for (std::size_t t = 0; t < m_config.tests.size(); ++t)
                if (m_config.tests[t].runsInSeries(m_series[s].coefficient))
                    m_jobs.push_back(
                        Job{s, int(t), m_series[s].name + "/" + m_config.tests[t].name});
        }
    }

    /// Runs one job in this process.
    void runJob(const std::string& id) {
        for (const Job& job : m_jobs)
            if (job.id == id) return run(job);
        throw InputError(fmt::format(
            "{}: --job {}: expected SERIES or SERIES/TEST, one of: {}", m_options.experiment, id,
            fmt::join(jobIds(), ", ")));
    }

    /// Runs everything but the tests on request: the sample, the jobs (with up to
    /// options.jobs processes), the plots. With options.onRequest, the tests on request only
    /// (from the states in the output folder), then the plots.
    void runAll() {
        if (m_options.onRequest &&
            std::ranges::none_of(m_config.tests, &ShearTestConfig::onRequest))
            throw InputError(fmt::format("{}: --on-request: expected a [[test]] with on_request "
                                         "= true, found none",
                                         m_options.experiment));
        writeRunManifest(m_config, m_out, m_options.experiment);
        if (!m_options.onRequest) prepareSampleOnDisk(m_config, m_out, m_options.resume, toStderr);
        std::vector<const Job*> pending;
        std::vector<std::string> notRun;
        for (const Job& job : m_jobs) {
            const bool onRequest = job.test >= 0 && m_config.tests[std::size_t(job.test)].onRequest;
            // Its output belongs to the states it started from: a run that makes them again
            // removes it, or the report would compare it with tests it never saw.
            if (onRequest && !m_options.onRequest && !m_options.resume)
                std::filesystem::remove_all(seriesFile(job).parent_path());
            const bool done =
                job.test >= 0 && m_options.resume && std::filesystem::exists(seriesFile(job));
            if (onRequest != m_options.onRequest) {
                if (onRequest && !std::filesystem::exists(seriesFile(job)))
                    notRun.push_back(job.id);
                continue;
            }
            if (!done) pending.push_back(&job);
        }
        if (m_options.onRequest)
            for (const Job* job : pending) {
                const ShearTestConfig& test = m_config.tests[std::size_t(job->test)];
                const std::filesystem::path state =
                    stageCheckpointPath(m_series[job->series], m_config.stages[test.fromStage]);
                if (!std::filesystem::exists(state))
                    throw InputError(fmt::format(
                        "{}: --on-request: {} starts from {}, which does not exist; expected "
                        "the states of a run of the whole file (abrade run {} --out {})",
                        m_options.experiment, job->id, state.string(), m_options.experiment,
                        m_out.string()));
            }
        if (!notRun.empty())
            toStderr(fmt::format("[run] on request only, not run: {}; run them with abrade run {} "
                                 "--out {} --on-request, or one with --job SERIES/TEST and then "
                                 "abrade plot {}",
                                 fmt::join(notRun, ", "), m_options.experiment, m_out.string(),
                                 m_out.string()));
        if (m_options.jobs <= 1)
            for (const Job* job : pending)
                run(*job);
        else
            runInProcesses(inStartOrder(pending));
        if (plotRun(m_out) != 0)
            throw NumericalError(fmt::format("the figures and report of {} could not be made "
                                             "(see the message above); rerun `abrade plot {}`",
                                             m_out.string(), m_out.string()));
        toStderr(fmt::format("[run] done: report {}, figures {}", (m_out / "report.md").string(),
                             (m_out / "figures").string()));
    }

    /// The output folder.
    const std::filesystem::path& out() const { return m_out; }

private:
    std::vector<std::string> jobIds() const {
        std::vector<std::string> ids;
        for (const Job& job : m_jobs)
            ids.push_back(job.id);
        return ids;
    }

    std::filesystem::path seriesFile(const Job& job) const {
        return testSeriesPath(m_series[job.series], m_config.tests[std::size_t(job.test)]);
    }

    void run(const Job& job) {
        const SeriesLayout& series = m_series[job.series];
        if (job.test < 0)
            runIsotropicStages(m_config, series, m_out, m_options.resume, m_servo, toStderr);
        else
            runShearTestFromCheckpoint(m_config, series, std::size_t(job.test), m_options.resume,
                                       m_servo, toStderr);
    }

    /// The jobs in the order they start: every series' stages before any test, then the
    /// longer tests first. Each test waits for its series' stages, so the stages of the last
    /// series would otherwise wait behind the tests of the first ones, and its tests would run
    /// at the end with a core idle: in the paper's matrix (two jobs, three series) that idles
    /// a core for about the time of a test. Longest first, so that the run ends on a short
    /// test beside the idle core: by the simulated time of the strain-controlled part, then
    /// the larger wear coefficient (a worn test costs more: docs/performance.md).
    std::vector<const Job*> inStartOrder(std::vector<const Job*> jobs) const {
        const auto tests = std::stable_partition(jobs.begin(), jobs.end(),
                                                 [](const Job* job) { return job->test < 0; });
        auto cost = [&](const Job* job) {
            const ShearTestConfig& test = m_config.tests[std::size_t(job->test)];
            return std::pair(test.finalAxialStrain / test.axialStrainRate,
                             m_series[job->series].coefficient);
        };
        std::stable_sort(tests, jobs.end(),
                         [&](const Job* a, const Job* b) { return cost(a) > cost(b); });
        return jobs;
    }

    /// Runs the jobs in up to options.jobs child processes, in their order as each process
    /// ends; a test waits for its series' stages. The cores are shared among the jobs.
    void runInProcesses(const std::vector<const Job*>& pending) {
        const int threadsPerJob = std::max(1, runSettings(m_config.run).threads / m_options.jobs);
        std::vector<bool> stagesDone(m_series.size(), true), started(pending.size(), false);
        for (const Job* job : pending)
            if (job->test < 0) stagesDone[job->series] = false;
        std::vector<std::string> order;
        for (const Job* job : pending)
            order.push_back(job->id);
        // A test starts in this order once its series' stages are done, not before.
        toStderr(fmt::format("[run] jobs in order: {}", fmt::join(order, ", ")));
        std::vector<std::pair<pid_t, const Job*>> running;
        std::vector<std::string> failed;
        std::size_t finished = 0;
        while (finished < pending.size()) {
            for (std::size_t i = 0; i < pending.size(); ++i) {
                if (int(running.size()) >= m_options.jobs) break;
                const Job& job = *pending[i];
                if (started[i] || (job.test >= 0 && !stagesDone[job.series])) continue;
                started[i] = true;
                running.emplace_back(startJob(m_options, m_out, threadsPerJob, job.id), &job);
                toStderr(fmt::format("[run] started {}", job.id));
            }
            if (running.empty()) break; // only tests of failed series are left
            int status = 0;
            const pid_t done = waitpid(-1, &status, 0);
            for (auto it = running.begin(); it != running.end(); ++it) {
                if (it->first != done) continue;
                const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
                if (!ok) failed.push_back(it->second->id);
                if (ok && it->second->test < 0) stagesDone[it->second->series] = true;
                running.erase(it);
                ++finished;
                break;
            }
        }
        if (!failed.empty() || finished < pending.size())
            throw NumericalError(fmt::format(
                "{} job(s) failed: {} (see their messages above); {} not started", failed.size(),
                fmt::join(failed, ", "), pending.size() - finished));
    }

    TriaxialRunOptions m_options;
    TriaxialExperimentConfig m_config;
    std::filesystem::path m_out;
    ServoSettings m_servo;
    std::vector<SeriesLayout> m_series;
    std::vector<Job> m_jobs;
};

} // namespace

void runTriaxial(const TriaxialRunOptions& o) {
    TriaxialRunner runner(o);
    try {
        if (!o.job.empty())
            runner.runJob(o.job);
        else
            runner.runAll();
    } catch (const StageFault& fault) {
        // In the process of a job under --jobs too: each writes its own folder.
        throwWithStageFaultFiles(fault, runner.out());
    }
}

} // namespace abrade::app
