/// Chung & Ooi (2011) test 4: oblique impact of an alumina sphere on a rigid plane at
/// incidence 5°..85°, against the rigid-body impulse solution in gross sliding
/// (physics.md §5). Writes the whole curve to chung_ooi_test4.csv for docs/verification.md.

#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace abrade {
namespace chung_ooi_oblique_impact_test {

constexpr Real kYoung = 380e9, kPoisson = 0.23, kDensity = 4000; // aluminium oxide
constexpr Real kRadius = 2.5e-3, kFriction = 0.092, kSpeed = 3.9;
// Contact time at 5° (the fastest normal approach, 3.89 m/s) is 6.1 µs and grows to
// 10 µs at 85°: dt = 1 ns is t_c/6000 or finer.
constexpr Real kTimeStep = 1e-9;

/// What one impact gives: restitutions and rebound spin, all from the sphere centre.
struct ObliqueResult {
    Real incidence;             ///< θ from the normal, degrees
    Real normalRestitution;     ///< e = −v_n'/v_n
    Real tangentialRestitution; ///< e_t = v_t'/v_t
    Real spin;                  ///< ω' about the axis n × t (positive: rolling forward), rad/s
};

ObliqueResult simulateOblique(Real degrees) {
    const Real theta = degrees * std::numbers::pi / 180;
    const Vec3 velocity(kSpeed * std::sin(theta), 0, -kSpeed * std::cos(theta));
    SimulationSettings settings;
    settings.fixedTimeStep = kTimeStep;
    Simulation sim(settings);
    const MaterialId alumina = sim.addMaterial(
        Material{"alumina", kYoung / (2 * (1 + kPoisson)), kPoisson, kFriction, kDensity, false});
    // The pair friction is the smaller of the two: give the wall the same μ.
    const MaterialId wall = sim.addMaterial(Material{"rigid", 0, 0, kFriction, 0, true});
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), wall);
    sim.addSphere(Vec3(0, 0, kRadius + 1e-8), kRadius, alumina, velocity);

    bool touched = false;
    for (int i = 0; i < 1'000'000; ++i) {
        sim.step();
        const ContactSet& c = sim.wallContacts();
        const bool touching = c.size() > 0 && c.output[0].overlap > 0;
        if (touching)
            touched = true;
        else if (touched)
            break;
    }
    EXPECT_TRUE(touched) << "no contact at " << degrees << "°";
    const Vec3& v = sim.bodies().velocity[0];
    const Vec3& w = sim.bodies().angularVelocity[0];
    return ObliqueResult{degrees, -v.z() / velocity.z(), v.x() / velocity.x(), w.y()};
}

/// Rigid-body impulse solution (Maw, Barber & Fawcett 1976; Chung & Ooi 2011 Eq. 20–21)
/// with normal restitution e. In gross sliding (tan θ ≥ 3.5 μ(1+e): the contact point
/// never stops) the tangential impulse is μ(1+e) m V_n, so e_t = 1 − μ(1+e)/tan θ and
/// ω' = 5μ(1+e)V_n/(2R). Below it the sphere leaves rolling: e_t = 5/7, ω' = 5 v_t/(7R).
struct ImpulseSolution {
    bool grossSliding;
    Real tangentialRestitution, spin;
};

ImpulseSolution impulseSolution(Real degrees, Real e) {
    const Real theta = degrees * std::numbers::pi / 180;
    const Real vn = kSpeed * std::cos(theta), vt = kSpeed * std::sin(theta);
    if (std::tan(theta) >= 3.5 * kFriction * (1 + e))
        return {true, 1 - kFriction * (1 + e) / std::tan(theta),
                5 * kFriction * (1 + e) * vn / (2 * kRadius)};
    return {false, 5.0 / 7.0, 5 * vt / (7 * kRadius)};
}

TEST(ChungOoiTest4, GrossSlidingMatchesImpulseSolutionWithinThreePercent) {
    std::vector<ObliqueResult> results;
    for (int degrees = 5; degrees <= 85; degrees += 5)
        results.push_back(simulateOblique(degrees));

    const std::filesystem::path dir(ABRADE_TEST_OUTPUT_DIR);
    std::filesystem::create_directories(dir);
    std::ofstream csv(dir / "chung_ooi_test4.csv");
    csv << "theta_deg,et_sim,et_formula,omega_sim,omega_formula,en_sim\n";
    csv.precision(10);
    Real worstRestitution = 0, worstSpin = 0;
    for (const ObliqueResult& r : results) {
        // Our Hertz law is elastic, so e is 1 up to the integration error: the formulas
        // are evaluated with the e this run measured.
        const ImpulseSolution want = impulseSolution(r.incidence, r.normalRestitution);
        csv << r.incidence << ',' << r.tangentialRestitution << ',' << want.tangentialRestitution
            << ',' << r.spin << ',' << want.spin << ',' << r.normalRestitution << '\n';
        EXPECT_NEAR(r.normalRestitution, 1.0, 1e-3) << r.incidence << "°";
        if (r.incidence < 40) continue;
        ASSERT_TRUE(want.grossSliding) << r.incidence << "°";
        const Real restitutionError =
            std::abs(r.tangentialRestitution / want.tangentialRestitution - 1);
        const Real spinError = std::abs(r.spin / want.spin - 1);
        worstRestitution = std::max(worstRestitution, restitutionError);
        worstSpin = std::max(worstSpin, spinError);
        EXPECT_LT(restitutionError, 0.03) << r.incidence << "°";
        EXPECT_LT(spinError, 0.03) << r.incidence << "°";
        EXPECT_GT(r.spin, 0) << "friction must spin the sphere forward at " << r.incidence << "°";
    }
    RecordProperty("worstTangentialRestitutionError", std::to_string(worstRestitution));
    RecordProperty("worstSpinError", std::to_string(worstSpin));
    std::printf(
        "Chung & Ooi test 4, theta >= 40 deg: max |e_t error| %.3g, max |omega' error| %.3g\n",
        worstRestitution, worstSpin);
}

} // namespace chung_ooi_oblique_impact_test
} // namespace abrade
