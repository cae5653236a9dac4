/// `abrade plot RUN_DIR`: the paper's figures and a report computed from a run's CSVs, drawn
/// by tools/abrade_plot.py (matplotlib) in a child process whose exit code it forwards.

#include "PlotCommand.hpp"

#include "Commands.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

extern char** environ;

namespace abrade::app {

namespace {

// Debian's python3 has matplotlib (python3-matplotlib); the first python3 on PATH may not.
constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kTool = "abrade_plot.py";

std::filesystem::path toolsDir() {
    if (const char* dir = std::getenv("ABRADE_TOOLS_DIR"); dir != nullptr && *dir != '\0')
        return dir;
    return ABRADE_TOOLS_DIR;
}

int refuse(const std::string& message) {
    fmt::print(stderr, "abrade: error: {}\n", message);
    return exit_code::kInputError;
}

// Waits for the child; its exit code, or 128 + the signal that ended it (as a shell reports).
int waitFor(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return refuse(fmt::format("lost the plot tool (pid {})", pid));
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    fmt::print(stderr, "abrade: error: the plot tool was ended by signal {}\n", WTERMSIG(status));
    return 128 + WTERMSIG(status);
}

} // namespace

int plotRun(const std::filesystem::path& runDir) {
    const std::filesystem::path tool = toolsDir() / kTool;
    if (access(kPython, X_OK) != 0)
        return refuse(fmt::format("{}: not found; abrade plot needs it with matplotlib "
                                  "(Debian package python3-matplotlib)",
                                  kPython));
    if (!std::filesystem::is_regular_file(tool))
        return refuse(fmt::format("{}: the plot tool is missing (set ABRADE_TOOLS_DIR to the "
                                  "folder that holds {})",
                                  tool.string(), kTool));
    std::vector<std::string> args{kPython, tool.string(), runDir.string()};
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (const int error = posix_spawn(&pid, kPython, nullptr, nullptr, argv.data(), environ))
        return refuse(fmt::format("{}: cannot start: {}", kPython, std::strerror(error)));
    return waitFor(pid);
}

void registerPlotCommand(CLI::App& app) {
    auto runDir = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand(
        "plot", "Draw the paper's figures and write report.md from a run folder's CSVs");
    cmd->add_option("RUN_DIR", *runDir, "the run folder (holds run.json)")->required();
    cmd->callback([runDir] {
        // CLI11 hands a RuntimeError's exit code back to main without printing anything.
        if (const int code = plotRun(*runDir); code != 0) throw CLI::RuntimeError(code);
    });
}

} // namespace abrade::app
