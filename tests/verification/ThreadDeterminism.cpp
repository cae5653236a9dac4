/// Results do not depend on the number of threads (DESIGN.md example 7): a box of lone
/// spheres and clumps falling and colliding under gravity with local damping, run with 1
/// and 2 threads, must give the same state to the last bit.

#include "abrade/sim/Simulation.hpp"
#include "support/SameState.hpp"

#include "TestScenes.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace abrade {
namespace thread_determinism_test {

using test::sameBits;

constexpr int kLoneSpheres = 300, kClumps = 50, kSteps = 2000;
// Initial lattice: 392 cells of 12 mm for 350 bodies, centres jittered by up to ±0.2 mm
// per axis, in a box that fits the lattice exactly. Lone spheres have radii 5.9–6.2 mm
// and clumps reach 6 mm from their centre, so the packing starts slightly compressed
// (overlaps up to ~0.6 mm, 10% of a radius): it expands, collides and settles with many
// lasting contacts, and a sphere sums several contact forces every step.
constexpr Real kCell = 12e-3, kJitter = 0.2e-3;
constexpr int kNx = 7, kNy = 7, kNz = 8;

/// Settings that differ only in the thread count.
SimulationSettings sceneSettings(int threads) {
    SimulationSettings settings;
    settings.gravity = Vec3(0, 0, -9.81);
    settings.damping = 0.7;
    settings.threads = threads;
    // Automatic time step (0.2 of the critical one, re-estimated every 100 steps from the
    // contact state), so the estimate is covered too. A soft material (G = 50 MPa) makes
    // it about 1e-5 s, long enough for the bodies to cross their gaps within the run.
    return settings;
}

/// The same scene for every thread count: bodies on a jittered lattice with random
/// velocities (fixed seed) in a closed box of six planes.
void addScene(Simulation& sim) {
    const MaterialId soft = sim.addMaterial(Material{"soft", 50e6, 0.25, 0.5, 2650, false});
    const Vec3 low = Vec3::Zero(), high = Vec3(kNx, kNy, kNz) * kCell;
    for (int axis = 0; axis < 3; ++axis) {
        sim.addPlane(low, Vec3::Unit(axis), soft);
        sim.addPlane(high, -Vec3::Unit(axis), soft);
    }

    std::mt19937_64 random(20240611);
    std::uniform_real_distribution<Real> unit(-1, 1);
    auto randomVec = [&](Real scale) -> Vec3 {
        return Vec3(unit(random), unit(random), unit(random)) * scale;
    };
    int clumps = 0, lone = 0;
    for (int cell = 0; clumps < kClumps || lone < kLoneSpheres; ++cell) {
        const int i = cell % kNx, j = (cell / kNx) % kNy, k = cell / (kNx * kNy);
        ASSERT_LT(k, kNz) << "the lattice is full";
        const Vec3 centre = Vec3(i + 0.5, j + 0.5, k + 0.5) * kCell + randomVec(kJitter);
        // Face neighbours differ by 1, 2 or 3 in i + 2j + 3k: clumps are spread out.
        const bool clumpCell = (i + 2 * j + 3 * k) % 7 == 0;
        if (clumpCell && clumps < kClumps) {
            BodyDescription d = test::fourSphereClump(soft);
            d.position = centre;
            d.orientation = Quat(unit(random), unit(random), unit(random), unit(random));
            d.velocity = randomVec(1.0);
            d.angularVelocity = randomVec(100.0);
            sim.addBody(d);
            ++clumps;
        } else if (!clumpCell && lone < kLoneSpheres) {
            sim.addSphere(centre, 6.05e-3 + 0.15e-3 * unit(random), soft, randomVec(1.0));
            ++lone;
        }
    }
}

/// First index where two arrays of vectors differ, for the failure message.
template <class T> std::size_t firstDifference(const std::vector<T>& a, const std::vector<T>& b) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (!sameBits(a[i], b[i])) return i;
    return std::min(a.size(), b.size());
}

/// Runs the scene and returns the figures of every step.
std::vector<SimulationStats> run(Simulation& sim) {
    std::vector<SimulationStats> series;
    for (int i = 0; i < kSteps; ++i) {
        sim.step();
        series.push_back(sim.stats());
    }
    return series;
}

TEST(ThreadDeterminism, OneAndTwoThreadsGiveTheSameBits) {
    ASSERT_GE(omp_get_thread_limit(), 2);
    // One run after the other: interleaving them step by step would leave the second
    // thread of the two-thread team spinning while the serial run works.
    Simulation one(sceneSettings(1)), two(sceneSettings(2));
    addScene(one);
    const std::vector<SimulationStats> seriesOne = run(one);
    addScene(two);
    const std::vector<SimulationStats> seriesTwo = run(two);
    std::size_t mostSphereContacts = 0, mostWallContacts = 0;
    for (const SimulationStats& s : seriesOne) {
        mostSphereContacts = std::max(mostSphereContacts, s.sphereContacts);
        mostWallContacts = std::max(mostWallContacts, s.wallContacts);
    }
    // The run must exercise what could differ: many contacts, walls, and list rebuilds.
    EXPECT_GT(mostSphereContacts, 100u);
    EXPECT_GT(mostWallContacts, 20u);
    EXPECT_GT(one.buildCount(), 10);

    test::expectSameState(one, two, "1 and 2 threads");
    const BodyStore& a = one.bodies();
    const BodyStore& b = two.bodies();
    EXPECT_TRUE(sameBits(a.position, b.position))
        << "first body differing: " << firstDifference(a.position, b.position);
    EXPECT_TRUE(sameBits(a.velocity, b.velocity))
        << "first body differing: " << firstDifference(a.velocity, b.velocity);

    // The figures of every step (time, kinetic energy, contact counts, unbalanced force):
    // SimulationStats is six 8-byte fields, no padding, so memcmp compares the values.
    EXPECT_TRUE(sameBits(seriesOne, seriesTwo))
        << "first step differing: " << firstDifference(seriesOne, seriesTwo);
    const SimulationStats& sa = seriesOne.back();
    std::printf("determinism: %d steps, dt %.3g s, %lld builds, up to %zu sphere and %zu wall "
                "contacts, KE %.6g J: identical bits with 1 and 2 threads\n",
                kSteps, one.timeStep(), static_cast<long long>(one.buildCount()),
                mostSphereContacts, mostWallContacts, sa.kineticEnergy);
}

} // namespace thread_determinism_test
} // namespace abrade
