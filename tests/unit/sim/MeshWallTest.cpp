// Mesh walls in the Simulation: input checks, the broad phase against a brute-force search
// on the paper's 4320-triangle membrane, the Verlet test for moving vertices, and mesh
// contacts in the statistics and the time-step estimate.

#include "abrade/contact/ClosestPointOnTriangle.hpp"
#include "abrade/core/Error.hpp"
#include "abrade/sim/Simulation.hpp"

#include "abrade/shape/CylinderMesh.hpp"
#include "../contact/MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace abrade {
namespace mesh_wall_test {

const Material kGranite{"granite", 28e9, 0.25, 0.5, 2650, false};
constexpr Real kRadius = 10e-3;

SimulationSettings fixedStep() {
    SimulationSettings s;
    s.fixedTimeStep = 1e-6;
    return s;
}

TEST(MeshWall, AddMeshAndVertexVelocitiesRejectBadInput) {
    Simulation sim(fixedStep());
    const MaterialId granite = sim.addMaterial(kGranite);
    const TriangleMesh patch = test::flatGrid(0, 2, 0, 2, 0.01);
    EXPECT_THROW(sim.addMesh(patch, 1), std::invalid_argument);
    EXPECT_THROW(sim.addMesh(TriangleMesh{{Vec3::Zero()}, {}}, granite), std::invalid_argument);
    TriangleMesh badIndex = patch;
    badIndex.triangles[0][2] = 99;
    EXPECT_THROW(sim.addMesh(badIndex, granite), InputError);
    TriangleMesh notFinite = patch;
    notFinite.vertices[3].x() = std::numeric_limits<Real>::quiet_NaN();
    EXPECT_THROW(sim.addMesh(notFinite, granite), std::invalid_argument);

    const MeshId id = sim.addMesh(patch, granite);
    EXPECT_EQ(id, 0);
    EXPECT_EQ(sim.meshVertices(id).size(), patch.vertices.size());
    const std::vector<Vec3> tooFew(patch.vertices.size() - 1, Vec3::Zero());
    EXPECT_THROW(sim.setMeshVertexVelocities(id, tooFew), std::invalid_argument);
    EXPECT_THROW(sim.meshVertices(1), std::out_of_range);
}

// The mesh's largest vertex travel since its search, measured by each thread over the
// vertices it moves: the largest of all of them, whichever thread moved it (the fastest
// vertex lies in the second half, the second fastest in the first).
TEST(MeshWall, TheLargestVertexTravelIsMeasuredWhicheverThreadMovesTheVertex) {
    for (const int threads : {1, 2}) {
        SCOPED_TRACE(threads);
        SimulationSettings s = fixedStep();
        s.threads = threads;
        Simulation sim(s);
        const MaterialId granite = sim.addMaterial(kGranite);
        const TriangleMesh patch = test::flatGrid(0, 20, 0, 20, 0.1);
        sim.addMesh(patch, granite);
        const std::size_t n = patch.vertices.size();
        ASSERT_EQ(n, 441u); // enough for two threads to share them
        std::vector<Vec3> velocities(n);
        for (std::size_t v = 0; v < n; ++v)
            velocities[v] = Vec3(0.01 * std::sin(Real(v)), 0, 0.02);
        velocities[3 * n / 4] = Vec3(0.3, -0.4, 0);
        velocities[n / 4] = Vec3(0, 0.45, 0);
        sim.setMeshVertexVelocities(0, velocities);
        sim.run(50);
        const MeshWall& wall = sim.meshes()[0];
        Real largest = 0;
        for (std::size_t v = 0; v < n; ++v)
            largest =
                std::max(largest, (wall.mesh.vertices[v] - wall.verticesAtBuild[v]).squaredNorm());
        EXPECT_EQ(wall.displacementSinceBuild, std::sqrt(largest));
        // 50 steps of 1e-6 s at 0.5 m/s, the search's vertices the patch's own.
        EXPECT_NEAR(wall.displacementSinceBuild, 50 * 1e-6 * 0.5, 1e-15);
    }
}

TEST(MeshWall, VerticesMoveWithTheirOwnVelocities) {
    Simulation sim(fixedStep());
    const MaterialId granite = sim.addMaterial(kGranite);
    const TriangleMesh patch = test::flatGrid(0, 3, 0, 3, 0.01);
    sim.addMesh(patch, granite);
    std::vector<Vec3> velocities;
    for (std::size_t v = 0; v < patch.vertices.size(); ++v)
        velocities.emplace_back(0.1 * Real(v), -0.2, 0.05 * std::sin(Real(v)));
    sim.setMeshVertexVelocities(0, velocities);
    constexpr int kSteps = 100;
    sim.run(kSteps);
    for (std::size_t v = 0; v < patch.vertices.size(); ++v) {
        const Vec3 expected = patch.vertices[v] + kSteps * 1e-6 * velocities[v];
        // One rounding of a coordinate below 0.05 m per step.
        const Real roundoff = kSteps * std::numeric_limits<Real>::epsilon() * 0.05;
        EXPECT_LT((sim.meshVertices(0)[v] - expected).norm(), roundoff) << "vertex " << v;
    }
    EXPECT_EQ(sim.meshes()[0].vertexVelocities, velocities);
}

// Counts of a broad-phase check: spheres with candidates, and candidates.
struct BroadPhaseCounts {
    std::size_t spheresWithCandidates = 0, candidates = 0;
};

// Every sphere's candidate triangles of the mesh (the only one) are those within its radius
// + skin by the exact closest point, found by testing every triangle.
BroadPhaseCounts expectBruteForceCandidates(Simulation& sim, const TriangleMesh& mesh, Real skin) {
    const SphereStore& spheres = sim.spheres();
    const MeshContactList& list = sim.meshContacts();
    BroadPhaseCounts counts;
    for (std::size_t s = 0; s < spheres.size(); ++s) {
        const SphereGeometry& g = spheres.geometry[s];
        std::vector<std::int32_t> expected;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const auto& tri = mesh.triangles[t];
            const TriangleClosestPoint p = closestPointOnTriangle(
                g.position, mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
                mesh.vertices[std::size_t(tri[2])]);
            if ((g.position - p.point).norm() < g.radius + skin)
                expected.push_back(std::int32_t(t));
        }
        std::vector<std::int32_t> found;
        const SphereId id = SphereId(s);
        EXPECT_LE(list.endGroup(id) - list.firstGroup(id), 1); // one mesh: at most one group
        for (std::int32_t group = list.firstGroup(id); group < list.endGroup(id); ++group)
            found.assign(list.candidates(group).begin(), list.candidates(group).end());
        EXPECT_EQ(found, expected) << "sphere " << s;
        counts.candidates += found.size();
        counts.spheresWithCandidates += !found.empty();
    }
    return counts;
}

// A clump of seven spheres of radius 4 mm, a cross 12 mm across, at x with orientation q.
BodyDescription crossClump(const Vec3& x, const Quat& q, MaterialId material) {
    BodyDescription d;
    const Real r = 4e-3;
    d.members = {{Vec3::Zero(), r}};
    for (int k = 0; k < 3; ++k) {
        d.members.push_back({6e-3 * Vec3::Unit(k), r});
        d.members.push_back({-6e-3 * Vec3::Unit(k), r});
    }
    d.mass = 1e-3;
    d.principalInertia = Vec3::Constant(1e-8);
    d.position = x;
    d.orientation = q.normalized();
    d.material = material;
    return d;
}

// Spheres of lone bodies and of 7-sphere clumps scattered in a shell along the inside of the
// membrane (radius 0.15 m, 4320 triangles), some overlapping it, some beyond the skin.
TEST(MeshWall, BroadPhaseFindsEveryTriangleWithinTheSkinOfEverySphere) {
    SimulationSettings settings = fixedStep();
    settings.skin = 2e-3;
    Simulation sim(settings);
    const MaterialId granite = sim.addMaterial(kGranite);
    const TriangleMesh membrane = cylinderMesh(0.15, 0.45, 48, 45);
    ASSERT_EQ(membrane.triangles.size(), 4320u);
    sim.addMesh(membrane, granite);
    std::mt19937_64 random(99);
    std::uniform_real_distribution<Real> unit(0, 1);
    auto shellPoint = [&](Real inner, Real outer) {
        const Real angle = 2 * std::numbers::pi * unit(random);
        const Real radius = inner + (outer - inner) * unit(random);
        return Vec3(radius * std::cos(angle), radius * std::sin(angle), 0.45 * unit(random));
    };
    for (int i = 0; i < 300; ++i)
        sim.addSphere(shellPoint(0.135, 0.152), 3e-3 + 5e-3 * unit(random), granite);
    for (int i = 0; i < 100; ++i) {
        const Vec3 x = shellPoint(0.13, 0.148);
        sim.addBody(
            crossClump(x, Quat(unit(random), unit(random), unit(random), unit(random)), granite));
    }
    const auto start = std::chrono::steady_clock::now();
    sim.timeStep(); // prepares: the first contact-list build
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const BroadPhaseCounts counts = expectBruteForceCandidates(sim, membrane, settings.skin);
    EXPECT_GT(counts.spheresWithCandidates, 200u);
    EXPECT_GT(counts.candidates, 1000u);
    std::printf("membrane broad phase: %zu of %zu spheres near the membrane, %zu candidate "
                "triangles, all equal to the brute-force search; first build %.1f ms\n",
                counts.spheresWithCandidates, sim.spheres().size(), counts.candidates,
                seconds * 1e3);
}

TEST(MeshWall, BroadPhaseFindsEveryTriangleAtTheEdgesAndCornersOfABox) {
    // Clumps about the faces, edges and corners of a closed box, inside and out: the triangles
    // near a clump face several ways (or cancel out), so the filters' slab along their mean
    // normal and their side planes meet every case. A skin as wide as a member, so that many
    // triangles are near.
    SimulationSettings settings = fixedStep();
    settings.skin = 4e-3;
    Simulation sim(settings);
    const MaterialId granite = sim.addMaterial(kGranite);
    const Vec3 lo(-0.05, -0.04, -0.03), hi(0.05, 0.04, 0.03);
    const TriangleMesh box = test::boxMesh(lo, hi);
    sim.addMesh(box, granite);
    std::mt19937_64 random(7);
    std::uniform_real_distribution<Real> unit(0, 1);
    for (int i = 0; i < 200; ++i) {
        // Near a random point of the surface: each coordinate at its face, edge or corner with
        // a chance of one in three, else anywhere across the box.
        Vec3 x;
        for (int a = 0; a < 3; ++a) {
            const Real side = unit(random) < 0.5 ? lo[a] : hi[a];
            x[a] = unit(random) < 1.0 / 3 ? side : lo[a] + (hi[a] - lo[a]) * unit(random);
        }
        x += 0.02 * Vec3(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
        sim.addBody(
            crossClump(x, Quat(unit(random), unit(random), unit(random), unit(random)), granite));
    }
    sim.timeStep(); // prepares: the first contact-list build
    const BroadPhaseCounts counts = expectBruteForceCandidates(sim, box, settings.skin);
    EXPECT_GT(counts.spheresWithCandidates, 300u);
    EXPECT_GT(counts.candidates, 600u);
}

// A sphere held still while a wall approaches it from 5 skins away at 1 m/s and presses
// 0.1 mm into it: the sphere never moves, so only the wall's own motion can trigger the
// rebuilds that let the contact appear. Patch and plane must give the same force at every
// step.
TEST(MeshWall, AMovingMeshTriggersRebuildsLikeAMovingPlane) {
    constexpr Real kSpeed = 1;
    constexpr int kSteps = 5100;
    Simulation withPlane(fixedStep()), withPatch(fixedStep());
    const Vec3 centre(3e-3, 2e-3, kRadius + 5e-3); // 5 mm = 5 skins above z = 0
    const TriangleMesh patch = test::flatGrid(-4, 4, -4, 4, 8e-3);
    for (Simulation* sim : {&withPlane, &withPatch}) {
        const MaterialId granite = sim->addMaterial(kGranite);
        if (sim == &withPlane) {
            sim->addPlane(Vec3::Zero(), Vec3::UnitZ(), granite);
            sim->setPlaneVelocity(0, Vec3(0, 0, kSpeed));
        } else {
            sim->addMesh(patch, granite);
            sim->setMeshVertexVelocities(
                0, std::vector<Vec3>(patch.vertices.size(), Vec3(0, 0, kSpeed)));
        }
        const BodyId b = sim->addSphere(centre, kRadius, granite);
        sim->setMotion(b, Motion::Prescribed, Vec3::Zero());
    }
    Real worst = 0, largest = 0;
    int firstTouch = -1;
    for (int i = 0; i < kSteps; ++i) {
        withPlane.step();
        withPatch.step();
        const Vec3& fPlane = withPlane.bodies().contactForce[0];
        const Vec3& fPatch = withPatch.bodies().contactForce[0];
        if (firstTouch < 0 && fPatch.norm() > 0) firstTouch = i;
        worst = std::max(worst, (fPatch - fPlane).norm());
        largest = std::max(largest, fPlane.norm());
    }
    ASSERT_GT(largest, 0);
    // The wall reaches the sphere after 5 mm at 1 µm per step.
    EXPECT_NEAR(firstTouch, 5000, 1);
    EXPECT_GE(withPatch.buildCount(), 5);
    EXPECT_LT(worst, 1e-9 * largest);
    std::printf("approaching mesh: %lld builds, max |F_patch - F_plane| / max F = %.2e\n",
                static_cast<long long>(withPatch.buildCount()), worst / largest);
}

// A free sphere pressed 100 µm into a patch or a plane: one wall contact in both, the same
// unbalanced-force figures, and the same critical time step, which the contact makes
// smaller than the sphere alone gives (√(m/K) and √(I/K_rot) below the Rayleigh step).
TEST(MeshWall, MeshContactsCountAsWallContactsInStatsAndTimeStep) {
    const Vec3 centre(3e-3, 2e-3, kRadius - 1e-4);
    const TriangleMesh patch = test::flatGrid(-4, 4, -4, 4, 8e-3);
    SimulationStats stats[2];
    Real critical[2];
    for (int k = 0; k < 2; ++k) {
        Simulation sim(fixedStep());
        const MaterialId granite = sim.addMaterial(kGranite);
        if (k == 0)
            sim.addPlane(Vec3::Zero(), Vec3::UnitZ(), granite);
        else
            sim.addMesh(patch, granite);
        sim.addSphere(centre, kRadius, granite, Vec3(0.01, 0, 0));
        sim.step();
        stats[k] = sim.stats();
        critical[k] = sim.criticalTimeStep();
    }
    Simulation alone(fixedStep());
    alone.addSphere(centre, kRadius, alone.addMaterial(kGranite));
    const Real rayleigh = alone.criticalTimeStep();
    EXPECT_EQ(stats[1].wallContacts, 1u);
    EXPECT_EQ(stats[0].wallContacts, stats[1].wallContacts);
    EXPECT_EQ(stats[1].sphereContacts, 0u);
    EXPECT_GT(stats[1].meanUnbalancedRatio, 0.5);
    EXPECT_NEAR(stats[1].meanUnbalancedRatio, stats[0].meanUnbalancedRatio,
                1e-9 * stats[0].meanUnbalancedRatio);
    EXPECT_NEAR(critical[1], critical[0], 1e-9 * critical[0]);
    EXPECT_LT(critical[1], 0.9 * rayleigh);
}

} // namespace mesh_wall_test
} // namespace abrade
