#include "abrade/shape/UnionMassProperties.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

namespace abrade {
namespace union_mass_properties_test {

constexpr Real kPi = std::numbers::pi;

/// Mass properties (density 1) of the union of two spheres on the z axis: radius r1 at
/// z = 0 and radius r2 at z = d. Independent of voxels: the union's cross-section at height
/// z is a disc of radius^2 rho2(z) = max(0, r1^2 - z^2, r2^2 - (z - d)^2), a single
/// polynomial between the break points (sphere ends and the plane where the two quadratics
/// cross), so 5-point Gauss-Legendre on each piece integrates the disc moments exactly.
struct AxialUnion {
    Real volume;
    Real centroidZ;
    Real axialMoment;      // about the z axis
    Real transverseMoment; // about an axis through the centroid normal to z
};

AxialUnion axialUnion(Real r1, Real r2, Real d) {
    const auto rho2 = [&](Real z) {
        return std::max({0.0, r1 * r1 - z * z, r2 * r2 - (z - d) * (z - d)});
    };
    std::vector<Real> breaks{-r1, r1, d - r2, d + r2};
    if (d > 0.0) breaks.push_back((d * d + r1 * r1 - r2 * r2) / (2.0 * d));
    const Real lo = std::min(-r1, d - r2);
    const Real hi = std::max(r1, d + r2);
    std::erase_if(breaks, [&](Real b) { return b < lo || b > hi; });
    std::sort(breaks.begin(), breaks.end());

    constexpr std::array<Real, 5> kNodes{-0.9061798459386640, -0.5384693101056831, 0.0,
                                         0.5384693101056831, 0.9061798459386640};
    constexpr std::array<Real, 5> kWeights{0.2369268850561891, 0.4786286704993665,
                                           0.5688888888888889, 0.4786286704993665,
                                           0.2369268850561891};
    // Integrals of pi rho^2 z^p (p = 0, 1, 2) and of pi rho^4.
    Real m0 = 0.0, m1 = 0.0, m2 = 0.0, q = 0.0;
    for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
        const Real half = 0.5 * (breaks[b + 1] - breaks[b]);
        const Real mid = 0.5 * (breaks[b + 1] + breaks[b]);
        for (std::size_t g = 0; g < kNodes.size(); ++g) {
            const Real z = mid + half * kNodes[g];
            const Real w = half * kWeights[g];
            const Real area = kPi * rho2(z);
            m0 += w * area;
            m1 += w * area * z;
            m2 += w * area * z * z;
            q += w * kPi * rho2(z) * rho2(z);
        }
    }
    const Real zc = m1 / m0;
    // Disc of radius rho: polar moment pi rho^4 / 2, diametral moment pi rho^4 / 4.
    return {m0, zc, 0.5 * q, 0.25 * q + (m2 - m0 * zc * zc)};
}

/// Closed-form volume of two overlapping spheres minus their lens (Weisstein, "Sphere-Sphere
/// Intersection", MathWorld), a check of the integration above.
Real unionVolumeClosedForm(Real r1, Real r2, Real d) {
    const Real spheres = 4.0 / 3.0 * kPi * (r1 * r1 * r1 + r2 * r2 * r2);
    const Real lens =
        kPi * std::pow(r1 + r2 - d, 2) *
        (d * d + 2.0 * d * r2 - 3.0 * r2 * r2 + 2.0 * d * r1 + 6.0 * r1 * r2 - 3.0 * r1 * r1) /
        (12.0 * d);
    return spheres - lens;
}

/// x in scientific notation, for the measured errors recorded in the test report.
std::string scientific(Real x) {
    std::array<char, 32> text{};
    std::snprintf(text.data(), text.size(), "%.2e", x);
    return text.data();
}

struct PairCase {
    Real r1, r2, d;
};

void PrintTo(const PairCase& c, std::ostream* out) {
    *out << "r1=" << c.r1 << " r2=" << c.r2 << " d=" << c.d;
}

class UnionMassPropertiesPair : public ::testing::TestWithParam<PairCase> {};

// The requirement: volume, centroid and inertia within 0.2% of the analytic union.
constexpr Real kPairTolerance = 2e-3;

TEST_P(UnionMassPropertiesPair, MatchesAnalyticUnion) {
    const PairCase c = GetParam();
    const AxialUnion exact = axialUnion(c.r1, c.r2, c.d);
    ASSERT_NEAR(exact.volume, unionVolumeClosedForm(c.r1, c.r2, c.d), 1e-12 * exact.volume);

    // The pair on a generic axis through a generic point, so that the tensor is full.
    const Vec3 axis = Vec3(0.3, -0.5, 0.81).normalized();
    const Vec3 origin(0.13, -2.1, 1.7);
    const std::vector<Sphere> spheres{{origin, c.r1}, {origin + c.d * axis, c.r2}};
    const Real density = 2650.0;
    const MassProperties props = unionMassProperties(spheres, density);

    const Real mass = density * exact.volume;
    const Vec3 centroid = origin + exact.centroidZ * axis;
    const Mat3 nn = axis * axis.transpose();
    const Mat3 inertia =
        density * (exact.transverseMoment * (Mat3::Identity() - nn) + exact.axialMoment * nn);

    const Real volumeError = std::abs(props.volume / exact.volume - 1.0);
    const Real massError = std::abs(props.mass / mass - 1.0);
    const Real centroidError = (props.centroid - centroid).norm() / std::max(c.r1, c.r2);
    const Real tensorError = (props.inertia - inertia).norm() / inertia.norm();
    // Principal moments, ascending: for a prolate pair the axial one is the smallest.
    const Real axialError =
        std::abs(props.principalMoments[0] / (density * exact.axialMoment) - 1.0);
    const Real transverseError1 =
        std::abs(props.principalMoments[1] / (density * exact.transverseMoment) - 1.0);
    const Real transverseError2 =
        std::abs(props.principalMoments[2] / (density * exact.transverseMoment) - 1.0);
    EXPECT_LT(volumeError, kPairTolerance);
    EXPECT_LT(massError, kPairTolerance);
    EXPECT_LT(centroidError, kPairTolerance);
    EXPECT_LT(tensorError, kPairTolerance);
    EXPECT_LT(axialError, kPairTolerance);
    EXPECT_LT(transverseError1, kPairTolerance);
    EXPECT_LT(transverseError2, kPairTolerance);
    EXPECT_GT(props.voxelSize, 0.0);
    RecordProperty("volumeError", scientific(volumeError));
    RecordProperty("centroidError", scientific(centroidError));
    RecordProperty("tensorError", scientific(tensorError));
    RecordProperty("principalError",
                   scientific(std::max({axialError, transverseError1, transverseError2})));
}

INSTANTIATE_TEST_SUITE_P(
    EqualAndUnequalRadii, UnionMassPropertiesPair,
    ::testing::Values(PairCase{1.0, 1.0, 0.3}, PairCase{1.0, 1.0, 1.0}, PairCase{1.0, 1.0, 1.6},
                      PairCase{1.0, 1.0, 1.95}, PairCase{1.0, 0.6, 0.7}, PairCase{1.0, 0.6, 1.2},
                      PairCase{1.0, 0.6, 1.5},
                      // One sphere nearly containing the other: it sticks out by 2% of r1.
                      PairCase{1.0, 0.5, 0.52}, PairCase{1.0, 0.9, 0.12}));

TEST(UnionMassProperties, SingleSphereIsExact) {
    const Sphere s{Vec3(1.5, -0.25, 3.0), 0.02};
    const Real density = 2650.0;
    const MassProperties props = unionMassProperties(std::span(&s, 1), density);
    const Real volume = 4.0 / 3.0 * kPi * std::pow(0.02, 3);
    const Real moment = 0.4 * density * volume * 0.02 * 0.02;
    EXPECT_DOUBLE_EQ(props.volume, volume);
    EXPECT_DOUBLE_EQ(props.mass, density * volume);
    EXPECT_EQ(props.centroid, s.centre);
    EXPECT_TRUE(props.inertia.isApprox(moment * Mat3::Identity(), 1e-15));
    EXPECT_TRUE(props.principalMoments.isApprox(Vec3::Constant(moment), 1e-15));
    EXPECT_EQ(props.principalAxes, Mat3::Identity());
    EXPECT_EQ(props.voxelSize, 0.0);
}

TEST(UnionMassProperties, UnionInsideOneMemberIsThatMemberExactly) {
    const std::vector<Sphere> spheres{
        {Vec3(0.1, 0.0, 0.0), 0.2}, {Vec3(0.0, 0.0, 0.0), 1.0}, {Vec3(0.0, 0.5, 0.0), 0.5}};
    const MassProperties props = unionMassProperties(spheres, 1.0);
    EXPECT_DOUBLE_EQ(props.volume, 4.0 / 3.0 * kPi);
    EXPECT_EQ(props.centroid, Vec3::Zero());
    EXPECT_DOUBLE_EQ(props.principalMoments[0], 0.4 * props.mass);
    EXPECT_EQ(props.voxelSize, 0.0);
}

/// A fixed, irregular chain of n overlapping spheres (a deterministic random walk).
std::vector<Sphere> irregularClump(int n, std::uint32_t seed) {
    std::uint32_t state = seed;
    const auto uniform = [&state]() {
        state = state * 1664525u + 1013904223u; // Numerical Recipes LCG: portable
        return (static_cast<Real>(state >> 8) + 0.5) / 16777216.0;
    };
    std::vector<Sphere> spheres;
    Vec3 position = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
        const Real radius = 0.01 + 0.015 * uniform();
        spheres.push_back({position, radius});
        const Vec3 step(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5);
        position += 0.02 * step.normalized();
    }
    return spheres;
}

TEST(UnionMassProperties, DefaultToleranceConvergesOnIrregularClump) {
    const std::vector<Sphere> spheres = irregularClump(20, 12345u);
    const MassProperties coarse = unionMassProperties(spheres, 1.0);
    VoxelOptions fine;
    fine.relativeTolerance = 1e-5;
    fine.maxVoxels = std::numeric_limits<std::int64_t>::max();
    const MassProperties reference = unionMassProperties(spheres, 1.0, fine);
    ASSERT_LT(reference.voxelSize, coarse.voxelSize / 8.0);
    const Real volumeError = std::abs(coarse.volume / reference.volume - 1.0);
    const Real inertiaError =
        (coarse.inertia - reference.inertia).norm() / reference.inertia.norm();
    EXPECT_LT(volumeError, 1e-3);
    EXPECT_LT(inertiaError, 1e-3);
    RecordProperty("volumeError", scientific(volumeError));
    RecordProperty("inertiaError", scientific(inertiaError));
}

TEST(UnionMassProperties, IsDeterministic) {
    const std::vector<Sphere> spheres = irregularClump(20, 777u);
    const MassProperties a = unionMassProperties(spheres, 2650.0);
    const MassProperties b = unionMassProperties(spheres, 2650.0);
    EXPECT_EQ(a.volume, b.volume);
    EXPECT_EQ(a.centroid, b.centroid);
    EXPECT_EQ(a.inertia, b.inertia);
    EXPECT_EQ(a.principalAxes, b.principalAxes);
}

TEST(UnionMassProperties, PrincipalAxesAreAProperRotation) {
    const std::vector<Sphere> spheres = irregularClump(20, 4242u);
    const MassProperties props = unionMassProperties(spheres, 1.0);
    const Mat3& axes = props.principalAxes;
    EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((axes.transpose() * axes).isIdentity(1e-12));
    EXPECT_TRUE((axes.transpose() * props.inertia * axes)
                    .isApprox(Mat3(props.principalMoments.asDiagonal()), 1e-12));
    EXPECT_LE(props.principalMoments[0], props.principalMoments[1]);
    EXPECT_LE(props.principalMoments[1], props.principalMoments[2]);
}

TEST(UnionMassProperties, RejectsBadInput) {
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
    const Real inf = std::numeric_limits<Real>::infinity();
    const Sphere good{Vec3::Zero(), 1.0};
    const auto run = [](std::vector<Sphere> spheres, Real density, VoxelOptions options = {}) {
        unionMassProperties(spheres, density, options);
    };
    EXPECT_THROW(run({}, 1.0), InputError);
    EXPECT_THROW(run({good, {Vec3::UnitX(), 0.0}}, 1.0), InputError);
    EXPECT_THROW(run({good, {Vec3::UnitX(), -1.0}}, 1.0), InputError);
    EXPECT_THROW(run({good, {Vec3::UnitX(), nan}}, 1.0), InputError);
    EXPECT_THROW(run({good, {Vec3::UnitX(), inf}}, 1.0), InputError);
    EXPECT_THROW(run({good, {Vec3(nan, 0.0, 0.0), 1.0}}, 1.0), InputError);
    EXPECT_THROW(run({good, {Vec3(0.0, 0.0, inf), 1.0}}, 1.0), InputError);
    EXPECT_THROW(run({good}, 0.0), InputError);
    EXPECT_THROW(run({good}, -2650.0), InputError);
    EXPECT_THROW(run({good}, nan), InputError);
    EXPECT_THROW(run({good}, inf), InputError);
    EXPECT_THROW(run({good}, 1.0, VoxelOptions{0.0}), InputError);
    EXPECT_THROW(run({good}, 1.0, VoxelOptions{nan}), InputError);
    EXPECT_THROW(run({good}, 1.0, VoxelOptions{1e-3, 0}), InputError);
    // A two-sphere union cannot reach 1e-3 on a grid of 1000 cells.
    EXPECT_THROW(run({good, {Vec3::UnitX(), 1.0}}, 1.0, VoxelOptions{1e-3, 1000}), InputError);
}

TEST(UnionMassProperties, BadInputMessageNamesTheSphere) {
    const std::vector<Sphere> spheres{{Vec3::Zero(), 1.0}, {Vec3::UnitX(), -0.5}};
    try {
        unionMassProperties(spheres, 1.0);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("sphere 1"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
    }
}

} // namespace union_mass_properties_test
} // namespace abrade
