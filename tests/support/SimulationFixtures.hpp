#pragma once
/// Test helpers: the granite of the paper's ballast and the settings of small hand-made scenes.

#include "abrade/law/Material.hpp"
#include "abrade/sim/Simulation.hpp"
#include "abrade/sim/SimulationSettings.hpp"

#include <cstdint>

namespace abrade::test {

/// Granite as the paper gives it (G 28 GPa, ν 0.25, μ 0.5, 2650 kg/m³).
inline Material granite() {
    return Material{"granite", 28e9, 0.25, 0.5, 2650, false};
}

/// Settings with a fixed Verlet skin (m) and time step (s).
inline SimulationSettings fixedSkinAndStep(Real skin, Real dt) {
    SimulationSettings settings;
    settings.skin = skin;
    settings.fixedTimeStep = dt;
    return settings;
}

/// Full and partial contact-list builds.
struct BuildCounts {
    std::int64_t full = 0, partial = 0;
};

/// `spheres` lone spheres 1 m apart, of which the first `movers` move at 1 m/s (1 µm a step)
/// against a 1 mm skin: the builds of 10 000 steps after the first.
inline BuildCounts buildsWithMovers(int spheres, int movers) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-6));
    const MaterialId m = sim.addMaterial(granite());
    for (int i = 0; i < spheres; ++i) {
        const BodyId b = sim.addSphere(Vec3(i * 1.0, 0, 0), 0.01, m);
        if (i < movers) sim.setMotion(b, Motion::Prescribed, Vec3(0, 1, 0));
    }
    sim.step();
    const BuildCounts first{sim.buildCount(), sim.partialBuildCount()};
    sim.run(10000);
    return {sim.buildCount() - first.full, sim.partialBuildCount() - first.partial};
}

} // namespace abrade::test
