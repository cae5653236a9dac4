#pragma once
/// Drawing the figures and the report of a run folder (PlotCommand.cpp), for `abrade plot`
/// and for `abrade run` at the end of a run.

#include <filesystem>

namespace abrade::app {

/// Runs `/usr/bin/python3 TOOLS/abrade_plot.py RUN_DIR`, which writes RUN_DIR/figures/*.png and
/// RUN_DIR/report.md (docs/plots-and-report.md). TOOLS is the environment variable
/// ABRADE_TOOLS_DIR when set, else the tools folder of the source tree the program was built
/// from. Returns the tool's exit code (0, or 2 for bad input with its message on stderr); a
/// missing python or tool prints one "abrade: error:" line and returns 2. Never throws.
int plotRun(const std::filesystem::path& runDir);

} // namespace abrade::app
