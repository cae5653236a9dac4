#pragma once
/// Registration of the subcommands of the abrade program; each lives in its own file.

#include <CLI/CLI.hpp>

namespace abrade::app {

/// `abrade bench`: the shared benchmark cases (BenchCommand.cpp).
void registerBenchCommand(CLI::App& app);

/// `abrade run`: runs an experiment file (RunCommand.cpp).
void registerRunCommand(CLI::App& app);

/// `abrade clump`: fits a clump of spheres to an STL mesh (ClumpCommand.cpp).
void registerClumpCommand(CLI::App& app);
/// `abrade shape`: generates a synthetic ballast stone (ShapeCommand.cpp).
void registerShapeCommand(CLI::App& app);

/// `abrade sample`: makes the graded sample of a triaxial experiment (SampleCommand.cpp).
void registerSampleCommand(CLI::App& app);

/// `abrade plot`: the figures and report of a run folder (PlotCommand.cpp).
void registerPlotCommand(CLI::App& app);

/// Adds every subcommand to the application.
inline void registerCommands(CLI::App& app) {
    registerRunCommand(app);
    registerBenchCommand(app);
    registerClumpCommand(app);
    registerShapeCommand(app);
    registerSampleCommand(app);
    registerPlotCommand(app);
}

} // namespace abrade::app
