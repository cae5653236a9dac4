/// `abrade bench CASE --state FILE --steps N --threads T`: the benchmark cases of
/// shared/bench/README.md (B1, B1d, B2), same initial states and physics as the peers, and
/// case `checkpoint`: the engine of any abrade checkpoint (a sample, a stage, a test midway)
/// run on from its state, walls at their last velocities (servos are not part of the engine).
/// Prints one JSON line; only the time-stepping loop is timed.

#include "Commands.hpp"
#include "OptionChecks.hpp"

#include "abrade/core/SpatialOrder.hpp"
#include "abrade/io/BenchState.hpp"
#include "abrade/io/CheckpointReader.hpp"
#include "abrade/shape/ClumpTemplate.hpp"
#include "abrade/sim/ClumpPlacement.hpp"
#include "abrade/sim/Simulation.hpp"

#include <fmt/core.h>

#include <chrono>
#include <string>

namespace abrade::app {

namespace {

// The physics common to all cases (shared/bench/README.md).
constexpr Real kShearModulus = 28e9, kPoisson = 0.25, kFriction = 0.5, kDensity = 2650;
constexpr Real kTimeStep = 8.4e-7, kDamping = 0.7, kGravity = 9.81;

struct BenchOptions {
    std::string caseName;
    std::string statePath;
    long steps = 0;
    int threads = 1;
    double skin = 0; ///< 0: the engine default (SimulationSettings::skin), or the checkpoint's
};

SimulationSettings benchSettings(const BenchOptions& o) {
    SimulationSettings s;
    s.gravity = Vec3(0, 0, -kGravity);
    s.damping = kDamping;
    s.fixedTimeStep = kTimeStep;
    s.threads = o.threads;
    s.skin = o.skin;
    return s;
}

// Floor z = 0 and side walls x = 0, x = L, y = 0, y = L, all of the particle material.
void addBox(Simulation& sim, Real side, MaterialId material) {
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), material);
    sim.addPlane(Vec3::Zero(), Vec3(1, 0, 0), material);
    sim.addPlane(Vec3(side, 0, 0), Vec3(-1, 0, 0), material);
    sim.addPlane(Vec3::Zero(), Vec3(0, 1, 0), material);
    sim.addPlane(Vec3(0, side, 0), Vec3(0, -1, 0), material);
}

// The bodies are numbered along bisectionOrder, not in the files' lattice order: z-layer by
// z-layer, which puts the boundary between two threads' ranges across the packing's largest
// section (docs/performance.md, "A numbering that follows space"). The same bodies, so the
// same physics; the sums over a sphere's contacts are taken in another order.
void addSpheres(Simulation& sim, const BenchOptions& o, MaterialId material) {
    const SphereState state = readSphereState(o.statePath);
    for (const std::int32_t i : bisectionOrder(state.centres))
        sim.addSphere(state.centres[std::size_t(i)], state.radii[std::size_t(i)], material);
    addBox(sim, state.boxSide, material);
}

void addClumps(Simulation& sim, const BenchOptions& o, MaterialId material) {
    const ClumpState state = readClumpState(o.statePath);
    std::vector<Sphere> members;
    for (std::size_t k = 0; k < state.templateCentres.size(); ++k)
        members.push_back(Sphere{state.templateCentres[k], state.templateRadii[k]});
    const TemplateFit fit = makeClumpTemplate(members);
    for (const std::int32_t i : bisectionOrder(state.positions)) {
        const std::size_t c = std::size_t(i);
        // The file places the template's own frame; the body frame sits inside it.
        const Real s = state.scales[c];
        const Quat& q = state.orientations[c];
        const Vec3 centroid = state.positions[c] + s * (q * fit.centroid);
        sim.addBody(
            placeClump(scaled(fit.shape, s), kDensity, centroid, q * fit.bodyToInput, material));
    }
    addBox(sim, state.boxSide, material);
}

Simulation benchSimulation(const BenchOptions& o) {
    if (o.caseName == "checkpoint") {
        Simulation sim = Simulation::restore(CheckpointReader(o.statePath), o.threads);
        if (o.skin > 0) sim.setSkin(o.skin);
        return sim;
    }
    Simulation sim(benchSettings(o));
    const MaterialId granite =
        sim.addMaterial(Material{"granite", kShearModulus, kPoisson, kFriction, kDensity, false});
    if (o.caseName == "b2")
        addClumps(sim, o, granite);
    else
        addSpheres(sim, o, granite);
    return sim;
}

void runBench(const BenchOptions& o) {
    Simulation sim = benchSimulation(o);
    sim.timeStep(); // set-up (first contact build) is not timed

    const auto start = std::chrono::steady_clock::now();
    sim.run(o.steps);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const SimulationStats st = sim.stats();
    Real meanZ = 0;
    for (const Vec3& x : sim.bodies().position)
        meanZ += x.z();
    meanZ /= Real(sim.bodies().size());
    const double bodies = double(sim.bodies().size());
    fmt::print("{{\"case\": \"{}\", \"n_bodies\": {}, \"n_spheres\": {}, \"threads\": {}, "
               "\"steps\": {}, \"wall_s\": {:.4f}, \"steps_per_s\": {:.1f}, "
               "\"particle_steps_per_s\": {:.4g}, \"contacts\": {}, \"wall_contacts\": {}, "
               "\"mean_z\": {:.7g}, \"builds\": {}, \"partial_builds\": {}, \"candidates\": {}, "
               "\"skin\": {:.4g}, "
               "\"time_step\": {:.4g}, \"critical_time_step\": {:.4g}}}\n",
               o.caseName, sim.bodies().size(), sim.spheres().size(), o.threads, o.steps, wall,
               double(o.steps) / wall, bodies * double(o.steps) / wall, st.sphereContacts,
               st.wallContacts, meanZ, sim.buildCount(), sim.partialBuildCount(),
               sim.sphereContacts().size(), sim.settings().skin, sim.currentTimeStep(),
               sim.criticalTimeStep());
}

} // namespace

void registerBenchCommand(CLI::App& app) {
    auto options = std::make_shared<BenchOptions>();
    CLI::App* cmd = app.add_subcommand("bench", "Run a benchmark case of shared/bench");
    cmd->add_option("case", options->caseName, "b1, b1d, b2, or checkpoint (any abrade .ckpt)")
        ->required()
        ->check(CLI::IsMember({"b1", "b1d", "b2", "checkpoint"}));
    cmd->add_option("--state", options->statePath,
                    "initial state file (.txt or .txt.gz; a .ckpt for case checkpoint)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--steps", options->steps, "number of time steps")
        ->required()
        ->check(kPositive);
    cmd->add_option("--threads", options->threads, "OpenMP threads")->check(kPositive);
    cmd->add_option("--skin", options->skin,
                    "Verlet skin, m (default: the engine's, or the checkpoint's)")
        ->check(kPositive);
    cmd->callback([options] { runBench(*options); });
}

} // namespace abrade::app
