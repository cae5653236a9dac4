// Particle shape measures: exact volume and second moment of meshes, principal dimensions of
// rotated boxes and clumps, and the EN 933-3 / EN 933-4 classifications.

#include "abrade/shape/ParticleShape.hpp"

#include "../contact/MeshFixtures.hpp"
#include "ShapeFixtures.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace abrade {
namespace particle_shape_test {

const Vec3 kShift(0.3, -0.2, 0.7);

TEST(ParticleShape, SolidPropertiesOfARotatedBoxAreExact) {
    const Vec3 s(0.05, 0.03, 0.02);
    const Mat3 r = test::genericRotation();
    const SolidProperties p =
        solidProperties(test::transformed(test::boxMesh(-0.5 * s, 0.5 * s), r, kShift));
    const Real volume = s.prod();
    // Rounding only: 12 tetrahedra, each good to a few units in the last place.
    EXPECT_NEAR(p.volume, volume, 1e-13 * volume);
    EXPECT_LT((p.centroid - kShift).norm(), 1e-15);
    // ∫ x_k² dV over a box of edges s_k about its centre is V s_k² / 12.
    const Mat3 expected = r * Vec3(s.cwiseProduct(s) * volume / 12.0).asDiagonal() * r.transpose();
    EXPECT_LT((p.secondMoment - expected).norm(), 1e-12 * expected.norm());
}

TEST(ParticleShape, SolidPropertiesOfAFineEllipsoidConverge) {
    // Vertices on the ellipsoid: the volume lies between ρ³ and 1 times the exact one.
    const Vec3 semi(0.8, 0.6, 0.5);
    const TriangleMesh unit = test::icosphere(4);
    const Real rho = test::inscribedRadius(unit);
    const SolidProperties p = solidProperties(test::stretched(unit, semi));
    const Real exact = 4.0 / 3.0 * std::numbers::pi * semi.prod();
    EXPECT_LE(p.volume, exact);
    EXPECT_GE(p.volume, rho * rho * rho * exact);
    EXPECT_LT(p.centroid.norm(), 1e-15);
    EXPECT_NEAR(p.volume, test::signedVolume(test::stretched(unit, semi)), 1e-14);
}

TEST(ParticleShape, BoxMeasures) {
    const Vec3 s(0.048, 0.036, 0.030); // L:W:T = 1.6:1.2:1
    const Mat3 r = test::genericRotation();
    const ShapeMeasures m =
        measureShape(test::transformed(test::boxMesh(-0.5 * s, 0.5 * s), r, kShift));
    EXPECT_NEAR(m.volume, s.prod(), 1e-13 * s.prod());
    EXPECT_NEAR(m.length, s.x(), 1e-14);
    EXPECT_NEAR(m.width, s.y(), 1e-14);
    EXPECT_NEAR(m.thickness, s.z(), 1e-14);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(std::abs(m.principalAxes.col(k).dot(r.col(k))), 1.0, 1e-12) << "axis " << k;
    EXPECT_NEAR(m.principalAxes.determinant(), 1.0, 1e-12);
    EXPECT_NEAR(m.feretLength, s.norm(), 1e-15);
    EXPECT_NEAR(m.feretThickness, s.z(), 1e-8 * s.z());
    EXPECT_NEAR(m.sieveSize, s.y(), 1e-8 * s.y());
    EXPECT_NEAR(shapeRatio(m), s.norm() / s.z(), 1e-7);
    EXPECT_FALSE(isNonCubical(m));
}

TEST(ParticleShape, ClumpOfOneSphere) {
    const std::vector<Sphere> ball{{kShift, 0.02}};
    const ShapeMeasures m = measureShape(ball);
    EXPECT_NEAR(m.volume, 4.0 / 3.0 * std::numbers::pi * 8e-6, 1e-18);
    EXPECT_NEAR(m.length, 0.04, 1e-15);
    EXPECT_NEAR(m.width, 0.04, 1e-15);
    EXPECT_NEAR(m.thickness, 0.04, 1e-15);
    EXPECT_NEAR(m.sieveSize, 0.04, 1e-15);
    EXPECT_NEAR(m.feretThickness, 0.04, 1e-15);
}

TEST(ParticleShape, ClumpOfTwoSpheresAlongAnAxis) {
    // Centres ±d on a generic axis: the length axis is that axis, length 2d + 2r, the other
    // two extents 2r; the voxel volume is within its 1e-3 tolerance of the lens formula.
    // The voxel principal axes are a little off the pair axis, so each extent is compared
    // with the exact extent along the axis reported, 2d |axis · e| + 2r.
    const Real r = 0.01, d = 0.006;
    const Vec3 axis = test::genericRotation().col(0);
    const std::vector<Sphere> pair{{kShift + d * axis, r}, {kShift - d * axis, r}};
    const ShapeMeasures m = measureShape(pair);
    const auto extent = [&](int k) {
        return 2 * d * std::abs(axis.dot(m.principalAxes.col(k))) + 2 * r;
    };
    EXPECT_NEAR(m.length, extent(0), 1e-15);
    EXPECT_NEAR(m.width, extent(1), 1e-15);
    EXPECT_NEAR(m.thickness, extent(2), 1e-15);
    EXPECT_NEAR(std::abs(m.principalAxes.col(0).dot(axis)), 1.0, 1e-6);
    // Union of two balls at distance 2d: 2 · (4/3)πr³ − lens, lens = π(4r + 2d)(2r − 2d)²/12.
    const Real lens = std::numbers::pi * (4 * r + 2 * d) * std::pow(2 * r - 2 * d, 2) / 12.0;
    const Real exact = 8.0 / 3.0 * std::numbers::pi * r * r * r - lens;
    EXPECT_NEAR(m.volume, exact, 2e-3 * exact);
    EXPECT_NEAR(m.sieveSize, 2 * r, 1e-8 * r);
}

TEST(ParticleShape, RejectsInvertedMesh) {
    TriangleMesh box = test::boxMesh(Vec3::Zero(), Vec3::Ones());
    for (auto& t : box.triangles)
        std::swap(t[1], t[2]);
    EXPECT_THROW(measureShape(box), InputError);
}

TEST(ParticleShape, FlakinessFractionsFollowEn933Part3) {
    EXPECT_FALSE(flakinessFraction(3.99e-3));
    EXPECT_FALSE(flakinessFraction(100e-3));
    const auto f = flakinessFraction(45e-3);
    ASSERT_TRUE(f);
    EXPECT_DOUBLE_EQ(f->lower, 40e-3);
    EXPECT_DOUBLE_EQ(f->upper, 50e-3);
    EXPECT_DOUBLE_EQ(f->slotWidth(), 25e-3);
    // A sieve size on a boundary belongs to the fraction it is retained in.
    EXPECT_DOUBLE_EQ(flakinessFraction(31.5e-3)->lower, 31.5e-3);
    // The largest slot-to-lower-sieve ratio is that of 12.5/16: 8/12.5 = 0.64.
    Real worst = 0;
    for (Real a = 4e-3; a < 100e-3; a *= 1.001)
        worst = std::max(worst, flakinessFraction(a)->slotWidth() / flakinessFraction(a)->lower);
    EXPECT_DOUBLE_EQ(worst, kNeverFlakyThicknessRatio);
}

TEST(ParticleShape, FlakinessAndShapeIndexOfBoxes) {
    const Vec3 cubical(1.6, 1.2, 1.0), flaky(1.6, 1.2, 0.5), long_(3.5, 1.1, 1.0);
    const auto unit = [](const Vec3& s) { return measureShape(test::boxMesh(-0.5 * s, 0.5 * s)); };
    const ShapeMeasures c = unit(cubical), f = unit(flaky), l = unit(long_);
    // Sieve size W = 1.2 at unit scale; at scale 0.035 it is 42 mm, fraction 40/50, slot 25 mm.
    EXPECT_FALSE(isFlaky(c, 0.035)); // E = 35 mm
    EXPECT_TRUE(isFlaky(f, 0.035));  // E = 17.5 mm < 25 mm
    EXPECT_FALSE(isNonCubical(c));
    EXPECT_TRUE(isNonCubical(l)); // L/E = √(3.5² + 1.1² + 1) / 1 > 3
    EXPECT_THROW(isFlaky(c, 1.0), InputError);

    // Masses 1 : 8 : 27 at scales 0.02, 0.04, 0.06 (sieve sizes 24, 48, 72 mm; slots 12.5,
    // 25, 40 mm). Box f has E = 0.5 s: 10, 20, 30 mm: flaky in all three.
    const std::vector<Real> scales{0.02, 0.04, 0.06};
    EXPECT_DOUBLE_EQ(flakinessIndex(f, scales), 100.0);
    EXPECT_DOUBLE_EQ(flakinessIndex(c, scales), 0.0);
    // A box with E/a = 0.58: 13.92 vs 12.5 (not), 27.84 vs 25 (not), 41.76 vs 40 (not); at
    // scale 0.034 the sieve size is 40.8 mm (slot 25), E = 23.7 mm: flaky.
    const ShapeMeasures m = unit(Vec3(1.6, 1.2, 0.696));
    EXPECT_DOUBLE_EQ(flakinessIndex(m, scales), 0.0);
    const std::vector<Real> mixed{0.02, 0.034};
    const Real flakyMass = std::pow(0.034, 3), total = std::pow(0.02, 3) + flakyMass;
    EXPECT_NEAR(flakinessIndex(m, mixed), 100.0 * flakyMass / total, 1e-12);
    // Shape index over 4–63 mm only: the 72 mm particle (scale 0.06) is not tested.
    EXPECT_DOUBLE_EQ(shapeIndex(l, scales), 100.0);
    EXPECT_DOUBLE_EQ(shapeIndex(c, scales), 0.0);
    EXPECT_THROW(shapeIndex(l, std::vector<Real>{0.06}), InputError);
    EXPECT_DOUBLE_EQ(flakinessIndex(f, std::vector<Real>{0.06}), 100.0);
    EXPECT_THROW(flakinessIndex(c, std::vector<Real>{1.0}), InputError);
}

} // namespace particle_shape_test
} // namespace abrade
