/// The Verlet skin (default, setSkin, the builds that displacements and wear reshapes call
/// for) and the contact members: the clump members that are placed every step, the others
/// being placed when the spheres are read.

#include "abrade/shape/UnionMassProperties.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SimulationFixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace abrade {
namespace verlet_skin_test {

using test::fixedSkinAndStep;
using test::granite;

TEST(VerletSkin, DefaultIsATenthOfTheMedianSphereRadius) {
    Simulation sim(SimulationSettings{});
    const MaterialId m = sim.addMaterial(granite());
    // Far apart, in an order that is not sorted: the median radius is 3 mm, the smallest 1 mm.
    const Real radii[] = {4e-3, 100e-3, 1e-3, 3e-3, 2e-3};
    for (int i = 0; i < 5; ++i)
        sim.addSphere(Vec3(i * 1.0, 0, 0), radii[i], m);
    EXPECT_EQ(sim.medianSphereRadius(), 3e-3);
    sim.timeStep();
    EXPECT_DOUBLE_EQ(sim.settings().skin, 0.1 * 3e-3);
}

TEST(VerletSkin, SetSkinRejectsBadValuesAndWidensTheCandidateList) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-7));
    const MaterialId m = sim.addMaterial(granite());
    // Gap of 2 mm between the surfaces: beyond a 1 mm skin, within a 3 mm one.
    sim.addSphere(Vec3(0, 0, 0), 0.01, m);
    sim.addSphere(Vec3(0.022, 0, 0), 0.01, m);
    sim.step();
    EXPECT_EQ(sim.sphereContacts().size(), 0u);
    EXPECT_THROW(sim.setSkin(0), std::invalid_argument);
    EXPECT_THROW(sim.setSkin(std::numeric_limits<Real>::quiet_NaN()), std::invalid_argument);
    sim.setSkin(3e-3);
    sim.step();
    EXPECT_EQ(sim.settings().skin, 3e-3);
    EXPECT_EQ(sim.sphereContacts().size(), 1u);
}

// Two spheres of different bodies close their gap by at most the sum of their moves: one loose
// body moving alone needs a build only after a whole skin (10 mm in all: 9 or 10 builds), not
// after half of one; two moving together, after half a skin each (19 or 20). Three spheres in
// all: every build is full (sim/PartialRebuild.cpp).
TEST(VerletSkin, ABuildComesWhenTheTwoLargestMovesSumToTheSkin) {
    const test::BuildCounts one = test::buildsWithMovers(3, 1), two = test::buildsWithMovers(3, 2);
    EXPECT_GE(one.full, 9);
    EXPECT_LE(one.full, 10);
    EXPECT_GE(two.full, 19);
    EXPECT_LE(two.full, 20);
    EXPECT_EQ(one.partial + two.partial, 0);
}

// 80 clumps of seven members (radii 2–5 mm) at random places and orientations in a 12 cm box,
// against a 2 mm skin: the build's list must hold exactly the member pairs of different
// clumps whose surfaces are closer than the skin, counted here over every pair of spheres.
// Two threads share the build's 80 bodies in turns of 32 (BuildStage.cpp).
TEST(VerletSkin, AFullBuildOfClumpsListsExactlyTheMemberPairsWithinTheSkin) {
    for (const int threads : {1, 2}) {
        SimulationSettings settings = fixedSkinAndStep(2e-3, 1e-7);
        settings.threads = threads;
        Simulation sim(settings);
        const MaterialId m = sim.addMaterial(granite());
        std::mt19937_64 random(20261224);
        std::uniform_real_distribution<Real> unit(0, 1);
        for (int i = 0; i < 80; ++i) {
            BodyDescription d;
            d.members = {{Vec3::Zero(), 2e-3 + 3e-3 * unit(random)}};
            for (int k = 0; k < 3; ++k) {
                d.members.push_back({6e-3 * Vec3::Unit(k), 2e-3 + 3e-3 * unit(random)});
                d.members.push_back({-6e-3 * Vec3::Unit(k), 2e-3 + 3e-3 * unit(random)});
            }
            d.mass = 1e-3;
            d.principalInertia = Vec3::Constant(1e-8);
            d.position = 0.12 * Vec3(unit(random), unit(random), unit(random));
            d.orientation =
                Quat(unit(random), unit(random), unit(random), unit(random)).normalized();
            d.material = m;
            sim.addBody(d);
        }
        sim.timeStep(); // prepares: the first, full build, with nothing moved yet
        const SphereStore& spheres = sim.spheres();
        std::vector<std::uint64_t> expected;
        for (SphereId a = 0; a < SphereId(spheres.size()); ++a)
            for (SphereId b = a + 1; b < SphereId(spheres.size()); ++b) {
                if (spheres.body[a] == spheres.body[b]) continue;
                const SphereGeometry &ga = spheres.geometry[a], &gb = spheres.geometry[b];
                const Real gap = (ga.position - gb.position).norm() - ga.radius - gb.radius;
                if (gap < 2e-3) expected.push_back(pairKey(a, b));
            }
        ASSERT_GT(expected.size(), 100u) << "the scene must give the test something to find";
        EXPECT_EQ(sim.sphereContacts().keys, expected) << threads << " threads";
    }
}

// A fixed two-member clump and a fixed lone sphere 2 mm beyond member 1, against a 1 mm skin:
// wear reshapes of the clump (members in its body frame, whose axes are the world's).
struct ReshapeScene {
    Simulation sim{fixedSkinAndStep(1e-3, 1e-7)};
    std::vector<Sphere> members{Sphere{Vec3(0, 0, 0), 0.01}, Sphere{Vec3(0.012, 0, 0), 0.006}};
    BodyId clump;
    ReshapeScene() {
        const MaterialId m = sim.addMaterial(granite());
        BodyDescription d;
        d.members = members;
        d.mass = 0.01;
        d.principalInertia = Vec3(2e-7, 3e-7, 4e-7);
        d.material = m;
        clump = sim.addBody(d);
        sim.setMotion(clump, Motion::Fixed);
        sim.setMotion(sim.addSphere(Vec3(0.012 + 0.006 + 0.002 + 0.005, 0, 0), 0.005, m),
                      Motion::Fixed);
        sim.step();
    }
    /// The clump's mass and inertia, in a frame of origin `centroid` with the same axes.
    static MassProperties massProperties(const Vec3& centroid) {
        MassProperties props{};
        props.mass = 0.01;
        props.centroid = centroid;
        props.principalMoments = Vec3(2e-7, 3e-7, 4e-7);
        props.principalAxes = Mat3::Identity();
        return props;
    }
    /// Member 1 moved by dx along x, in a frame of origin `centroid` (same mass and inertia).
    void reshape(Real dx, const Vec3& centroid = Vec3::Zero()) {
        std::vector<Sphere> now;
        const SphereStore& spheres = sim.spheres();
        for (std::size_t s = 0; s < 2; ++s)
            now.push_back(Sphere{spheres.localPosition[s], spheres.geometry[s].radius});
        now[1].centre.x() += dx;
        sim.reshapeBody(clump, now, massProperties(centroid));
        sim.step();
    }
};

// The list survives reshapes whose member moves stay within the skin, also when the body frame
// moves further (its pose at the build moves with it); a reshape that carries a member beyond
// the skin brings a build, and the contact it makes is in the list.
TEST(VerletSkin, AWearReshapeKeepsTheListUntilItsMemberMovesUseUpTheSkin) {
    ReshapeScene scene;
    ASSERT_EQ(scene.sim.buildCount(), 1);
    scene.reshape(0.0, Vec3(0, 0.003, 0.002)); // the frame moves 3.6 mm, no member does
    scene.reshape(0.4e-3);
    scene.reshape(0.4e-3);
    EXPECT_EQ(scene.sim.buildCount(), 1);
    EXPECT_EQ(scene.sim.sphereContacts().size(), 0u);
    EXPECT_NEAR(scene.sim.spheres().geometry[1].position.x(), 0.0128, 1e-15);
    scene.reshape(1.7e-3); // member 1 now overlaps the sphere by 0.5 mm
    EXPECT_EQ(scene.sim.buildCount(), 2);
    ASSERT_EQ(scene.sim.sphereContacts().size(), 1u);
    EXPECT_NEAR(scene.sim.sphereContacts().output[0].overlap, 0.5e-3, 1e-12);
    // Reshapes since a build count from it: two of 0.4 mm need no build.
    scene.reshape(-0.4e-3);
    scene.reshape(-0.4e-3);
    EXPECT_EQ(scene.sim.buildCount(), 2);
}

// A member merged into its parent (radius 0) leaves its contacts at once.
TEST(VerletSkin, AMemberMergedByWearLeavesTheListAtTheNextStep) {
    ReshapeScene scene;
    scene.reshape(2.5e-3);
    ASSERT_EQ(scene.sim.sphereContacts().size(), 1u);
    std::vector<Sphere> merged{scene.members[0], Sphere{Vec3(0, 0, 0), 0}};
    scene.sim.reshapeBody(scene.clump, merged, ReshapeScene::massProperties(Vec3::Zero()));
    scene.sim.step();
    EXPECT_EQ(scene.sim.buildCount(), 3);
    EXPECT_EQ(scene.sim.sphereContacts().size(), 0u);
}

// A member of radius 0 (merged into its parent by wear) is no candidate even where another
// sphere reaches over it: a lone sphere pressed 2.5 mm into a clump's live member has the
// merged member, inside the clump's box, 4.5 mm from its centre, within its radius. Only the
// live pair is listed.
TEST(VerletSkin, AMemberOfRadiusZeroIsNoCandidateEvenWhereASphereReachesOverIt) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-7));
    const MaterialId m = sim.addMaterial(granite());
    BodyDescription d;
    d.members = {Sphere{Vec3(0, 0, 0), 0.01}, Sphere{Vec3(0.008, 0, 0), 0.004}};
    d.mass = 0.01;
    d.principalInertia = Vec3(2e-7, 3e-7, 4e-7);
    d.material = m;
    const BodyId clump = sim.addBody(d);
    sim.setMotion(clump, Motion::Fixed);
    const BodyId lone = sim.addSphere(Vec3(0.0125, 0, 0), 0.005, m);
    sim.setMotion(lone, Motion::Fixed);
    const std::vector<Sphere> merged{d.members[0], Sphere{Vec3(0.008, 0, 0), 0}};
    sim.reshapeBody(clump, merged, ReshapeScene::massProperties(Vec3::Zero()));
    sim.step();
    const std::vector<std::uint64_t> expected{pairKey(0, sim.bodies().firstSphere[lone])};
    EXPECT_EQ(sim.sphereContacts().keys, expected);
}

// A spinning three-sphere clump whose bottom member alone is near the floor: only that member
// is placed during the steps; reading the spheres places the other two where the body is.
TEST(ContactMembers, MembersOutsideEveryContactArePlacedWhenTheSpheresAreRead) {
    Simulation sim(fixedSkinAndStep(1e-3, 1e-6));
    const MaterialId m = sim.addMaterial(granite());
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), m);
    BodyDescription clump;
    clump.members = {Sphere{Vec3(0, 0, -0.02), 0.005}, Sphere{Vec3(0.02, 0, 0.01), 0.005},
                     Sphere{Vec3(-0.02, 0, 0.01), 0.005}};
    clump.mass = 0.01;
    clump.principalInertia = Vec3(2e-6, 3e-6, 4e-6);
    clump.position = Vec3(0, 0, 0.0255); // bottom member 0.5 mm above the floor
    clump.angularVelocity = Vec3(0, 0, 3.0);
    clump.material = m;
    const BodyId body = sim.addBody(clump);
    sim.run(500); // 1.5 mrad of turn: the list is not rebuilt
    ASSERT_EQ(sim.buildCount(), 1);
    ASSERT_EQ(sim.wallContacts().size(), 1u);
    const SphereStore& spheres = sim.spheres();
    const Vec3& x = sim.bodies().position[body];
    const Quat& q = sim.bodies().orientation[body];
    const Vec3& w = sim.bodies().angularVelocity[body];
    EXPECT_GT(std::abs(q.z()), 1e-4); // the body has turned
    for (int k = 0; k < 3; ++k) {
        const Vec3 offset = q * clump.members[std::size_t(k)].centre;
        EXPECT_LT((spheres.geometry[std::size_t(k)].position - (x + offset)).norm(), 1e-15) << k;
        EXPECT_LT((spheres.motion[std::size_t(k)].velocity -
                   (sim.bodies().velocity[body] + w.cross(offset)))
                      .norm(),
                  1e-15)
            << k;
    }
}

} // namespace verlet_skin_test
} // namespace abrade
