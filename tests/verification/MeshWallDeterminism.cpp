/// Results with mesh walls do not depend on the number of threads (DESIGN.md example 7):
/// spheres and clumps thrown onto a bumpy triangulated floor whose vertices each move with
/// their own velocity, against a triangulated side wall and four planes, run with 1 and 2
/// threads, must give the same bodies, mesh contacts, vertex forces and figures to the bit.

#include "abrade/sim/Simulation.hpp"

#include "../unit/contact/MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

namespace abrade {
namespace {

constexpr int kLoneSpheres = 200, kClumps = 30, kSteps = 2000;
constexpr Real kCell = 12e-3; // lattice of 9 × 9 × 3 cells
constexpr int kN = 9, kLayers = 3;
const Real kSide = kN * kCell;

SimulationSettings sceneSettings(int threads) {
    SimulationSettings settings;
    settings.gravity = Vec3(0, 0, -9.81);
    settings.damping = 0.7;
    settings.threads = threads;
    return settings; // automatic time step, re-estimated from the contacts (mesh ones too)
}

Real floorHeight(Real x, Real y) {
    return 0.8e-3 * std::sin(x / 9e-3) * std::cos(y / 11e-3);
}

void addScene(Simulation& sim) {
    const MaterialId soft = sim.addMaterial(Material{"soft", 50e6, 0.25, 0.5, 2650, false});
    // Floor: 18 × 18 cells of 6 mm (648 triangles); every vertex its own velocity, sliding
    // in a shear field and heaving in a wave.
    const TriangleMesh floor = test::gridMesh(
        0, 18, 0, 18, kSide / 18, [](Real u, Real v) { return Vec3(u, v, floorHeight(u, v)); });
    const MeshId floorId = sim.addMesh(floor, soft);
    std::vector<Vec3> velocities;
    for (const Vec3& x : floor.vertices)
        velocities.emplace_back(0.05 * x.y() / kSide, -0.02 * x.x() / kSide,
                                0.01 * std::sin(x.x() / 10e-3));
    sim.setMeshVertexVelocities(floorId, velocities);
    // Side wall x = kSide as a flat triangulated patch facing −x, at rest.
    sim.addMesh(test::gridMesh(0, 9, 0, 6, kCell, [](Real u, Real v) { return Vec3(kSide, u, v); }),
                soft);
    sim.addPlane(Vec3::Zero(), Vec3::UnitX(), soft);
    sim.addPlane(Vec3::Zero(), Vec3::UnitY(), soft);
    sim.addPlane(Vec3(0, kSide, 0), -Vec3::UnitY(), soft);
    sim.addPlane(Vec3(0, 0, 0.1), -Vec3::UnitZ(), soft);

    std::mt19937_64 random(20240612);
    std::uniform_real_distribution<Real> unit(-1, 1);
    auto randomVec = [&](Real scale) -> Vec3 {
        return Vec3(unit(random), unit(random), unit(random)) * scale;
    };
    const Real r = 3.5e-3, a = 2.5e-3, b = 1.5e-3;
    const Real memberMass = 2650 * (4.0 / 3.0) * std::numbers::pi * r * r * r;
    int clumps = 0, lone = 0;
    for (int cell = 0; clumps < kClumps || lone < kLoneSpheres; ++cell) {
        const int i = cell % kN, j = (cell / kN) % kN, k = cell / (kN * kN);
        ASSERT_LT(k, kLayers) << "the lattice is full";
        // The first layer 0.9 mm above z = 0, so touching the floor's highest bumps (0.8 mm)
        // from the start; thrown down at 0.5 m/s on average.
        const Vec3 centre =
            Vec3(i + 0.5, j + 0.5, k) * kCell + Vec3(0, 0, 6.7e-3) + randomVec(0.2e-3);
        const Vec3 velocity = Vec3(0, 0, -0.5) + randomVec(0.5);
        const bool clumpCell = (i + 2 * j + 3 * k) % 7 == 0;
        if (clumpCell && clumps < kClumps) {
            BodyDescription d;
            d.members = {
                {Vec3(a, 0, 0), r}, {Vec3(-a, 0, 0), r}, {Vec3(0, b, 0), r}, {Vec3(0, -b, 0), r}};
            const Real own = 0.4 * memberMass * r * r;
            d.mass = 4 * memberMass;
            d.principalInertia =
                Vec3(2 * memberMass * b * b + 4 * own, 2 * memberMass * a * a + 4 * own,
                     2 * memberMass * (a * a + b * b) + 4 * own);
            d.position = centre;
            d.orientation = Quat(unit(random), unit(random), unit(random), unit(random));
            d.velocity = velocity;
            d.angularVelocity = randomVec(100.0);
            d.material = soft;
            sim.addBody(d);
            ++clumps;
        } else if (!clumpCell && lone < kLoneSpheres) {
            sim.addSphere(centre, 5.8e-3 + 0.15e-3 * unit(random), soft, velocity);
            ++lone;
        }
    }
}

template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// Every number of the mesh contacts of a step, in group order (MeshWallContact has padding,
/// so it is not compared as raw bytes).
std::vector<Real> flatten(const MeshContactList& list) {
    std::vector<Real> out;
    for (std::int32_t g = 0; g < list.groupCount(); ++g) {
        out.push_back(Real(list.groupKeys()[std::size_t(g)]));
        for (const std::int32_t t : list.candidates(g))
            out.push_back(Real(t));
        for (const MeshWallContact& c : list.contacts(g)) {
            for (const Vec3* v : {&c.normal, &c.barycentric, &c.force, &c.history.shearForce})
                out.insert(out.end(), v->data(), v->data() + 3);
            out.insert(out.end(),
                       {c.history.slidingDistance, c.history.frictionalWork, c.output.normalForce,
                        c.output.sliding, c.output.overlap, Real(c.triangle)});
        }
        const MeshContactList::Accumulator& load = list.load(g);
        out.insert(out.end(), load.force.data(), load.force.data() + 3);
        out.insert(out.end(), load.torque.data(), load.torque.data() + 3);
    }
    return out;
}

struct RunRecord {
    std::vector<SimulationStats> series;
    std::size_t mostMeshContacts = 0, mostGroups = 0, mostSideWallContacts = 0;
    int mostContactsPerGroup = 0, mostChunksWithContacts = 0;
};

RunRecord run(Simulation& sim) {
    RunRecord r;
    for (int i = 0; i < kSteps; ++i) {
        sim.step();
        r.series.push_back(sim.stats());
        const MeshContactList& list = sim.meshContacts();
        r.mostMeshContacts = std::max(r.mostMeshContacts, list.contactCount());
        r.mostGroups = std::max(r.mostGroups, std::size_t(list.groupCount()));
        std::size_t side = 0;
        int chunks = 0;
        for (std::int32_t c = 0; c < list.chunkCount(); ++c) {
            bool any = false;
            for (std::int32_t g = list.chunkBegin(c); g < list.chunkEnd(c); ++g) {
                const int n = int(list.contacts(g).size());
                r.mostContactsPerGroup = std::max(r.mostContactsPerGroup, n);
                if (list.mesh(g) == 1) side += std::size_t(n);
                any |= n > 0;
            }
            chunks += any;
        }
        r.mostSideWallContacts = std::max(r.mostSideWallContacts, side);
        r.mostChunksWithContacts = std::max(r.mostChunksWithContacts, chunks);
    }
    return r;
}

TEST(MeshWallDeterminism, OneAndTwoThreadsGiveTheSameBits) {
    ASSERT_GE(omp_get_thread_limit(), 2);
    Simulation one(sceneSettings(1)), two(sceneSettings(2));
    addScene(one);
    const RunRecord runOne = run(one);
    addScene(two);
    const RunRecord runTwo = run(two);

    // The run must exercise what could differ: many mesh contacts in several chunks, spheres
    // with two contacts on one mesh, two meshes, and list rebuilds.
    EXPECT_GT(runOne.mostMeshContacts, 40u);
    EXPECT_GE(runOne.mostChunksWithContacts, 2);
    EXPECT_GE(runOne.mostContactsPerGroup, 2);
    EXPECT_GT(runOne.mostSideWallContacts, 0u);
    EXPECT_GT(one.buildCount(), 10);

    EXPECT_EQ(one.buildCount(), two.buildCount());
    const Real dtOne = one.timeStep(), dtTwo = two.timeStep();
    EXPECT_EQ(std::memcmp(&dtOne, &dtTwo, sizeof(Real)), 0);
    const BodyStore& a = one.bodies();
    const BodyStore& b = two.bodies();
    EXPECT_TRUE(sameBits(a.position, b.position));
    EXPECT_TRUE(sameBits(a.velocity, b.velocity));
    EXPECT_TRUE(sameBits(a.orientation, b.orientation));
    EXPECT_TRUE(sameBits(a.angularVelocity, b.angularVelocity));
    EXPECT_TRUE(sameBits(a.angularMomentum, b.angularMomentum));
    EXPECT_TRUE(sameBits(a.contactForce, b.contactForce));
    EXPECT_TRUE(sameBits(a.contactTorque, b.contactTorque));
    for (MeshId m = 0; m < 2; ++m) {
        const MeshWall& wa = one.meshes()[std::size_t(m)];
        const MeshWall& wb = two.meshes()[std::size_t(m)];
        EXPECT_TRUE(sameBits(wa.mesh.vertices, wb.mesh.vertices)) << "mesh " << m;
        EXPECT_TRUE(sameBits(wa.vertexForces, wb.vertexForces)) << "mesh " << m;
        EXPECT_EQ(std::memcmp(wa.force.data(), wb.force.data(), sizeof(Vec3)), 0);
    }
    EXPECT_TRUE(sameBits(flatten(one.meshContacts()), flatten(two.meshContacts())));
    EXPECT_TRUE(sameBits(one.wallContacts().history, two.wallContacts().history));
    static_assert(sizeof(SimulationStats) == 6 * 8);
    EXPECT_TRUE(sameBits(runOne.series, runTwo.series));
    std::printf("mesh determinism: %d steps, dt %.3g s, %lld builds, up to %zu mesh contacts "
                "(%zu on the side wall) in %zu groups, %d chunks, (%d in one group): identical "
                "bits with 1 and 2 threads\n",
                kSteps, one.timeStep(), static_cast<long long>(one.buildCount()),
                runOne.mostMeshContacts, runOne.mostSideWallContacts, runOne.mostGroups,
                runOne.mostChunksWithContacts, runOne.mostContactsPerGroup);
}

} // namespace
} // namespace abrade
