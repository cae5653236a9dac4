#include "abrade/lab/IsotropicCompression.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace abrade {

namespace {

/// Steps between two convergence checks.
constexpr int kStepsBetweenConvergenceChecks = 100;

bool within(Real value, Real target, Real tolerance) {
    return std::abs(value - target) <= tolerance * target;
}

} // namespace

IsotropicResult compressIsotropically(Simulation& sim, const TriaxialCell& cell,
                                      const IsotropicStageConfig& stage, const ServoSettings& servo,
                                      ClumpWear& wear, const ProgressSink& progress,
                                      IsotropicStageState state,
                                      const IsotropicCheckpoints& checkpoints) {
    using Clock = std::chrono::steady_clock;
    MembraneServo membrane(cell, wrappingSettings(servo));
    if (state.firstStep < 0) state = {stage.name, sim.time(), sim.stepCount()};
    if (state.stage != stage.name)
        throw std::invalid_argument(fmt::format(
            "stage '{}' cannot continue the state of stage '{}'", stage.name, state.stage));
    const Real p = stage.pressure;
    auto lastReport = Clock::now();
    IsotropicResult result;
    while (true) {
        for (int k = 0; k < kStepsBetweenConvergenceChecks; ++k) {
            membrane.drive(sim, p, topPlatenServoSpeed(sim, cell, p, servo));
            sim.step();
            wear.afterStep(sim);
        }
        result.membrane = membrane.stress(sim);
        std::tie(result.bottomStress, result.topStress) = platenStresses(sim, cell);
        result.unbalancedRatio = sim.stats().meanUnbalancedRatio;
        result.time = sim.time() - state.startTime;
        result.steps = sim.stepCount() - state.firstStep;
        // The servo-controlled stresses; the bottom platen also carries the membrane's axial
        // push (docs/triaxial-cell.md), so it is reported, not controlled.
        const bool done = within(result.membrane.mean, p, stage.stressTolerance) &&
                          within(result.topStress, p, stage.stressTolerance) &&
                          result.unbalancedRatio < stage.restRatio;
        if (done || Clock::now() - lastReport > std::chrono::seconds(5)) {
            lastReport = Clock::now();
            progress(fmt::format("[{}] t = {:.4f} s (dt {:.3g} s), membrane {:.4g} Pa (vertices "
                                 "{:.3g} to {:.3g}), platens {:.4g} / {:.4g} Pa, unbalanced {:.3g}",
                                 stage.name, result.time, sim.currentTimeStep(),
                                 result.membrane.mean, result.membrane.least,
                                 result.membrane.largest, result.bottomStress, result.topStress,
                                 result.unbalancedRatio));
        }
        if (done) break;
        if (result.time > stage.maxTime)
            throw NumericalError(fmt::format(
                "stage '{}': the sample did not reach {:.4g} Pa within {:.3g} s of simulated time "
                "(membrane {:.4g} Pa, platens {:.4g} / {:.4g} Pa, unbalanced ratio {:.3g}); raise "
                "max_time or stress_tolerance",
                stage.name, p, stage.maxTime, result.membrane.mean, result.bottomStress,
                result.topStress, result.unbalancedRatio));
        const std::int64_t n = checkpoints.interval;
        if (checkpoints.save && n > 0 &&
            sim.stepCount() / n != (sim.stepCount() - kStepsBetweenConvergenceChecks) / n)
            checkpoints.save(state);
    }
    // The walls stop where the stage left them.
    setCellMotion(sim, cell, 0, {});
    return result;
}

} // namespace abrade
