/// The clearance of a (sphere, mesh) group (MeshContactList::clearance): its gap at the search,
/// and the steps whose narrow phase it skips. A group must never be skipped while its sphere
/// touches the mesh: checked step by step against the gap measured from the positions, for a
/// sphere and a mesh closing in on each other and for a spinning clump whose end swings down.

#include "../contact/MeshFixtures.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SimulationFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace abrade {
namespace mesh_clearance_test {

using test::fixedSkinAndStep;
using test::granite;

constexpr Real kRadius = 0.01;

// The least gap between the spheres of the simulation and the plane z = zPatch, m.
Real gapToPatch(Simulation& sim, Real zPatch) {
    const SphereStore& spheres = sim.spheres();
    Real gap = std::numeric_limits<Real>::infinity();
    for (const SphereGeometry& g : spheres.geometry)
        gap = std::min(gap, g.position.z() - g.radius - zPatch);
    return gap;
}

TEST(MeshClearance, IsTheGapAtTheSearch) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-6));
    const MaterialId m = sim.addMaterial(granite());
    sim.addSphere(Vec3(0.05, 0.05, kRadius + 0.6e-3), kRadius, m);
    sim.addMesh(test::flatGrid(0, 10, 0, 10, 0.01), m);
    sim.step();
    const MeshContactList& groups = sim.meshContacts();
    ASSERT_EQ(groups.groupCount(), 1);
    // Less the roundoff allowance, 1e-10 of the coordinates (about 1e-11 m here).
    EXPECT_NEAR(groups.clearance(0), 0.6e-3, 1e-10);
    EXPECT_LT(groups.clearance(0), 0.6e-3);
}

// The sphere comes down at 1 m/s and the patch up at 0.5 m/s from 0.6003 mm apart (skin
// 1 mm, step 1 µs): they touch from the 401st step, before the Verlet test calls for a build
// (after 667). The group's clearance must give way to the sum of both travels, not one.
TEST(MeshClearance, ASphereAndAMeshClosingInTouchAtTheStepTheirGapCloses) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-6));
    const MaterialId m = sim.addMaterial(granite());
    const BodyId ball = sim.addSphere(Vec3(0.05, 0.05, kRadius + 0.6003e-3), kRadius, m);
    const MeshId patch = sim.addMesh(test::flatGrid(0, 10, 0, 10, 0.01), m);
    sim.setMotion(ball, Motion::Prescribed, Vec3(0, 0, -1));
    sim.setMeshVertexVelocities(patch,
                                std::vector<Vec3>(sim.meshVertices(patch).size(), Vec3(0, 0, 0.5)));
    int touching = 0;
    for (int n = 0; n < 600; ++n) {
        const Real gap = gapToPatch(sim, sim.meshVertices(patch)[0].z());
        sim.step();
        ASSERT_EQ(sim.meshContacts().contactCount() > 0, gap < 0) << "step " << n;
        touching += gap < 0;
    }
    EXPECT_EQ(sim.buildCount(), 1);
    EXPECT_EQ(touching, 600 - 401);
}

// A dumbbell (two members 60 mm apart) lies 0.6003 mm above the patch and spins about its
// centre at 20 rad/s, which stays put: one end swings down and touches after about 1 ms. Its
// body moves only by rotation, so only the rotation part of its travel lets the group through.
TEST(MeshClearance, ASpinningClumpTouchesAtTheStepItsEndReachesTheMesh) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-6));
    const MaterialId m = sim.addMaterial(granite());
    BodyDescription dumbbell;
    dumbbell.members = {Sphere{Vec3(-0.03, 0, 0), kRadius}, Sphere{Vec3(0.03, 0, 0), kRadius}};
    dumbbell.mass = 0.02;
    dumbbell.principalInertia = Vec3(1e-6, 2e-5, 2e-5);
    dumbbell.position = Vec3(0.05, 0.05, kRadius + 0.6003e-3);
    dumbbell.material = m;
    const BodyId body = sim.addBody(dumbbell);
    sim.addMesh(test::flatGrid(0, 10, 0, 10, 0.01), m);
    sim.setMotion(body, Motion::Prescribed, Vec3::Zero(), Vec3(0, 20, 0));
    int touching = 0, steps = 0;
    for (; sim.buildCount() < 2 && steps < 2000; ++steps) {
        const Real gap = gapToPatch(sim, 0);
        sim.step();
        ASSERT_EQ(sim.meshContacts().contactCount() > 0, gap < 0) << "step " << steps;
        touching += gap < 0;
    }
    EXPECT_GT(touching, 10); // touching for a while before the build
    EXPECT_LT(steps, 2000);
}

} // namespace mesh_clearance_test
} // namespace abrade
