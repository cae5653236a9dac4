/// Fixed and prescribed bodies, gravity, and the automatic time step.

#include "abrade/law/RayleighTimeStep.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SimulationFixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace abrade {
namespace body_motion_test {

using test::granite;

TEST(BodyMotion, FreeFallFollowsGravityExactlyWithLeapfrog) {
    SimulationSettings s;
    s.gravity = Vec3(0, 0, -9.81);
    s.fixedTimeStep = 1e-4;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(granite());
    sim.addSphere(Vec3(0, 0, 1), 0.01, m);
    sim.run(1000);
    // Leapfrog from rest: z_n = z0 − g dt² n(n+1)/2, v_{n+1/2} = −g dt (n+1).
    const Real dt = 1e-4, n = 1000;
    EXPECT_NEAR(sim.bodies().position[0].z(), 1 - 9.81 * dt * dt * n * (n + 1) / 2, 1e-12);
    EXPECT_NEAR(sim.bodies().velocity[0].z(), -9.81 * dt * n, 1e-12);
}

TEST(BodyMotion, FixedBodyStaysAndPrescribedBodyMovesAtItsVelocity) {
    SimulationSettings s;
    s.gravity = Vec3(0, 0, -9.81);
    s.fixedTimeStep = 1e-5;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(granite());
    const BodyId fixed = sim.addSphere(Vec3(0, 0, 0), 0.01, m);
    const BodyId moved = sim.addSphere(Vec3(1, 0, 0), 0.01, m);
    BodyDescription clump;
    clump.members = {Sphere{Vec3(-0.01, 0, 0), 0.01}, Sphere{Vec3(0.01, 0, 0), 0.01}};
    clump.mass = 1;
    clump.principalInertia = Vec3(1e-5, 2e-5, 2e-5);
    clump.position = Vec3(2, 0, 0);
    clump.material = m;
    const BodyId spun = sim.addBody(clump);
    sim.setMotion(fixed, Motion::Fixed);
    sim.setMotion(moved, Motion::Prescribed, Vec3(0.5, -0.25, 0.125));
    sim.setMotion(spun, Motion::Prescribed, Vec3::Zero(), Vec3(0, 0, 2.0));
    sim.run(2000); // t = 0.02 s
    const Real t = sim.time();
    EXPECT_EQ(sim.bodies().position[fixed], Vec3(0, 0, 0));
    EXPECT_NEAR((sim.bodies().position[moved] - Vec3(1 + 0.5 * t, -0.25 * t, 0.125 * t)).norm(), 0,
                1e-12);
    // The prescribed spin turns the clump by ω t about z: its first member follows.
    const Real angle = 2.0 * t;
    const Vec3 member = sim.spheres().geometry[sim.bodies().firstSphere[spun]].position;
    const Vec3 expected = Vec3(2, 0, 0) + 0.01 * Vec3(-std::cos(angle), -std::sin(angle), 0);
    EXPECT_NEAR((member - expected).norm(), 0, 1e-12);
}

TEST(TimeStep, AutomaticStepIsTheSafetyFactorOfTheRayleighStepWithoutContacts) {
    SimulationSettings s;
    s.safetyFactor = 0.2;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(granite());
    sim.addSphere(Vec3(0, 0, 0), 0.004, m);
    sim.addSphere(Vec3(1, 0, 0), 0.006, m);
    const Real rayleigh = rayleighTimeStep(0.004, 28e9, 0.25, 2650);
    EXPECT_DOUBLE_EQ(sim.timeStep(), 0.2 * rayleigh);
    // A new factor takes the step again at once.
    sim.step();
    sim.setSafetyFactor(0.3);
    EXPECT_DOUBLE_EQ(sim.currentTimeStep(), 0.3 * rayleigh);
    EXPECT_THROW(sim.setSafetyFactor(0), std::invalid_argument);
    EXPECT_THROW(sim.setSafetyFactor(1.5), std::invalid_argument);
    EXPECT_THROW(sim.setSafetyFactor(std::nan("")), std::invalid_argument);
    EXPECT_EQ(sim.settings().safetyFactor, 0.3);
}

TEST(TimeStep, AutomaticStepShrinksWhenContactsStiffen) {
    // A light sphere squeezed hard against a plane: √(m/K) falls below the Rayleigh step.
    SimulationSettings s;
    s.safetyFactor = 0.2;
    s.timeStepRecheckInterval = 1;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(Material{"light", 28e9, 0.25, 0.5, 1.0, false});
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), m);
    const Real r = 0.01, overlap = 1e-4;
    const BodyId b = sim.addSphere(Vec3(0, 0, r - overlap), r, m);
    sim.setMotion(b, Motion::Fixed);
    const Real before = 0.2 * rayleighTimeStep(r, 28e9, 0.25, 1.0);
    sim.setMotion(b, Motion::Free);
    sim.step();
    sim.step();
    // Wall contact of one material: E* = G/(1−ν), G* = G/(2(2−ν)), k = c·√(R δ).
    // Translation: K = k_n + k_s; rotation about the centre: only k_s, with arm r − δ/2.
    const Real eStar = 28e9 / 0.75, gStar = 28e9 / (2 * 1.75);
    const Real kn = 2 * eStar * std::sqrt(r * overlap), ks = 8 * gStar * std::sqrt(r * overlap);
    const Real mass = 4.0 / 3.0 * M_PI * r * r * r, arm = r - overlap / 2;
    const Real translational = std::sqrt(mass / (kn + ks));
    const Real rotational = std::sqrt(0.4 * mass * r * r / (ks * arm * arm));
    EXPECT_LT(sim.timeStep(), before);
    // The sphere barely moves in two steps: the overlap stays within 1% of δ.
    EXPECT_NEAR(sim.timeStep() / (0.2 * std::min(translational, rotational)), 1.0, 0.01);
}

// Setting the factor in use keeps the step even when a new estimate would differ (a state
// restored from a checkpoint goes on with the step it had).
TEST(TimeStep, TheFactorInUseKeepsTheStep) {
    SimulationSettings s;
    s.safetyFactor = 0.2;
    s.timeStepRecheckInterval = 1000000;
    Simulation sim(s);
    const MaterialId m = sim.addMaterial(granite());
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), m);
    const Real r = 0.01;
    sim.addSphere(Vec3(0, 0, r - 1e-3), r, m);
    sim.step(); // estimated before the first contact force: the Rayleigh step
    const Real step = sim.currentTimeStep();
    ASSERT_LT(1.5 * 0.2 * sim.criticalTimeStep(), step); // the contact would shorten it
    sim.setSafetyFactor(0.2);
    EXPECT_EQ(sim.currentTimeStep(), step);
    sim.setSafetyFactor(0.3);
    EXPECT_DOUBLE_EQ(sim.currentTimeStep(), 0.3 * sim.criticalTimeStep());
}

} // namespace body_motion_test
} // namespace abrade
