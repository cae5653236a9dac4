#pragma once
/// Registration of the subcommands of the abrade program; each lives in its own file.

#include <CLI/CLI.hpp>

namespace abrade::app {

/// Adds every subcommand (run, bench, ...) to the application.
void registerCommands(CLI::App& app);

} // namespace abrade::app
