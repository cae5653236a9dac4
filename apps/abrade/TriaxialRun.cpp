/// `abrade run TRIAXIAL.toml`: the sample, the isotropic stages (a checkpoint after each),
/// then the shear tests, each from its stage's checkpoint; with --jobs N, up to N tests run
/// at once as separate processes of this program (`run FILE --test NAME`). A numerical fault
/// writes fault.ckpt and a VTK frame in the folder of its stage or test (exit code 3).

#include "TriaxialRun.hpp"

#include "abrade/config/TriaxialExperimentLoader.hpp"
#include "abrade/core/Error.hpp"
#include "abrade/lab/StageFault.hpp"
#include "abrade/lab/TriaxialSequence.hpp"

#include <fmt/format.h>

#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace abrade::app {

namespace {

void toStderr(const std::string& line) {
    fmt::print(stderr, "{}\n", line);
}

/// Starts `program run FILE --out OUT --threads T --test NAME`; returns its pid.
pid_t startTest(const TriaxialRunOptions& o, const std::filesystem::path& out, int threads,
                const std::string& test) {
    const std::string program = std::filesystem::read_symlink("/proc/self/exe").string();
    std::vector<std::string> args{
        program,  "run", o.experiment, "--out", out.string(), "--threads", std::to_string(threads),
        "--test", test};
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw NumericalError(fmt::format("cannot start the process of test '{}'", test));
    return pid;
}

// The sample, the stages and the tests (or the one test of --test).
void runSequence(const TriaxialRunOptions& o, const TriaxialExperimentConfig& config,
                 const std::filesystem::path& out) {
    const ServoSettings servo{config.cell.servoRelaxation, config.cell.membraneMaxSpeed,
                              config.cell.platenMaxSpeed};

    if (!o.test.empty()) {
        for (std::size_t i = 0; i < config.tests.size(); ++i)
            if (config.tests[i].name == o.test)
                return runShearTestFromCheckpoint(config, i, out, servo, toStderr);
        throw InputError(
            fmt::format("{}: --test {}: expected the name of a [[test]]", o.experiment, o.test));
    }

    runIsotropicStages(config, out, o.resume, servo, toStderr);
    std::vector<std::string> pending;
    for (const ShearTestConfig& test : config.tests)
        if (!(o.resume && std::filesystem::exists(out / test.name / "series.csv")))
            pending.push_back(test.name);
    if (o.jobs <= 1) {
        for (std::size_t i = 0; i < config.tests.size(); ++i)
            for (const std::string& name : pending)
                if (name == config.tests[i].name)
                    runShearTestFromCheckpoint(config, i, out, servo, toStderr);
        return;
    }
    // The cores are shared among the jobs.
    const int threadsPerJob = std::max(1, runSettings(config.run).threads / o.jobs);
    std::vector<std::pair<pid_t, std::string>> running;
    std::vector<std::string> failed;
    std::size_t next = 0;
    while (next < pending.size() || !running.empty()) {
        while (next < pending.size() && int(running.size()) < o.jobs) {
            running.emplace_back(startTest(o, out, threadsPerJob, pending[next]), pending[next]);
            ++next;
        }
        int status = 0;
        const pid_t done = waitpid(-1, &status, 0);
        for (auto it = running.begin(); it != running.end(); ++it)
            if (it->first == done) {
                if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) failed.push_back(it->second);
                running.erase(it);
                break;
            }
    }
    if (!failed.empty())
        throw NumericalError(fmt::format("{} shear test(s) failed: {} (see their messages above)",
                                         failed.size(), fmt::join(failed, ", ")));
}

} // namespace

void runTriaxial(const TriaxialRunOptions& o) {
    TriaxialExperimentConfig config = loadTriaxialExperiment(o.experiment);
    if (o.threads > 0) config.run.threads = o.threads;
    const std::filesystem::path out =
        o.outDir.empty() ? config.output.directory : std::filesystem::path(o.outDir);
    try {
        runSequence(o, config, out);
    } catch (const StageFault& fault) {
        // In the process of the test under --jobs too: each writes its own test's folder.
        throwWithStageFaultFiles(fault, out);
    }
}

} // namespace abrade::app
