#include "abrade/lab/ShearTest.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string_view>

namespace abrade {

namespace {

/// Longest stress-controlled part, s of simulated time.
constexpr Real kMaxStressControlledTime = 10;

/// Mean volume-equivalent diameter of the particles, m (the d of the inertial number).
Real meanDiameter(const Simulation& sim) {
    const BodyStore& b = sim.bodies();
    Real sum = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        const Real density = sim.bodyDensity(BodyId(i));
        sum += std::cbrt(6 * b.mass[i] / (std::numbers::pi * density));
    }
    return b.size() == 0 ? 0 : sum / Real(b.size());
}

/// Measures the sample against its state at the start of the test (kept in the test state).
class ShearGauge {
public:
    ShearGauge(const TriaxialCell& cell, Real pressure, const ClumpWear& wear,
               const ShearTestState& state, Real density)
        : m_cell(cell), m_pressure(pressure), m_wear(wear), m_state(state), m_density(density) {}

    Real axialStrain(const Simulation& sim) const {
        return (m_state.initialHeight - cellHeight(sim, m_cell)) / m_state.initialHeight;
    }

    ShearMeasurement measure(const Simulation& sim, MembraneServo& membrane,
                             Real strainRate) const {
        ShearMeasurement m;
        m.axialStrain = axialStrain(sim);
        m.volumetricStrain =
            (m_state.initialVolume - enclosedVolume(sim, m_cell)) / m_state.initialVolume;
        const auto [bottom, top] = platenStresses(sim, m_cell);
        m.sigma1 = 0.5 * (bottom + top);
        m.sigma3 = m_pressure;
        m.q = m.sigma1 - m.sigma3;
        m.p = (m.sigma1 + 2 * m.sigma3) / 3;
        m.stressRatio = m.q / m.p;
        m.sinPhiMobilised = (m.sigma1 - m.sigma3) / (m.sigma1 + m.sigma3);
        const ParticleContacts contacts = particleContacts(sim);
        m.coordination = contacts.coordination;
        m.spherePairsPerContact = contacts.spherePairsPerContact;
        m.kineticEnergy = sim.stats().kineticEnergy;
        m.inertialNumber =
            std::abs(strainRate) * m_state.meanDiameter * std::sqrt(m_density / m.p);
        m.membraneStress = membrane.stress(sim).mean;
        m.time = sim.time() - m_state.startTime;
        m.massLostTotalPercent = m_wear.massLostPercent(sim);
        m.massLostPercent = m.massLostTotalPercent - m_state.lostAtStart;
        m.massPendingPercent = m_wear.pendingMassPercent(sim);
        return m;
    }

private:
    TriaxialCell m_cell;
    Real m_pressure;
    const ClumpWear& m_wear;
    const ShearTestState& m_state;
    Real m_density;
};

/// The value of `column` in the last row of `state`; 0 before the first row.
Real lastRowValue(const ShearTestState& state, std::string_view column) {
    const std::vector<std::string> columns = shearColumns();
    const std::size_t index =
        std::size_t(std::find(columns.begin(), columns.end(), column) - columns.begin());
    if (state.rows.empty()) return 0;
    return state.rows[state.rows.size() - columns.size() + index];
}

} // namespace

std::vector<std::string> shearColumns() {
    return {"axial_strain",
            "volumetric_strain",
            "sigma1",
            "sigma3",
            "q",
            "p",
            "stress_ratio",
            "sin_phi_mob",
            "coordination",
            "kinetic_energy",
            "inertial_number",
            "mass_lost_pct",
            "membrane_stress",
            "time",
            "mass_lost_total_pct",
            "mass_pending_pct",
            "sphere_pairs_per_contact",
            "damping_work",
            "boundary_work"};
}

std::vector<double> shearRow(const ShearMeasurement& m) {
    return {m.axialStrain,
            m.volumetricStrain,
            m.sigma1,
            m.sigma3,
            m.q,
            m.p,
            m.stressRatio,
            m.sinPhiMobilised,
            m.coordination,
            m.kineticEnergy,
            m.inertialNumber,
            m.massLostPercent,
            m.membraneStress,
            m.time,
            m.massLostTotalPercent,
            m.massPendingPercent,
            m.spherePairsPerContact,
            m.dampingWork,
            m.boundaryWork};
}

void runShearTest(Simulation& sim, const TriaxialCell& cell, const ShearTestConfig& test,
                  Real pressure, const ServoSettings& servo, ClumpWear& wear,
                  ShearTestState& state, const ShearTestOutputs& outputs) {
    using Clock = std::chrono::steady_clock;
    enum Part : std::int32_t { kStart = 0, kStressControlled = 1, kStrainControlled = 2, kDone = 3 };
    MembraneServo membrane(cell, servo);
    if (state.part == kStart) {
        state.initialHeight = cellHeight(sim, cell);
        state.initialVolume = enclosedVolume(sim, cell);
        state.startTime = state.lastTime = sim.time();
        state.meanDiameter = meanDiameter(sim);
        state.lostAtStart = wear.massLostPercent(sim);
    }
    const ShearGauge gauge(cell, pressure, wear, state, sim.bodyDensity(0));
    const auto wallStart = Clock::now();
    auto lastReport = wallStart;
    const std::int64_t firstStep = sim.stepCount(), firstBuild = sim.buildCount(),
                       firstPartialBuild = sim.partialBuildCount();
    const Real firstStrain = gauge.axialStrain(sim);
    // The energy columns' running sums, from the last row's (a resumed test: checkpoints are
    // taken just after a row, so that row holds the sums of every step before).
    sim.trackDampingWork(true);
    Real dampingWork = lastRowValue(state, "damping_work");
    Real boundaryWork = lastRowValue(state, "boundary_work");
    // Measures when ε_a has passed the next output point; the strain rate of the inertial
    // number is the one measured since the last row.
    auto maybeMeasure = [&](bool force, const char* part) -> bool {
        const Real strain = gauge.axialStrain(sim);
        if (outputs.frame && outputs.frameInterval > 0 && strain >= state.nextFrame) {
            outputs.frame(state.frames++);
            while (state.nextFrame <= strain)
                state.nextFrame += outputs.frameInterval;
        }
        if (!force && strain < state.nextOutput) return false;
        const Real dt = sim.time() - state.lastTime;
        const Real rate = dt > 0 ? (strain - state.lastStrain) / dt : test.axialStrainRate;
        ShearMeasurement m = gauge.measure(sim, membrane, rate);
        m.dampingWork = dampingWork;
        m.boundaryWork = boundaryWork;
        const std::vector<double> row = shearRow(m);
        state.rows.insert(state.rows.end(), row.begin(), row.end());
        outputs.measure(m);
        state.lastStrain = strain, state.lastTime = sim.time();
        while (state.nextOutput <= strain)
            state.nextOutput += test.outputInterval;
        const auto now = Clock::now();
        if (now - lastReport > std::chrono::seconds(5)) {
            lastReport = now;
            const Real wall = std::chrono::duration<Real>(now - wallStart).count();
            const Real stepsPerSecond = Real(sim.stepCount() - firstStep) / wall;
            // Time left at the strain rate of this process so far (the strain-controlled
            // part is most of a test and runs at a constant rate); none at the last row, which
            // may lie past the final strain.
            const Real done = strain - firstStrain;
            const Real left =
                done > 0 ? wall * std::max(Real(0), test.finalAxialStrain - strain) / done : 0;
            outputs.progress(fmt::format(
                "[{}] {}: axial strain {:.3f}%, q/p {:.4f}, volumetric {:.3f}%, I {:.2g}, "
                "mass lost {:.4f}%, dt {:.3g} s, {:.0f} steps/s, about {} left",
                test.name, part, 100 * m.axialStrain, m.stressRatio, 100 * m.volumetricStrain,
                m.inertialNumber, m.massLostPercent, sim.currentTimeStep(), stepsPerSecond,
                left < 120 ? fmt::format("{:.0f} s", left) : fmt::format("{:.0f} min", left / 60)));
        }
        return true;
    };
    auto stepAndWear = [&] {
        sim.step();
        dampingWork += sim.dampingWorkOfLastStep();
        boundaryWork += boundaryPower(sim, cell) * sim.currentTimeStep();
        wear.afterStep(sim);
    };
    // At the first row after every checkpointInterval steps, at the end of a loop turn (where
    // a resumed test continues from).
    const std::int64_t interval = std::max<std::int64_t>(outputs.checkpointInterval, 1);
    std::int64_t nextCheckpoint = (sim.stepCount() / interval + 1) * interval;
    auto maybeCheckpoint = [&](bool rowWritten) {
        if (!rowWritten || !outputs.checkpoint || outputs.checkpointInterval <= 0 ||
            sim.stepCount() < nextCheckpoint)
            return;
        outputs.checkpoint(state);
        nextCheckpoint = (sim.stepCount() / interval + 1) * interval;
    };
    if (state.part == kStart) {
        maybeMeasure(true, "start");
        state.part = test.stressControlledRatio > 0 ? kStressControlled : kStrainControlled;
        state.stressStart = sim.time();
    }

    // Stress-controlled: σ1 = p + (deviator rate)·t until q/p′ reaches the set ratio.
    while (state.part == kStressControlled) {
        const Real target = pressure + test.deviatorRate * (sim.time() - state.stressStart);
        membrane.drive(sim, pressure, topPlatenServoSpeed(sim, cell, target, servo));
        stepAndWear();
        const bool rowWritten = maybeMeasure(false, "stress-controlled");
        const auto [bottom, top] = platenStresses(sim, cell);
        const Real sigma1 = 0.5 * (bottom + top);
        const Real ratio = (sigma1 - pressure) / ((sigma1 + 2 * pressure) / 3);
        if (ratio >= test.stressControlledRatio) state.part = kStrainControlled;
        else if (sim.time() - state.stressStart > kMaxStressControlledTime)
            throw NumericalError(fmt::format(
                "test '{}': the stress-controlled part did not reach q/p = {:.3g} within "
                "{:.3g} s (q/p = {:.3g}); lower stress_controlled_ratio",
                test.name, test.stressControlledRatio, kMaxStressControlledTime, ratio));
        maybeCheckpoint(rowWritten);
    }

    // Strain-controlled: the top platen at −ε̇ h0.
    const Real speed = -test.axialStrainRate * state.initialHeight;
    while (state.part == kStrainControlled && gauge.axialStrain(sim) < test.finalAxialStrain) {
        membrane.drive(sim, pressure, speed);
        stepAndWear();
        maybeCheckpoint(maybeMeasure(false, "strain-controlled"));
    }
    if (state.part != kDone) {
        wear.flush(sim);
        maybeMeasure(true, "end");
        state.part = kDone;
        // The cost of the test, for the benchmark figures (docs/paper-run.md): a resumed test
        // counts only the steps, contact-list builds and wall time of this process.
        const Real wall = std::chrono::duration<Real>(Clock::now() - wallStart).count();
        const std::int64_t steps = sim.stepCount() - firstStep;
        outputs.progress(fmt::format(
            "[{}] done: axial strain {:.3f}% after {:.4f} s simulated, this process {} steps "
            "({} full contact-list builds, {} partial) in {:.1f} min, {:.3f} ms "
            "per step",
            test.name, 100 * gauge.axialStrain(sim), sim.time() - state.startTime, steps,
            sim.buildCount() - firstBuild, sim.partialBuildCount() - firstPartialBuild, wall / 60,
            steps > 0 ? 1e3 * wall / Real(steps) : 0));
    }
    setCellMotion(sim, cell, 0, {});
    sim.trackDampingWork(false);
}

} // namespace abrade
