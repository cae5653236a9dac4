#include "abrade/lab/ShearTest.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

namespace abrade {

namespace {

/// Longest stress-controlled part, s of simulated time.
constexpr Real kMaxStressControlledTime = 10;

/// Mean volume-equivalent diameter of the particles, m (the d of the inertial number).
Real meanDiameter(const Simulation& sim) {
    const BodyStore& b = sim.bodies();
    Real sum = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        const Real density = sim.materials()[sim.sphereMaterials()[b.firstSphere[i]]].density;
        sum += std::cbrt(6 * b.mass[i] / (std::numbers::pi * density));
    }
    return b.size() == 0 ? 0 : sum / Real(b.size());
}

/// Measures the sample against its state at the start of the test.
class ShearGauge {
public:
    ShearGauge(const Simulation& sim, const TriaxialCell& cell, Real pressure,
               const ClumpWear& wear)
        : m_cell(cell), m_pressure(pressure), m_h0(cellHeight(sim, cell)),
          m_v0(enclosedVolume(sim, cell)), m_t0(sim.time()), m_diameter(meanDiameter(sim)),
          m_density(sim.materials()[sim.sphereMaterials()[0]].density),
          m_wear(wear), m_lostAtStart(wear.massLostPercent(sim)) {}

    Real axialStrain(const Simulation& sim) const {
        return (m_h0 - cellHeight(sim, m_cell)) / m_h0;
    }
    Real initialHeight() const { return m_h0; }

    ShearMeasurement measure(const Simulation& sim, MembraneServo& membrane,
                             Real strainRate) const {
        ShearMeasurement m;
        m.axialStrain = axialStrain(sim);
        m.volumetricStrain = (m_v0 - enclosedVolume(sim, m_cell)) / m_v0;
        const auto [bottom, top] = platenStresses(sim, m_cell);
        m.sigma1 = 0.5 * (bottom + top);
        m.sigma3 = m_pressure;
        m.q = m.sigma1 - m.sigma3;
        m.p = (m.sigma1 + 2 * m.sigma3) / 3;
        m.stressRatio = m.q / m.p;
        m.sinPhiMobilised = (m.sigma1 - m.sigma3) / (m.sigma1 + m.sigma3);
        m.coordination = coordinationNumber(sim);
        m.kineticEnergy = sim.stats().kineticEnergy;
        m.inertialNumber = std::abs(strainRate) * m_diameter * std::sqrt(m_density / m.p);
        m.membraneStress = membrane.stress(sim).mean;
        m.time = sim.time() - m_t0;
        m.massLostTotalPercent = m_wear.massLostPercent(sim);
        m.massLostPercent = m.massLostTotalPercent - m_lostAtStart;
        return m;
    }

private:
    TriaxialCell m_cell;
    Real m_pressure, m_h0, m_v0, m_t0, m_diameter, m_density;
    const ClumpWear& m_wear;
    Real m_lostAtStart;
};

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
            "mass_lost_total_pct"};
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
            m.massLostTotalPercent};
}

void runShearTest(Simulation& sim, const TriaxialCell& cell, const ShearTestConfig& test,
                  Real pressure, const ServoSettings& servo, ClumpWear& wear,
                  const ShearTestOutputs& outputs) {
    using Clock = std::chrono::steady_clock;
    MembraneServo membrane(cell, servo);
    const ShearGauge gauge(sim, cell, pressure, wear);
    Real nextOutput = 0, nextFrame = 0;
    int frames = 0;
    Real lastStrain = 0, lastTime = sim.time();
    const auto wallStart = Clock::now();
    auto lastReport = wallStart;
    const std::int64_t firstStep = sim.stepCount();
    // Measures when ε_a has passed the next output point; the strain rate of the inertial
    // number is the one measured since the last row.
    auto maybeMeasure = [&](bool force, const char* part) {
        const Real strain = gauge.axialStrain(sim);
        if (outputs.frame && outputs.frameInterval > 0 && strain >= nextFrame) {
            outputs.frame(frames++);
            while (nextFrame <= strain)
                nextFrame += outputs.frameInterval;
        }
        if (!force && strain < nextOutput) return;
        const Real dt = sim.time() - lastTime;
        const Real rate = dt > 0 ? (strain - lastStrain) / dt : test.axialStrainRate;
        const ShearMeasurement m = gauge.measure(sim, membrane, rate);
        outputs.measure(m);
        lastStrain = strain, lastTime = sim.time();
        while (nextOutput <= strain)
            nextOutput += test.outputInterval;
        const auto now = Clock::now();
        if (now - lastReport > std::chrono::seconds(5)) {
            lastReport = now;
            const Real wall = std::chrono::duration<Real>(now - wallStart).count();
            const Real stepsPerSecond = Real(sim.stepCount() - firstStep) / wall;
            // Time left from the strain reached so far (the strain-controlled part is most
            // of a test and runs at a constant rate).
            const Real left = strain > 0 ? wall * (test.finalAxialStrain - strain) / strain : 0;
            outputs.progress(fmt::format(
                "[{}] {}: axial strain {:.3f}%, q/p {:.4f}, volumetric {:.3f}%, I {:.2g}, "
                "mass lost {:.4f}%, {:.0f} steps/s, about {:.0f} min left",
                test.name, part, 100 * m.axialStrain, m.stressRatio, 100 * m.volumetricStrain,
                m.inertialNumber, m.massLostPercent, stepsPerSecond, left / 60));
        }
    };
    maybeMeasure(true, "start");

    // Stress-controlled: σ1 = p + (deviator rate)·t until q/p′ reaches the set ratio.
    if (test.stressControlledRatio > 0) {
        const Real start = sim.time();
        while (true) {
            const Real target = pressure + test.deviatorRate * (sim.time() - start);
            membrane.drive(sim, pressure, topPlatenServoSpeed(sim, cell, target, servo));
            sim.step();
            wear.afterStep(sim);
            maybeMeasure(false, "stress-controlled");
            const auto [bottom, top] = platenStresses(sim, cell);
            const Real sigma1 = 0.5 * (bottom + top);
            const Real ratio = (sigma1 - pressure) / ((sigma1 + 2 * pressure) / 3);
            if (ratio >= test.stressControlledRatio) break;
            if (sim.time() - start > kMaxStressControlledTime)
                throw NumericalError(fmt::format(
                    "test '{}': the stress-controlled part did not reach q/p = {:.3g} within "
                    "{:.3g} s (q/p = {:.3g}); lower stress_controlled_ratio",
                    test.name, test.stressControlledRatio, kMaxStressControlledTime, ratio));
        }
    }

    // Strain-controlled: the top platen at −ε̇ h0.
    const Real speed = -test.axialStrainRate * gauge.initialHeight();
    while (gauge.axialStrain(sim) < test.finalAxialStrain) {
        membrane.drive(sim, pressure, speed);
        sim.step();
        wear.afterStep(sim);
        maybeMeasure(false, "strain-controlled");
    }
    wear.flush(sim);
    maybeMeasure(true, "end");
    setCellMotion(sim, cell, 0, {});
}

} // namespace abrade
