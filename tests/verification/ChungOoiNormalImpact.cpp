/// Chung & Ooi (2011) tests 1 and 2: elastic normal impact, sphere–sphere and
/// sphere–rigid plane, against the analytical Hertz solution (physics.md §5).

#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace abrade {
namespace chung_ooi_normal_impact_test {

struct ImpactMaterial {
    const char* name;
    Real young, poisson, density;
    Real tableOverlap, tableForce, tableTime; ///< Chung & Ooi's values (physics.md §5)
};

struct ImpactResult {
    Real maxOverlap = 0, maxForce = 0, contactTime = 0;
};

Material elastic(const ImpactMaterial& m) {
    return Material{m.name, m.young / (2 * (1 + m.poisson)), m.poisson, 0.0, m.density, false};
}

// Hertz impact solution: δ_max = (15 m* v² / (16 E* √R*))^(2/5), F = (4/3)E*√R* δ^1.5,
// t_c = 2.9439 δ_max / v (physics.md §5).
ImpactResult hertzSolution(Real eStar, Real rStar, Real mStar, Real v) {
    ImpactResult r;
    r.maxOverlap = std::pow(15 * mStar * v * v / (16 * eStar * std::sqrt(rStar)), 0.4);
    r.maxForce = (4.0 / 3.0) * eStar * std::sqrt(rStar) * std::pow(r.maxOverlap, 1.5);
    r.contactTime = 2.9439 * r.maxOverlap / v;
    return r;
}

// Runs until the contact has opened again, recording overlap, force and duration.
ImpactResult simulateImpact(Simulation& sim, const ContactSet& (Simulation::*set)() const) {
    ImpactResult r;
    bool touched = false;
    for (int i = 0; i < 1'000'000; ++i) {
        sim.step();
        const ContactSet& c = (sim.*set)();
        const bool touching = c.size() > 0 && c.output[0].overlap > 0;
        if (touching) {
            touched = true;
            r.maxOverlap = std::max(r.maxOverlap, c.output[0].overlap);
            r.maxForce = std::max(r.maxForce, c.output[0].normalForce);
            r.contactTime += sim.timeStep();
        } else if (touched) {
            break;
        }
    }
    return r;
}

void expectWithin(const ImpactResult& got, const ImpactResult& want, const ImpactMaterial& m,
                  Real tolerance) {
    // The analytical solution reproduces the published table (4 digits)...
    EXPECT_NEAR(want.maxOverlap / m.tableOverlap, 1.0, 2e-3);
    EXPECT_NEAR(want.maxForce / m.tableForce, 1.0, 2e-3);
    EXPECT_NEAR(want.contactTime / m.tableTime, 1.0, 2e-3);
    // ...and the simulation reproduces the analytical solution.
    EXPECT_NEAR(got.maxOverlap / want.maxOverlap, 1.0, tolerance);
    EXPECT_NEAR(got.maxForce / want.maxForce, 1.0, tolerance);
    EXPECT_NEAR(got.contactTime / want.contactTime, 1.0, tolerance);
}

class SphereSphereImpact : public ::testing::TestWithParam<ImpactMaterial> {};

TEST_P(SphereSphereImpact, MatchesHertzWithinOnePercent) {
    const ImpactMaterial m = GetParam();
    const Real radius = 0.01, speed = 10.0;
    SimulationSettings settings;
    settings.fixedTimeStep = 1e-8; // t_c / 4000
    Simulation sim(settings);
    const MaterialId mat = sim.addMaterial(elastic(m));
    sim.addSphere(Vec3(0, 0, 0), radius, mat, Vec3(speed, 0, 0));
    sim.addSphere(Vec3(2 * radius + 1e-5, 0, 0), radius, mat, Vec3(-speed, 0, 0));
    const ImpactResult got = simulateImpact(sim, &Simulation::sphereContacts);

    const Real mass = m.density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
    const Real eStar = m.young / (2 * (1 - m.poisson * m.poisson));
    const ImpactResult want = hertzSolution(eStar, radius / 2, mass / 2, 2 * speed);
    expectWithin(got, want, m, 0.01);
}

INSTANTIATE_TEST_SUITE_P(
    ChungOoiTest1, SphereSphereImpact,
    ::testing::Values(ImpactMaterial{"glass", 48e9, 0.20, 2800, 274.1e-6, 10.70e3, 40.35e-6},
                      ImpactMaterial{"limestone", 20e9, 0.25, 2500, 368.3e-6, 7.108e3, 54.2e-6}));

class SpherePlaneImpact : public ::testing::TestWithParam<ImpactMaterial> {};

TEST_P(SpherePlaneImpact, MatchesHertzWithinOnePercent) {
    const ImpactMaterial m = GetParam();
    const Real radius = 0.1, speed = 0.2;
    SimulationSettings settings;
    settings.fixedTimeStep = 2e-7; // t_c / 3600
    Simulation sim(settings);
    const MaterialId mat = sim.addMaterial(elastic(m));
    const MaterialId rigid = sim.addMaterial(Material{"rigid", 0, 0, 0.0, 0, true});
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), rigid);
    sim.addSphere(Vec3(0, 0, radius + 1e-6), radius, mat, Vec3(0, 0, -speed));
    const ImpactResult got = simulateImpact(sim, &Simulation::wallContacts);

    const Real mass = m.density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
    const Real eStar = m.young / (1 - m.poisson * m.poisson);
    const ImpactResult want = hertzSolution(eStar, radius, mass, speed);
    expectWithin(got, want, m, 0.01);
}

INSTANTIATE_TEST_SUITE_P(
    ChungOoiTest2, SpherePlaneImpact,
    ::testing::Values(ImpactMaterial{"aluminium", 70e9, 0.30, 2699, 49.72e-6, 11.37e3, 731.8e-6},
                      ImpactMaterial{"magnesium", 40e9, 0.35, 1800, 52.12e-6, 7.233e3, 767.2e-6}));

} // namespace chung_ooi_normal_impact_test
} // namespace abrade
