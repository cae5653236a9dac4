// Cost of mesh walls in a step, at the scale of the paper's triaxial sample: the 4320-facet
// membrane (0.3 m × 0.45 m) and clumps of 200 member spheres along its inside, with every
// clump touching it or within the skin. Two figures: a step without a contact-list build (the
// mesh narrow phase, law and vertex forces of every step) and a step that rebuilds (the
// membrane is jolted by one skin each step), whose difference is the cost of a build. The
// clumps are spread out so that they do not touch each other: the figures are mesh work,
// body integration and member placement only.

#include "abrade/sim/Simulation.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

namespace {

using namespace abrade;

constexpr Real kRadius = 0.15, kHeight = 0.45, kSkin = 0.5e-3;

TriangleMesh membrane() {
    constexpr int kAround = 48, kRows = 45;
    TriangleMesh mesh;
    for (int j = 0; j <= kRows; ++j)
        for (int i = 0; i < kAround; ++i) {
            const Real phi = 2 * std::numbers::pi * i / kAround;
            mesh.vertices.emplace_back(kRadius * std::cos(phi), kRadius * std::sin(phi),
                                       kHeight * j / kRows);
        }
    auto id = [](int i, int j) { return std::int32_t(j * kAround + i % kAround); };
    for (int j = 0; j < kRows; ++j)
        for (int i = 0; i < kAround; ++i) {
            mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return mesh;
}

// A clump of 200 spheres (radii 3–8 mm) within 20 mm of its centre; its members reach 28 mm.
BodyDescription clump(std::mt19937_64& random, MaterialId material) {
    std::uniform_real_distribution<Real> unit(-1, 1);
    BodyDescription d;
    while (d.members.size() < 200) {
        const Vec3 x(unit(random), unit(random), unit(random));
        if (x.norm() <= 1) d.members.push_back({20e-3 * x, 5.5e-3 + 2.5e-3 * unit(random)});
    }
    d.mass = 0.1;
    d.principalInertia = Vec3::Constant(2e-5);
    d.material = material;
    return d;
}

// 8 rings of 12 clumps (96 clumps, 19 200 spheres, 64 mm apart around and 50 mm up) whose outermost
// members press 0.1 mm into the membrane (the outermost member of each clump is turned to face it).
std::unique_ptr<Simulation> scene() {
    SimulationSettings settings;
    settings.fixedTimeStep = 1e-6;
    settings.skin = kSkin;
    auto sim = std::make_unique<Simulation>(settings);
    const MaterialId granite = sim->addMaterial(Material{"granite", 28e9, 0.25, 0.5, 2650, false});
    sim->addMesh(membrane(), granite);
    std::mt19937_64 random(1);
    for (int ring = 0; ring < 8; ++ring)
        for (int k = 0; k < 12; ++k) {
            BodyDescription d = clump(random, granite);
            // The member that reaches farthest, along +x of the body frame.
            Real reach = 0;
            Vec3 far = Vec3::UnitX();
            for (const Sphere& s : d.members)
                if (s.centre.norm() + s.radius > reach) {
                    reach = s.centre.norm() + s.radius;
                    far = s.centre.normalized();
                }
            const Real phi = 2 * std::numbers::pi * (k + 0.5 * (ring % 2)) / 12;
            const Vec3 out(std::cos(phi), std::sin(phi), 0);
            d.orientation = Quat::FromTwoVectors(far, out);
            d.position = (kRadius - reach + 0.1e-3) * out + Vec3(0, 0, 0.04 + 0.05 * ring);
            d.velocity = Vec3::Zero();
            sim->addBody(d);
            sim->setMotion(BodyId(ring * 12 + k), Motion::Fixed);
        }
    sim->step(); // prepares and builds
    return sim;
}

void StepWithoutBuild(benchmark::State& state) {
    const std::unique_ptr<Simulation> sim = scene();
    const std::int64_t builds = sim->buildCount();
    for (auto _ : state)
        sim->step();
    state.counters["builds"] = double(sim->buildCount() - builds);
    state.counters["meshContacts"] = double(sim->meshContacts().contactCount());
    state.counters["groups"] = double(sim->meshContacts().groupCount());
}
BENCHMARK(StepWithoutBuild)->Unit(benchmark::kMillisecond);

void StepWithBuild(benchmark::State& state) {
    const std::unique_ptr<Simulation> sim = scene();
    const std::size_t n = sim->meshVertices(0).size();
    // Just over a skin up, then back: every step moves the vertices a skin from the last build.
    const Real speed = 1.01 * kSkin / 1e-6;
    const std::vector<Vec3> out(n, Vec3(0, 0, speed)), back(n, Vec3(0, 0, -speed));
    const std::int64_t builds = sim->buildCount();
    bool forth = true;
    for (auto _ : state) {
        sim->setMeshVertexVelocities(0, forth ? out : back);
        forth = !forth;
        sim->step();
    }
    state.counters["buildsPerStep"] =
        double(sim->buildCount() - builds) / double(state.iterations());
    state.counters["candidates"] = [&] {
        std::size_t total = 0;
        for (std::int32_t g = 0; g < sim->meshContacts().groupCount(); ++g)
            total += sim->meshContacts().candidates(g).size();
        return double(total);
    }();
}
BENCHMARK(StepWithBuild)->Unit(benchmark::kMillisecond);

} // namespace
