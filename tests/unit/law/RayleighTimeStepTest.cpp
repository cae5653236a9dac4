#include "abrade/law/RayleighTimeStep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace abrade {
namespace rayleigh_time_step_test {

/// Rayleigh wave speed over shear wave speed, xi = c_R / c_s, for Poisson ratio `nu`: the root
/// in (0, 1) of the Rayleigh equation written as a cubic in x = xi^2,
/// x^3 - 8 x^2 + (24 - 16 k) x - 16 (1 - k) = 0 with k = c_s^2 / c_p^2 = (1 - 2 nu) / (2 (1 - nu))
/// (the classical Rayleigh equation; e.g. Achenbach, Wave Propagation in Elastic Solids, 1973),
/// found by bisection.
Real rayleighSpeedRatio(Real nu) {
    const Real k = (1 - 2 * nu) / (2 * (1 - nu));
    Real low = 0;  // the cubic is -16 (1 - k) < 0 here
    Real high = 1; // and +1 here
    for (int i = 0; i < 200; ++i) {
        const Real x = 0.5 * (low + high);
        const Real value = x * x * x - 8 * x * x + (24 - 16 * k) * x - 16 * (1 - k);
        (value < 0 ? low : high) = x;
    }
    return std::sqrt(0.5 * (low + high));
}

TEST(RayleighTimeStep, MatchesTheBenchFigures) {
    // r = 4 mm, G = 28 GPa, nu = 0.25, rho = 2650 kg/m^3:
    // pi * 0.004 * sqrt(2650 / 28e9) / (0.1631 * 0.25 + 0.8766) = 4.21412e-6 s (by hand).
    const Real step = rayleighTimeStep(0.004, 28e9, 0.25, 2650);
    EXPECT_NEAR(step, 4.21412e-6, 1e-11);
    // The bench runs at 0.2 of it, quoted as 8.4e-7 s (two digits).
    EXPECT_NEAR(0.2 * step, 8.4e-7, 0.05e-7);
}

TEST(RayleighTimeStep, AgreesWithTheRootOfTheRayleighEquation) {
    // The step is half a circumference over the Rayleigh wave speed xi sqrt(G / rho); the
    // linear fit 0.1631 nu + 0.8766 of xi is quoted as good to about 0.3 % for nu in [0, 0.5).
    const Real radius = 0.0123;
    const Real shearModulus = 7.5e9;
    const Real density = 1800;
    Real worst = 0;
    for (const Real nu : {0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.49, 0.499}) {
        const Real exact = std::numbers::pi * radius /
                           (rayleighSpeedRatio(nu) * std::sqrt(shearModulus / density));
        const Real relative =
            std::abs(rayleighTimeStep(radius, shearModulus, nu, density) / exact - 1);
        EXPECT_LT(relative, 3.0e-3) << "nu = " << nu;
        worst = std::max(worst, relative);
    }
    RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(RayleighTimeStep, ScalesWithRadiusAndWaveSpeed) {
    const Real base = rayleighTimeStep(0.01, 28e9, 0.25, 2650);
    EXPECT_NEAR(rayleighTimeStep(0.02, 28e9, 0.25, 2650) / base, 2.0, 1e-14);
    // Four times the stiffness doubles the wave speed and halves the step.
    EXPECT_NEAR(rayleighTimeStep(0.01, 4 * 28e9, 0.25, 2650) / base, 0.5, 1e-14);
    EXPECT_NEAR(rayleighTimeStep(0.01, 28e9, 0.25, 4 * 2650) / base, 2.0, 1e-14);
}

} // namespace rayleigh_time_step_test
} // namespace abrade
