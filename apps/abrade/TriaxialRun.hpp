#pragma once
/// Running a triaxial experiment file (TriaxialRun.cpp), for `abrade run`.

#include <string>

namespace abrade::app {

/// The options of `abrade run` that a triaxial experiment uses.
struct TriaxialRunOptions {
    std::string experiment;
    std::string outDir;  ///< overrides output.directory when given
    int threads = 0;     ///< overrides run.threads when > 0
    int jobs = 1;        ///< shear tests run at once, as separate processes
    bool resume = false; ///< reuse the checkpoints and complete series already in OUT
    std::string test;    ///< run only this shear test, from its stage's checkpoint
};

/// Runs the experiment: sample, stages, tests. Throws InputError / NumericalError.
void runTriaxial(const TriaxialRunOptions& options);

} // namespace abrade::app
