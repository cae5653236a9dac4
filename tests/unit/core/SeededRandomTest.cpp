// The seeded random source: the engine sequence fixed by the C++ standard, and the moments
// of the transforms written on top of it.

#include "abrade/core/SeededRandom.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace abrade {
namespace seeded_random_test {

TEST(SeededRandom, UniformIsTheTop53BitsOfTheStandardEngine) {
    // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489) is
    // 9981545732273789042, on every conforming library.
    SeededRandom random(5489);
    Real u = 0;
    for (int i = 0; i < 10000; ++i)
        u = random.uniform();
    EXPECT_EQ(u, static_cast<Real>(9981545732273789042ull >> 11) / 9007199254740992.0);
}

TEST(SeededRandom, SameSeedSameDraws) {
    SeededRandom a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 100; ++i) {
        const Real x = a.normal();
        EXPECT_EQ(x, b.normal());
        differs = differs || x != c.normal();
    }
    EXPECT_TRUE(differs);
}

TEST(SeededRandom, MomentsOfTheTransforms) {
    // n = 200000 draws: the sample mean of a unit-variance deviate has standard error
    // 1/√n = 0.0022; the bounds below are 5 standard errors.
    constexpr int n = 200000;
    SeededRandom random(7);
    Real su = 0, suu = 0, sn = 0, snn = 0, sn4 = 0;
    Vec3 sv = Vec3::Zero();
    Real szz = 0;
    std::vector<int> bins(7, 0);
    for (int i = 0; i < n; ++i) {
        const Real u = random.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        su += u;
        suu += u * u;
        const Real g = random.normal();
        sn += g;
        snn += g * g;
        sn4 += g * g * g * g;
        const Vec3 v = random.unitVector();
        ASSERT_NEAR(v.norm(), 1.0, 1e-15);
        sv += v;
        szz += v.z() * v.z();
        ++bins[static_cast<std::size_t>(random.index(7))];
    }
    EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
    EXPECT_NEAR(suu / n, 1.0 / 3.0, 5 * std::sqrt(4.0 / 45 / n));
    EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(Real(n)));
    EXPECT_NEAR(snn / n, 1.0, 5 * std::sqrt(2.0 / n));
    EXPECT_NEAR(sn4 / n, 3.0, 5 * std::sqrt(96.0 / n));
    EXPECT_LT((sv / n).norm(), 5 * std::sqrt(1.0 / 3 / n) * std::sqrt(3.0));
    EXPECT_NEAR(szz / n, 1.0 / 3.0, 5 * std::sqrt(4.0 / 45 / n));
    // Each of 7 bins: binomial, p = 1/7, standard deviation √(n p (1 − p)) ≈ 156.
    for (const int count : bins)
        EXPECT_NEAR(count, n / 7.0, 5 * std::sqrt(n / 7.0 * 6.0 / 7.0));
}

// Haar measure on SO(3): the mean rotation matrix is zero (each entry has variance 1/3), and
// the rotation angle θ has density (1 − cos θ)/π, so E[cos θ] = −1/2 and E[cos² θ] = 1/2.
TEST(SeededRandom, RotationsAreUniformOverSO3) {
    SeededRandom random(11);
    const int n = 100000;
    Mat3 sum = Mat3::Zero();
    Real sumCos = 0, sumCos2 = 0;
    for (int i = 0; i < n; ++i) {
        const Quat q = random.rotation();
        ASSERT_NEAR(q.norm(), 1.0, 1e-14);
        sum += q.toRotationMatrix();
        const Real c = std::clamp(2 * q.w() * q.w() - 1, -1.0, 1.0); // cos θ
        sumCos += c;
        sumCos2 += c * c;
    }
    EXPECT_LT((sum / n).cwiseAbs().maxCoeff(), 5 * std::sqrt(1.0 / 3 / n));
    // Var cos θ = E[cos²] − E[cos]² = 1/4; var of cos² is 1/8 (E[cos⁴] = 3/8).
    EXPECT_NEAR(sumCos / n, -0.5, 5 * std::sqrt(0.25 / n));
    EXPECT_NEAR(sumCos2 / n, 0.5, 5 * std::sqrt(0.125 / n));
}

} // namespace seeded_random_test
} // namespace abrade
