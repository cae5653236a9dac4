#include "abrade/lab/BoxDrop.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/core/SeededRandom.hpp"
#include "abrade/lab/MaterialConversion.hpp"
#include "abrade/shape/ClumpTemplate.hpp"
#include "abrade/sim/ClumpPlacement.hpp"

#include <fmt/core.h>

#include <cmath>
#include <thread>

namespace abrade {

namespace {

SimulationSettings settingsOf(const SimulationConfig& c) {
    SimulationSettings s;
    s.gravity = c.gravity;
    s.damping = c.damping;
    s.skin = c.skin;
    s.fixedTimeStep = c.fixedTimeStep;
    if (!c.fixedTimeStep) s.safetyFactor = c.safetyFactor;
    s.threads = c.threads ? *c.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    return s;
}

} // namespace

std::unique_ptr<Simulation> buildBoxDrop(const ExperimentConfig& config,
                                         const std::string& sourceName) {
    auto sim = std::make_unique<Simulation>(settingsOf(config.simulation));
    for (const MaterialConfig& m : config.materials)
        sim->addMaterial(toMaterial(m));

    const ParticlesConfig& p = config.particles;
    const TemplateFit fit = makeClumpTemplate(p.spheres);
    const Vec3 size = config.box.size;
    // Lattice cells hold the largest clump in any orientation.
    const Real cell = 2 * fit.shape.boundingRadius * p.scaleMax * 1.02;
    const long nx = long(size.x() / cell), ny = long(size.y() / cell), nz = long(size.z() / cell);
    if (nx * ny * nz < p.count)
        throw InputError(fmt::format(
            "{}: key 'box.size': expected a box that holds particles.count = {} clumps of "
            "bounding diameter {:.4g} m on the placement lattice, found room for {}",
            sourceName, p.count, cell, std::max(0L, nx * ny * nz)));

    // Our own distributions on a fixed engine: the same seed gives the same sample with any
    // standard library.
    SeededRandom rng(config.simulation.seed);
    const Real density = config.materials[p.material].elastic->density;
    for (std::int32_t i = 0; i < p.count; ++i) {
        const long ix = i % nx, iy = (i / nx) % ny, iz = i / (nx * ny);
        const Vec3 centre((ix + 0.5) * cell, (iy + 0.5) * cell, (iz + 0.5) * cell);
        const Real s = p.scaleMin == p.scaleMax ? p.scaleMin : rng.uniform(p.scaleMin, p.scaleMax);
        sim->addBody(placeClump(scaled(fit.shape, s), density, centre,
                                rng.rotation() * fit.bodyToInput, p.material));
    }
    const MaterialId wall = config.box.material;
    sim->addPlane(Vec3::Zero(), Vec3(0, 0, 1), wall);
    sim->addPlane(Vec3::Zero(), Vec3(1, 0, 0), wall);
    sim->addPlane(Vec3(size.x(), 0, 0), Vec3(-1, 0, 0), wall);
    sim->addPlane(Vec3::Zero(), Vec3(0, 1, 0), wall);
    sim->addPlane(Vec3(0, size.y(), 0), Vec3(0, -1, 0), wall);
    return sim;
}

} // namespace abrade
