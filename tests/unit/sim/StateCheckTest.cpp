/// The state check after every step (sim/StateCheck.hpp): NaN and runaway bodies stop the
/// run with a NumericalFault naming the body, the quantity, the step and the time.

#include "abrade/core/Error.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SimulationFixtures.hpp"

#include "../contact/MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace abrade {
namespace state_check_test {

constexpr Real kDt = 1e-5;
constexpr Real kRadius = 0.01;
constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

using test::granite;

// Two lone spheres far apart (no contact), no gravity, no damping, a fixed time step.
Simulation twoSpheres(int threads = 1) {
    SimulationSettings s;
    s.fixedTimeStep = kDt;
    s.threads = threads;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(granite());
    sim.addSphere(Vec3(0, 0, 0), kRadius, m);
    sim.addSphere(Vec3(1, 0, 0), kRadius, m);
    return sim;
}

// Steps until a NumericalFault and returns it; fails the test if none comes in `steps`.
NumericalFault::Details faultWithin(Simulation& sim, int steps) {
    for (int i = 0; i < steps; ++i) {
        try {
            sim.step();
        } catch (const NumericalFault& fault) {
            return fault.details();
        }
    }
    ADD_FAILURE() << "no NumericalFault in " << steps << " steps";
    return {};
}

TEST(StateCheck, NanVelocityNamesTheBodyTheQuantityTheStepAndTheTime) {
    Simulation sim = twoSpheres();
    sim.run(3);
    sim.setMotion(1, Motion::Free, Vec3(kNaN, 0, 0));
    try {
        sim.step();
        FAIL() << "a NaN velocity was not caught";
    } catch (const NumericalFault& fault) {
        const NumericalFault::Details& d = fault.details();
        EXPECT_EQ(d.index, 1);
        EXPECT_EQ(d.mesh, -1);
        EXPECT_EQ(d.quantity, FaultQuantity::Velocity);
        EXPECT_EQ(d.step, 4);
        EXPECT_DOUBLE_EQ(d.time, 4 * kDt);
        const std::string message = fault.what();
        EXPECT_NE(message.find("step 4 (t = 4e-05 s): body 1 at (nan, 0, 0) m: velocity is not "
                               "finite: (nan, 0, 0)"),
                  std::string::npos)
            << message;
        // A NumericalError: exit code 3 on the command line.
        EXPECT_NE(dynamic_cast<const NumericalError*>(&fault), nullptr);
    }
}

TEST(StateCheck, InfiniteAppliedForceIsCaughtInTheVelocityOfTheSameStep) {
    Simulation sim = twoSpheres();
    sim.setAppliedLoad(0, Vec3(0, std::numeric_limits<Real>::infinity(), 0));
    const NumericalFault::Details d = faultWithin(sim, 1);
    EXPECT_EQ(d.index, 0);
    EXPECT_EQ(d.quantity, FaultQuantity::Velocity);
    EXPECT_EQ(d.step, 1);
}

// A NaN torque on a clump reaches its angular momentum, then its angular velocity, in the same
// step: the first of them in the order of the step is named (the cause, not the consequence).
TEST(StateCheck, NanTorqueOnAClumpIsNamedInItsAngularMomentum) {
    Simulation sim = twoSpheres();
    BodyDescription clump;
    clump.members = {Sphere{Vec3(-0.01, 0, 0), 0.01}, Sphere{Vec3(0.01, 0, 0), 0.01}};
    clump.mass = 0.02;
    clump.principalInertia = Vec3(1e-6, 2e-6, 2e-6);
    clump.position = Vec3(0, 1, 0);
    const BodyId id = sim.addBody(clump);
    sim.setAppliedLoad(id, Vec3::Zero(), Vec3(kNaN, 0, 0));
    const NumericalFault::Details d = faultWithin(sim, 1);
    EXPECT_EQ(d.index, id);
    EXPECT_EQ(d.quantity, FaultQuantity::AngularMomentum);
    // On a lone sphere (no angular momentum kept) the same torque is named in ω.
    Simulation lone = twoSpheres();
    lone.setAppliedLoad(0, Vec3::Zero(), Vec3(0, kNaN, 0));
    EXPECT_EQ(faultWithin(lone, 1).quantity, FaultQuantity::AngularVelocity);
}

// Under a constant force F from rest, leapfrog gives v_n = n F Δt / m, so the centroid moves
// by n F Δt² / m in step n: with F = k × (the force that moves it f·R in one step), the
// first step over the limit is the first n with n k > 1.
TEST(StateCheck, ABodyMovingMoreThanTheFractionOfItsRadiusStopsAtTheStepPredicted) {
    for (const auto& [k, expectedStep] : {std::pair{1.1, 1}, {0.9, 2}, {0.3, 4}, {0.26, 4}}) {
        Simulation sim = twoSpheres();
        const Real f = sim.settings().maxStepTravel;
        const Real limitForce = f * kRadius * sim.bodies().mass[1] / (kDt * kDt);
        sim.setAppliedLoad(1, Vec3(0, 0, k * limitForce));
        const NumericalFault::Details d = faultWithin(sim, 10);
        EXPECT_EQ(d.index, 1) << k;
        EXPECT_EQ(d.quantity, FaultQuantity::Travel) << k;
        EXPECT_EQ(d.step, expectedStep) << k;
        EXPECT_NEAR(d.position.z(), k * f * kRadius * expectedStep * (expectedStep + 1) / 2, 1e-12)
            << k;
    }
}

// The same for rotation: ω_n = n T Δt / I, and the surface turns by ω Δt R in step n.
TEST(StateCheck, ABodyTurningMoreThanTheFractionStopsAtTheStepPredicted) {
    Simulation sim = twoSpheres();
    const Real f = sim.settings().maxStepTravel;
    const Real inertia = sim.bodies().principalInertia[0][0];
    sim.setAppliedLoad(0, Vec3::Zero(), Vec3(0.45 * f * inertia / (kDt * kDt), 0, 0));
    const NumericalFault::Details d = faultWithin(sim, 10);
    EXPECT_EQ(d.index, 0);
    EXPECT_EQ(d.quantity, FaultQuantity::Rotation);
    EXPECT_EQ(d.step, 3); // 3 × 0.45 > 1 > 2 × 0.45
}

TEST(StateCheck, TheFractionIsASetting) {
    SimulationSettings s;
    s.fixedTimeStep = kDt;
    s.maxStepTravel = 0.5;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(granite());
    // 0.2 R per step: over the default 0.05, under 0.5.
    sim.addSphere(Vec3::Zero(), kRadius, m, Vec3(0.2 * kRadius / kDt, 0, 0));
    EXPECT_NO_THROW(sim.run(20));
    s.maxStepTravel = 0;
    EXPECT_THROW(Simulation{s}, std::invalid_argument);
}

TEST(StateCheck, FixedAndPrescribedBodiesAreNotHeldToTheTravelLimit) {
    Simulation sim = twoSpheres();
    sim.setMotion(0, Motion::Prescribed, Vec3(kRadius / kDt, 0, 0)); // one radius per step
    sim.setMotion(1, Motion::Fixed);
    EXPECT_NO_THROW(sim.run(5));
}

// The vertices are screened as they move (by whichever thread moves them): a vertex in either
// thread's half is found, in the step it went bad.
TEST(StateCheck, NanVertexVelocityOfAMeshNamesTheMeshAndTheVertex) {
    for (const int threads : {1, 2})
        for (const std::int64_t bad : {5, 400}) {
            SCOPED_TRACE(::testing::Message() << threads << " threads, vertex " << bad);
            Simulation sim = twoSpheres(threads);
            const MaterialId m = sim.addMaterial(Material{"steel", 0, 0, 0.3, 0, true});
            // A square of 2 m, 2 m below the spheres: no contact; 441 vertices, so that two
            // threads share them.
            const MeshId mesh = sim.addMesh(test::transformed(test::flatGrid(0, 20, 0, 20, 0.1),
                                                              Mat3::Identity(), Vec3(0, 0, -2)),
                                            m);
            std::vector<Vec3> velocities(sim.meshVertices(mesh).size(), Vec3::Zero());
            ASSERT_EQ(velocities.size(), 441u);
            velocities[std::size_t(bad)] = Vec3(0, 0, kNaN);
            sim.run(2);
            sim.setMeshVertexVelocities(mesh, velocities);
            const NumericalFault::Details d = faultWithin(sim, 1);
            EXPECT_EQ(d.mesh, mesh);
            EXPECT_EQ(d.index, bad);
            EXPECT_EQ(d.quantity, FaultQuantity::VertexPosition);
            EXPECT_EQ(d.step, 3);
            EXPECT_TRUE(std::isnan(d.position.z()));
        }
}

TEST(StateCheck, AStageIsNamedFirstInTheMessage) {
    Simulation sim = twoSpheres();
    sim.setMotion(0, Motion::Free, Vec3(0, kNaN, 0));
    try {
        sim.step();
        FAIL() << "no fault";
    } catch (const NumericalFault& fault) {
        const NumericalFault staged = fault.inStage("stage 'iso5'");
        EXPECT_EQ(staged.details().stage, "stage 'iso5'");
        EXPECT_EQ(std::string(staged.what()).rfind("stage 'iso5', step 1 (t = 1e-05 s): body 0", 0),
                  0u)
            << staged.what();
    }
}

} // namespace state_check_test
} // namespace abrade
