/// Partial rebuilds of the contact lists (sim/PartialRebuild.cpp), of a few fast bodies'
/// lists or of the walls': no contact is missed, by spheres, planes or meshes, while the
/// other bodies and the walls keep moving; and the choice between them and a full build.

#include "../contact/MeshFixtures.hpp"
#include "abrade/contact/ClosestPointOnTriangle.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SimulationFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace abrade {
namespace partial_rebuild_test {

using test::fixedSkinAndStep;
using test::granite;

bool hasKey(const std::vector<std::uint64_t>& keys, std::uint64_t key) {
    return std::binary_search(keys.begin(), keys.end(), key);
}

// How far body i's members may have moved since its lists were last searched, written out
// from docs/engine.md ("Verlet skin") rather than taken from the engine.
Real displacementSinceSearch(const BodyStore& b, std::size_t i) {
    const Real turn = (b.orientationAtBuild[i].conjugate() * b.orientation[i]).vec().norm();
    return (b.position[i] - b.positionAtBuild[i]).norm() + b.reshapeSinceBuild[i] +
           2 * b.memberReach[i] * turn;
}

// A 4 × 3 × 2 lattice of spheres (r 10 mm) whose x-neighbours 0–1 and 2–3 close a 0.2 mm gap
// at 10 mm/s while every sphere swings ±0.1 mm across the clump's path (moving away from where
// it was searched and back), a floor and a vertical mesh creeping in at 8 mm/s, and a
// three-sphere clump shot through the lattice at 5 m/s, spinning at 60 rad/s, that grazes the
// lattice, the floor and the mesh on its way. After every step, every pair missing from the
// lists must be apart by more than the skin minus what its two sides may have moved since
// they were searched (the walls: since the last full build), which is what the build test
// relies on; so in particular every touching pair is a candidate.
TEST(PartialRebuild, AClumpShotThroughSwingingNeighboursAndCreepingWallsMissesNoContact) {
    constexpr Real kSkin = 1e-3, kDt = 1e-6, kCreep = 0.008, kTolerance = 1e-12;
    Simulation sim(fixedSkinAndStep(kSkin, kDt));
    const MaterialId m = sim.addMaterial(granite());
    std::vector<BodyId> lattice;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 2; ++k)
                lattice.push_back(sim.addSphere(Vec3(0.0202 * i, 0.025 * j, 0.025 * k), 0.01, m));
    auto moveLattice = [&](Real swing) {
        for (std::size_t n = 0; n < lattice.size(); ++n) {
            const Real closing = (n / 6) % 2 == 0 ? 0.005 : -0.005; // x index n / 6
            sim.setMotion(lattice[n], Motion::Prescribed, Vec3(closing, swing, 0));
        }
    };
    const PlaneId floor = sim.addPlane(Vec3(0, 0, -0.01416), Vec3(0, 0, 1), m);
    sim.setPlaneVelocity(floor, Vec3(0, 0, kCreep));
    // A flat grid turned into the plane y = −13.66 mm, facing +y.
    Mat3 toVertical;
    toVertical << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    const MeshId wall = sim.addMesh(
        test::transformed(test::flatGrid(-4, 14, -4, 4, 0.01), toVertical, Vec3(0, -0.01366, 0)),
        m);
    sim.setMeshVertexVelocities(
        wall, std::vector<Vec3>(sim.meshVertices(wall).size(), Vec3(0, kCreep, 0)));
    BodyDescription clump;
    clump.members = {Sphere{Vec3(0, 0, -0.006), 0.008}, Sphere{Vec3(0.02, 0, 0), 0.006},
                     Sphere{Vec3(-0.02, 0, 0), 0.006}};
    clump.mass = 0.01;
    clump.principalInertia = Vec3(2e-6, 3e-6, 4e-6);
    clump.position = Vec3(-0.03, 0.0125, 0);
    clump.material = m;
    const BodyId fast = sim.addBody(clump);
    sim.setMotion(fast, Motion::Prescribed, Vec3(5, 0, 0), Vec3(0, 0, 60));

    std::size_t latticeTouches = 0, fastTouches = 0, floorTouches = 0, meshTouches = 0;
    const std::size_t nSpheres = sim.spheres().size();
    std::vector<Real> moved(sim.bodies().size());
    for (int step = 0; step < 27000; ++step) {
        if (step % 5000 == 0) moveLattice(step % 10000 == 0 ? 0.02 : -0.02);
        sim.step();
        const SphereStore& spheres = sim.spheres();
        for (std::size_t i = 0; i < moved.size(); ++i)
            moved[i] = displacementSinceSearch(sim.bodies(), i);
        const std::vector<std::uint64_t>& pairs = sim.sphereContacts().keys;
        for (SphereId a = 0; a < SphereId(nSpheres); ++a)
            for (SphereId b = a + 1; b < SphereId(nSpheres); ++b) {
                const BodyId i = spheres.body[a], j = spheres.body[b];
                if (i == j) continue;
                const SphereGeometry &ga = spheres.geometry[a], &gb = spheres.geometry[b];
                const Real gap = (ga.position - gb.position).norm() - ga.radius - gb.radius;
                if (gap < 0) ++(j == fast ? fastTouches : latticeTouches);
                if (hasKey(pairs, pairKey(a, b))) continue;
                ASSERT_GT(gap, kSkin - moved[i] - moved[j] - kTolerance)
                    << "spheres " << a << ", " << b << " at step " << step;
            }
        const PlaneWall& plane = sim.planes()[std::size_t(floor)];
        const MeshWall& mesh = sim.meshes()[std::size_t(wall)];
        const std::vector<std::uint64_t>& planeKeys = sim.wallContacts().keys;
        const std::vector<std::uint64_t>& meshKeys = sim.meshContacts().groupKeys();
        for (SphereId s = 0; s < SphereId(nSpheres); ++s) {
            const SphereGeometry& g = spheres.geometry[s];
            const Real slack = kSkin - moved[std::size_t(spheres.body[s])] - kTolerance;
            const Real floorGap = plane.normal.dot(g.position - plane.point) - g.radius;
            if (floorGap < 0) ++floorTouches;
            if (!hasKey(planeKeys, pairKey(s, floor))) {
                ASSERT_GT(floorGap, slack - plane.travelSinceBuild)
                    << "sphere " << s << ", step " << step;
            }
            if (spheres.body[s] != fast) continue; // the lattice stays 3.5 mm off the mesh
            Real meshGap = std::numeric_limits<Real>::infinity();
            for (const auto& t : mesh.mesh.triangles) {
                const Vec3 p =
                    closestPointOnTriangle(g.position, mesh.mesh.vertices[std::size_t(t[0])],
                                           mesh.mesh.vertices[std::size_t(t[1])],
                                           mesh.mesh.vertices[std::size_t(t[2])])
                        .point;
                meshGap = std::min(meshGap, (p - g.position).norm() - g.radius);
            }
            if (meshGap < 0) ++meshTouches;
            if (!hasKey(meshKeys, pairKey(s, wall))) {
                ASSERT_GT(meshGap, slack - mesh.displacementSinceBuild)
                    << "sphere " << s << ", step " << step;
            }
        }
    }
    // Every kind of contact happened, and the lists of the lattice and the walls were never
    // rebuilt: the clump's alone were, about once per skin of its travel.
    EXPECT_GT(latticeTouches, 0u);
    EXPECT_GT(fastTouches, 0u);
    EXPECT_GT(floorTouches, 0u);
    EXPECT_GT(meshTouches, 0u);
    EXPECT_EQ(sim.buildCount(), 1);
    EXPECT_GE(sim.partialBuildCount(), 100);
}

// 17 spheres far away, so that a few fast bodies are a small part of all: their lists
// alone are rebuilt.
void addBystanders(Simulation& sim, MaterialId m) {
    for (int i = 0; i < 17; ++i)
        sim.addSphere(Vec3(1.0 + 0.1 * i, 1.0, 1.0), 0.01, m);
}

// Sphere J backs away by 0.4 mm from sphere F (gap 1.4 mm, skin 1 mm); then F comes 0.6 mm
// closer, which calls for a build, and F's list alone is rebuilt (J keeps 0.6 mm of skin);
// then J comes back 1.3 mm. The pair is 1.2 mm apart when F's list is searched: within the
// skin plus J's 0.4 mm since its own search, beyond the skin alone, so only the wider margin
// has it in the list when the two touch, before J's move calls for another build.
TEST(PartialRebuild, ANeighbourThatComesBackIsInTheFastBodysList) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-6));
    const MaterialId m = sim.addMaterial(granite());
    const BodyId f = sim.addSphere(Vec3(0, 0, 0), 0.01, m);
    const BodyId j = sim.addSphere(Vec3(0.0214, 0, 0), 0.01, m);
    addBystanders(sim, m);
    sim.setMotion(f, Motion::Fixed);
    sim.setMotion(j, Motion::Prescribed, Vec3(1, 0, 0));
    sim.run(400); // J: 0.4 mm away
    sim.setMotion(j, Motion::Fixed);
    sim.setMotion(f, Motion::Prescribed, Vec3(1, 0, 0));
    sim.run(601); // F: 0.601 mm closer, a build called for
    ASSERT_EQ(sim.buildCount(), 1);
    ASSERT_EQ(sim.partialBuildCount(), 1);
    sim.setMotion(f, Motion::Fixed);
    sim.setMotion(j, Motion::Prescribed, Vec3(-1, 0, 0));
    sim.run(1300); // J: 1.3 mm back, overlapping F by 0.101 mm (0.1 mm at the last forces)
    EXPECT_EQ(sim.buildCount(), 1);
    EXPECT_EQ(sim.partialBuildCount(), 1);
    ASSERT_EQ(sim.sphereContacts().size(), 1u);
    EXPECT_NEAR(sim.sphereContacts().output[0].overlap, 0.100e-3, 1e-9);
}

// Sphere F (r 10 mm) 1.4 mm above a flat patch, with the bystanders; skin 1 mm, step 1 µs.
struct SphereAbovePatch {
    Simulation sim{fixedSkinAndStep(1e-3, 1e-6)};
    BodyId f = 0;
    MeshId patch = 0;
    SphereAbovePatch() {
        const MaterialId m = sim.addMaterial(granite());
        f = sim.addSphere(Vec3(0.05, 0.05, 0.0114), 0.01, m);
        addBystanders(sim, m);
        patch = sim.addMesh(test::flatGrid(0, 10, 0, 10, 0.01), m);
    }
    /// F and the patch move up at these speeds (m/s) for `steps` steps.
    void move(Real sphereSpeed, Real patchSpeed, int steps) {
        sim.setMotion(f, Motion::Prescribed, Vec3(0, 0, sphereSpeed));
        sim.setMeshVertexVelocities(
            patch, std::vector<Vec3>(sim.meshVertices(patch).size(), Vec3(0, 0, patchSpeed)));
        sim.run(steps);
    }
    /// The overlap of the one mesh contact, at the last step's forces (a step before its move).
    Real overlap() const { return sim.meshContacts().contacts(0)[0].output.overlap; }
};

// The same with a mesh for J: the patch backs away by 0.4 mm from F, F comes 0.601 mm closer
// and its lists alone are rebuilt, then the patch comes back 1.3 mm.
TEST(PartialRebuild, AMeshThatComesBackIsInTheFastBodysList) {
    SphereAbovePatch scene;
    scene.move(0, -1, 400);
    scene.move(-1, 0, 601);
    ASSERT_EQ(scene.sim.buildCount(), 1);
    ASSERT_EQ(scene.sim.partialBuildCount(), 1);
    scene.move(0, 1, 1300);
    EXPECT_EQ(scene.sim.buildCount(), 1);
    EXPECT_EQ(scene.sim.partialBuildCount(), 1);
    ASSERT_EQ(scene.sim.meshContacts().contactCount(), 1u);
    EXPECT_NEAR(scene.overlap(), 0.100e-3, 1e-9);
}

// F backs away by 0.4 mm from the patch; then the patch comes 0.601 mm closer, which calls for
// a build: the walls' lists alone are rebuilt, F keeping its own; then F comes back 1.3 mm.
// The patch is 1.199 mm from F when its list is searched: within the skin plus F's 0.4 mm
// since its own search, beyond the skin alone.
TEST(PartialRebuild, ABodyThatComesBackIsInTheWallsNewLists) {
    SphereAbovePatch scene;
    scene.move(1, 0, 400);
    scene.move(0, 1, 601);
    ASSERT_EQ(scene.sim.buildCount(), 1);
    ASSERT_EQ(scene.sim.partialBuildCount(), 1);
    EXPECT_EQ(scene.sim.meshes()[std::size_t(scene.patch)].displacementSinceBuild, 0);
    const BodyStore& bodies = scene.sim.bodies();
    EXPECT_NEAR(bodies.position[scene.f].z() - bodies.positionAtBuild[scene.f].z(), 0.4e-3,
                1e-12); // F keeps its lists
    scene.move(-1, 0, 1300);
    EXPECT_EQ(scene.sim.buildCount(), 1);
    EXPECT_EQ(scene.sim.partialBuildCount(), 1);
    ASSERT_EQ(scene.sim.meshContacts().contactCount(), 1u);
    EXPECT_NEAR(scene.overlap(), 0.100e-3, 1e-9);
}

// 20 spheres. One mover: its list alone, after a whole skin (9 or 10 in 10 mm). Two together: both
// at once, after half a skin each (19 or 20), not one of them every quarter skin. All of them: full
// builds, after half a skin.
TEST(PartialRebuild, AFewFastBodiesAreRebuiltTogetherAndManyTakeAFullBuild) {
    const test::BuildCounts one = test::buildsWithMovers(20, 1);
    EXPECT_EQ(one.full, 0);
    EXPECT_GE(one.partial, 9);
    EXPECT_LE(one.partial, 10);
    const test::BuildCounts two = test::buildsWithMovers(20, 2);
    EXPECT_EQ(two.full, 0);
    EXPECT_GE(two.partial, 19);
    EXPECT_LE(two.partial, 20);
    const test::BuildCounts all = test::buildsWithMovers(20, 20);
    EXPECT_GE(all.full, 19);
    EXPECT_LE(all.full, 20);
    EXPECT_EQ(all.partial, 0);
}

} // namespace partial_rebuild_test
} // namespace abrade
