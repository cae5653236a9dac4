#pragma once
/// Running a triaxial experiment file (TriaxialRun.cpp), for `abrade run`.

#include <string>

namespace abrade::app {

/// The options of `abrade run` that a triaxial experiment uses.
struct TriaxialRunOptions {
    std::string experiment;
    std::string outDir;  ///< overrides output.directory when given
    int threads = 0;     ///< overrides run.threads when > 0
    int jobs = 1;        ///< jobs (series stages, shear tests) at once, as separate processes
    bool resume = false; ///< reuse the checkpoints and complete series already in OUT
    /// Run only this job: "SERIES" (the isotropic stages of a series) or "SERIES/TEST".
    std::string job;
    /// Run only the tests marked on_request (from the sample and stages already in the output
    /// folder), then the figures and report; the others only without it.
    bool onRequest = false;
};

/// Runs the experiment: sample, then per series its stages and tests, then the figures and
/// report (`abrade plot`). Throws InputError / NumericalError.
void runTriaxial(const TriaxialRunOptions& options);

} // namespace abrade::app
