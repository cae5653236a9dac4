#include "TestScenes.hpp"

#include "../unit/contact/MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace abrade::test {
namespace {

constexpr Real kCell = 12e-3;

Real floorHeight(Real x, Real y) {
    return 0.8e-3 * std::sin(x / 9e-3) * std::cos(y / 11e-3);
}

} // namespace

BodyDescription fourSphereClump(MaterialId material) {
    const Real r = 3.5e-3, a = 2.5e-3, b = 1.5e-3;
    const Real memberMass = 2650 * (4.0 / 3.0) * std::numbers::pi * r * r * r;
    BodyDescription d;
    d.members = {{Vec3(a, 0, 0), r}, {Vec3(-a, 0, 0), r}, {Vec3(0, b, 0), r}, {Vec3(0, -b, 0), r}};
    // Sums over the members (their overlaps counted twice: any positive moments will do).
    const Real own = 0.4 * memberMass * r * r;
    d.mass = 4 * memberMass;
    d.principalInertia = Vec3(2 * memberMass * b * b + 4 * own, 2 * memberMass * a * a + 4 * own,
                              2 * memberMass * (a * a + b * b) + 4 * own);
    d.material = material;
    return d;
}

SimulationSettings floorSceneSettings(int threads) {
    SimulationSettings settings;
    settings.gravity = Vec3(0, 0, -9.81);
    settings.damping = 0.7;
    settings.threads = threads;
    return settings; // automatic time step, re-estimated from the contacts (mesh ones too)
}

void addFloorScene(Simulation& sim, const FloorScene& scene) {
    const int n = scene.cellsPerSide;
    const Real side = n * kCell;
    const MaterialId soft = sim.addMaterial(Material{"soft", 50e6, 0.25, 0.5, 2650, false});
    // Floor: 2n × 2n cells of 6 mm; every vertex its own velocity, sliding in a shear field
    // and heaving in a wave.
    const TriangleMesh floor = gridMesh(0, 2 * n, 0, 2 * n, side / (2 * n), [](Real u, Real v) {
        return Vec3(u, v, floorHeight(u, v));
    });
    const MeshId floorId = sim.addMesh(floor, soft);
    std::vector<Vec3> velocities;
    for (const Vec3& x : floor.vertices)
        velocities.emplace_back(0.05 * x.y() / side, -0.02 * x.x() / side,
                                0.01 * std::sin(x.x() / 10e-3));
    sim.setMeshVertexVelocities(floorId, velocities);
    // Side wall x = side as a flat triangulated patch facing −x, at rest.
    sim.addMesh(gridMesh(0, n, 0, 6, kCell, [side](Real u, Real v) { return Vec3(side, u, v); }),
                soft);
    const PlaneId pusher = sim.addPlane(Vec3::Zero(), Vec3::UnitX(), soft);
    sim.addPlane(Vec3::Zero(), Vec3::UnitY(), soft);
    sim.addPlane(Vec3(0, side, 0), -Vec3::UnitY(), soft);
    sim.addPlane(Vec3(0, 0, 0.1), -Vec3::UnitZ(), soft);
    if (scene.pushVelocity != 0) sim.setPlaneVelocity(pusher, Vec3(scene.pushVelocity, 0, 0));

    std::mt19937_64 random(20240612);
    std::uniform_real_distribution<Real> unit(-1, 1);
    auto randomVec = [&](Real scale) -> Vec3 {
        return Vec3(unit(random), unit(random), unit(random)) * scale;
    };
    auto addClump = [&](const Vec3& centre, const Vec3& velocity) {
        BodyDescription d = fourSphereClump(soft);
        d.position = centre;
        d.orientation = Quat(unit(random), unit(random), unit(random), unit(random));
        d.velocity = velocity;
        d.angularVelocity = randomVec(100.0);
        sim.addBody(d);
    };
    int clumps = 0, lone = 0;
    for (int cell = 0; clumps < scene.clumps || lone < scene.loneSpheres; ++cell) {
        const int i = cell % n, j = (cell / n) % n, k = cell / (n * n);
        ASSERT_LT(k, scene.layers) << "the lattice is full";
        // The first layer 0.9 mm above z = 0, so touching the floor's highest bumps (0.8 mm)
        // from the start; thrown down at 0.5 m/s on average.
        const Vec3 centre =
            Vec3(i + 0.5, j + 0.5, k) * kCell + Vec3(0, 0, 6.7e-3) + randomVec(0.2e-3);
        const Vec3 velocity = Vec3(0, 0, -0.5) + randomVec(0.5);
        const bool clumpCell = (i + 2 * j + 3 * k) % 7 == 0;
        if (clumpCell && clumps < scene.clumps) {
            addClump(centre, velocity);
            ++clumps;
        } else if (!clumpCell && lone < scene.loneSpheres) {
            sim.addSphere(centre, 5.8e-3 + 0.15e-3 * unit(random), soft, velocity);
            ++lone;
        }
    }
    // 60 mm above the floor and 40 mm below the lid: no candidate contact for a long time.
    if (scene.idleClump) addClump(Vec3(0.5 * side, 0.5 * side, 0.06), Vec3::Zero());
}

} // namespace abrade::test
