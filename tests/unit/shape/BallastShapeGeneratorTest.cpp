// Synthetic ballast stones: deterministic per seed, closed and outward (checked here
// independently of the generator's own check), in the principal frame with the requested
// proportions, angular (a convex polyhedron when irregularity is 0, chipped otherwise), and
// inside the EN 13450 shape limits for 20 seeds.

#include "abrade/shape/BallastShapeGenerator.hpp"

#include "ShapeFixtures.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/shape/ParticleShape.hpp"

#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace abrade {
namespace ballast_shape_generator_test {

// Largest distance of a vertex beyond the plane of any triangle, in units of the size:
// 0 (to rounding) for a convex surface.
Real convexityDefect(const TriangleMesh& mesh) {
    Real worst = 0;
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const Vec3 n = triangleCross(a, mesh.vertices[static_cast<std::size_t>(t[1])],
                                     mesh.vertices[static_cast<std::size_t>(t[2])])
                           .normalized();
        for (const Vec3& x : mesh.vertices)
            worst = std::max(worst, n.dot(x - a));
    }
    return worst;
}

TEST(BallastShapeGenerator, SameSeedSameMeshOtherSeedOtherMesh) {
    BallastShapeParams p;
    p.seed = 11;
    const TriangleMesh a = generateBallastShape(p);
    const TriangleMesh b = generateBallastShape(p);
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.triangles, b.triangles);
    p.seed = 12;
    const TriangleMesh c = generateBallastShape(p);
    EXPECT_NE(a.vertices, c.vertices);
}

TEST(BallastShapeGenerator, ClosedOutwardPrincipalAndProportioned) {
    BallastShapeParams p;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        p.seed = seed;
        const TriangleMesh mesh = generateBallastShape(p);
        EXPECT_EQ(test::closedOrientedDefect(mesh), "") << "seed " << seed;
        EXPECT_GT(test::signedVolume(mesh), 0.0);
        EXPECT_NO_THROW(MeshTopology{mesh});
        EXPECT_EQ(mesh.vertices.size(), static_cast<std::size_t>(p.vertexCount));
        EXPECT_EQ(mesh.triangles.size(), 2 * mesh.vertices.size() - 4); // Euler, genus 0

        const SolidProperties solid = solidProperties(mesh);
        EXPECT_LT(solid.centroid.norm(), 1e-12);
        // Principal frame: the second moment is diagonal.
        const Mat3& c = solid.secondMoment;
        EXPECT_LT(std::max({std::abs(c(0, 1)), std::abs(c(0, 2)), std::abs(c(1, 2))}),
                  1e-12 * c.norm());
        // Extents along x, y, z are exactly L, W, T of the request.
        Vec3 lo = Vec3::Constant(std::numeric_limits<Real>::infinity());
        Vec3 hi = -lo;
        for (const Vec3& x : mesh.vertices) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        const Vec3 extent = hi - lo;
        EXPECT_NEAR(extent.y(), p.width, 1e-12);
        EXPECT_NEAR(extent.x() / extent.z(), p.lengthRatio, 1e-12);
        EXPECT_NEAR(extent.y() / extent.z(), p.widthRatio, 1e-12);
    }
}

TEST(BallastShapeGenerator, OtherProportionsAndSize) {
    BallastShapeParams p;
    p.lengthRatio = 2.2;
    p.widthRatio = 1.5;
    p.width = 0.04;
    p.cutPlanes = 30;
    p.vertexCount = 2000;
    const ShapeMeasures m = measureShape(generateBallastShape(p));
    EXPECT_NEAR(m.width, 0.04, 1e-14);
    EXPECT_NEAR(m.length / m.thickness, 2.2, 1e-10);
    EXPECT_NEAR(m.width / m.thickness, 1.5, 1e-10);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(std::abs(m.principalAxes(k, k)), 1.0, 1e-9) << "axis " << k;
}

TEST(BallastShapeGenerator, ConvexWithoutIrregularityChippedWithIt) {
    BallastShapeParams p;
    p.vertexCount = 1500;
    p.irregularity = 0;
    EXPECT_LT(convexityDefect(generateBallastShape(p)), 1e-12);
    p.irregularity = 1;
    const TriangleMesh chipped = generateBallastShape(p);
    EXPECT_EQ(test::closedOrientedDefect(chipped), "");
    // Chips several percent deep: vertices well outside the planes of chipped triangles.
    EXPECT_GT(convexityDefect(chipped), 5e-3);
    RecordProperty("convexityDefect", fmt::format("{:.3e}", convexityDefect(chipped)));
}

TEST(BallastShapeGenerator, TwentySeedsMeetEn13450ShapeLimits) {
    // EN 13450 ballast: FI ≤ 35 (EN 933-3) and SI ≤ 35 (EN 933-4, non-cubical if L/E > 3).
    // The stronger per-stone criteria tested here make FI = SI = 0 at any scale: L/E ≤ 3,
    // and E/a ≥ 0.64 (not flaky in any EN 933-3 fraction).
    BallastShapeParams p;
    Real worstShapeRatio = 0, worstThicknessRatio = std::numeric_limits<Real>::infinity();
    Real smallestSieveRatio = std::numeric_limits<Real>::infinity();
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        p.seed = seed;
        const ShapeMeasures m = measureShape(generateBallastShape(p));
        EXPECT_FALSE(isNonCubical(m)) << "seed " << seed;
        EXPECT_GE(m.feretThickness / m.sieveSize, kNeverFlakyThicknessRatio) << "seed " << seed;
        // The stone fits its principal box, whose sieve size is W (T/W = 0.83 > √2 − 1), and
        // a square passing it is at least as wide as its least width E.
        EXPECT_LE(m.sieveSize, m.width * (1 + 1e-9)) << "seed " << seed;
        EXPECT_GE(m.sieveSize, m.feretThickness) << "seed " << seed;
        worstShapeRatio = std::max(worstShapeRatio, shapeRatio(m));
        worstThicknessRatio = std::min(worstThicknessRatio, m.feretThickness / m.sieveSize);
        smallestSieveRatio = std::min(smallestSieveRatio, m.sieveSize / m.width);
    }
    RecordProperty("smallestSieveOverWidth", fmt::format("{:.3e}", smallestSieveRatio));
    RecordProperty("largestLoverE", fmt::format("{:.3e}", worstShapeRatio));
    RecordProperty("smallestEoverSieve", fmt::format("{:.3e}", worstThicknessRatio));
}

TEST(BallastShapeGenerator, RejectsOutOfRangeParameters) {
    const auto expectNamed = [](BallastShapeParams p, const std::string& name) {
        try {
            generateBallastShape(p);
            ADD_FAILURE() << name << " accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    BallastShapeParams p;
    p.cutPlanes = 3;
    expectNamed(p, "cutPlanes");
    p = {};
    p.lengthRatio = 1.1; // below widthRatio 1.2
    expectNamed(p, "lengthRatio");
    p = {};
    p.widthRatio = 0.9;
    expectNamed(p, "widthRatio");
    p = {};
    p.irregularity = 1.5;
    expectNamed(p, "irregularity");
    p = {};
    p.vertexCount = 10;
    expectNamed(p, "vertexCount");
    p = {};
    p.width = 0;
    expectNamed(p, "width");
    p = {};
    p.cutDepthSpread = std::nan("");
    expectNamed(p, "cutDepthSpread");
}

} // namespace ballast_shape_generator_test
} // namespace abrade
