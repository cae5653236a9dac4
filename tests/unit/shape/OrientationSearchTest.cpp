// Widths and the smallest square aperture against solids whose answer is known exactly:
// boxes (the sieve size min(W, (W + T)/√2) derived in docs/ballast-shape.md), spheres and
// sphere pairs, a regular tetrahedron (least width between opposite edges) and a fine
// polyhedral ellipsoid (bracketed between the ellipsoid and its inscribed copy).

#include "abrade/shape/OrientationSearch.hpp"

#include "../contact/MeshFixtures.hpp"
#include "ShapeFixtures.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace abrade {
namespace orientation_search_test {

// The searches stop at a 1e-9 rad step; at the kinked optimum of a box the value then lies
// within about (size) × 1e-9 of the exact one. 1e-8 relative leaves room for the slope.
constexpr Real kSearchTolerance = 1e-8;

TriangleMesh rotatedBox(const Vec3& size) {
    return test::transformed(test::boxMesh(-0.5 * size, 0.5 * size), test::genericRotation(),
                             Vec3(0.3, -0.2, 0.7));
}

Real boxSieveSize(Real width, Real thickness) {
    return std::min(width, (width + thickness) / std::sqrt(2.0));
}

struct BoxCase {
    Vec3 size; // L, W, T
    const char* name;
};

class BoxWidths : public ::testing::TestWithParam<BoxCase> {};

TEST_P(BoxWidths, GreatestLeastAndSieveAreExact) {
    const Vec3 s = GetParam().size;
    const SupportSet set = supportOf(rotatedBox(s));

    EXPECT_NEAR(greatestWidth(set).width, s.norm(), 1e-12 * s.norm());

    const DirectionalWidth least = leastWidth(set);
    EXPECT_GE(least.width, s.z() * (1 - 1e-14));
    EXPECT_LE(least.width, s.z() * (1 + kSearchTolerance));
    RecordProperty("leastWidthError", fmt::format("{:.3e}", least.width / s.z() - 1));

    const SquareAperture a = smallestSquareAperture(set);
    const Real exact = boxSieveSize(s.y(), s.z());
    EXPECT_GE(a.side, exact * (1 - 1e-14));
    EXPECT_LE(a.side, exact * (1 + kSearchTolerance)) << "exact " << exact;
    RecordProperty("sieveError", fmt::format("{:.3e}", a.side / exact - 1));
    // The reported orientation is a real one: orthonormal, and the widths along its edges are
    // what the side says.
    EXPECT_NEAR(a.edge1.dot(a.edge2), 0.0, 1e-12);
    EXPECT_NEAR(a.edge1.dot(a.passingDirection), 0.0, 1e-12);
    EXPECT_NEAR(a.edge2.dot(a.passingDirection), 0.0, 1e-12);
    EXPECT_NEAR(std::max(widthAlong(set, a.edge1), widthAlong(set, a.edge2)), a.side, 1e-14);
    // (The passing direction is not unique: a cubical box can tilt from its L axis towards
    // its T axis by some degrees before the T-side width reaches W.)
}

INSTANTIATE_TEST_SUITE_P(
    Boxes, BoxWidths,
    ::testing::Values(BoxCase{Vec3(1.6, 1.2, 1.0), "ballast"}, BoxCase{Vec3(1, 1, 1), "cube"},
                      // T/W = 0.2 < √2 − 1: the box passes diagonally, (W + T)/√2 < W.
                      BoxCase{Vec3(2.0, 1.5, 0.3), "flat"},
                      // T/W just above √2 − 1: W again.
                      BoxCase{Vec3(3.0, 1.0, 0.45), "thin"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(OrientationSearch, SingleSphereIsItsDiameterEveryWay) {
    const std::vector<Sphere> ball{{Vec3(0.1, 0.2, 0.3), 0.02}};
    const SupportSet set = supportOf(ball);
    EXPECT_DOUBLE_EQ(greatestWidth(set).width, 0.04);
    EXPECT_NEAR(leastWidth(set).width, 0.04, 1e-15);
    EXPECT_NEAR(smallestSquareAperture(set).side, 0.04, 1e-15);
}

TEST(OrientationSearch, SpherePairPassesEndOn) {
    // Two spheres of radius r with centres 2d apart along a generic axis: length 2d + 2r,
    // least width 2r, and the pair passes a square of side 2r travelling along its axis.
    const Real r = 0.01, d = 0.006;
    const Vec3 axis = Vec3(1, -2, 0.5).normalized();
    const std::vector<Sphere> pair{{d * axis, r}, {-d * axis, r}};
    const SupportSet set = supportOf(pair);
    EXPECT_NEAR(greatestWidth(set).width, 2 * d + 2 * r, 1e-15);
    const Real least = leastWidth(set).width;
    EXPECT_GE(least, 2 * r * (1 - 1e-14));
    EXPECT_LE(least, 2 * r * (1 + kSearchTolerance));
    const SquareAperture a = smallestSquareAperture(set);
    EXPECT_GE(a.side, 2 * r * (1 - 1e-14));
    EXPECT_LE(a.side, 2 * r * (1 + kSearchTolerance));
    EXPECT_GT(std::abs(a.passingDirection.dot(axis)), 1 - 1e-4);
}

TEST(OrientationSearch, RegularTetrahedronIsThinnestBetweenOppositeEdges) {
    // The least width of a regular tetrahedron is edge/√2, attained between two opposite
    // edges, not at a face: this checks the edge–edge case of the search.
    const Real edge = 0.05;
    const SupportSet set = supportOf(
        test::transformed(test::regularTetrahedron(edge), test::genericRotation(), Vec3(1, 2, 3)));
    EXPECT_NEAR(greatestWidth(set).width, edge, 1e-15);
    const Real exact = edge / std::sqrt(2.0);
    const Real least = leastWidth(set).width;
    EXPECT_GE(least, exact * (1 - 1e-14));
    EXPECT_LE(least, exact * (1 + kSearchTolerance));
    RecordProperty("leastWidthError", fmt::format("{:.3e}", least / exact - 1));
}

TEST(OrientationSearch, EllipsoidWithinItsInscribedBracket) {
    // Semi-axes a ≥ b ≥ c. Exact ellipsoid: least width 2c, greatest 2a, sieve size
    // √(2(b² + c²)) (proof in docs/ballast-shape.md). The polyhedron (vertices on the
    // ellipsoid) lies between the ellipsoid scaled by the inscribed radius ρ of the unit
    // icosphere and the ellipsoid itself, and every measure here is monotone under inclusion
    // and homogeneous of degree one: each lies in [ρ·exact, exact].
    const Vec3 semi(0.8, 0.6, 0.5);
    const TriangleMesh unit = test::icosphere(5);
    const Real rho = test::inscribedRadius(unit);
    ASSERT_GT(rho, 0.9997);
    const SupportSet set = supportOf(
        test::transformed(test::stretched(unit, semi), test::genericRotation(), Vec3::Zero()));

    const auto expectBracketed = [&](Real value, Real exact, const char* what) {
        EXPECT_GE(value, rho * exact * (1 - 1e-12)) << what;
        EXPECT_LE(value, exact * (1 + kSearchTolerance)) << what;
        RecordProperty(what, fmt::format("{:.3e}", value / exact - 1));
    };
    expectBracketed(greatestWidth(set).width, 2 * semi.x(), "greatest");
    expectBracketed(leastWidth(set).width, 2 * semi.z(), "least");
    const Real sieve = std::sqrt(2 * (semi.y() * semi.y() + semi.z() * semi.z()));
    expectBracketed(smallestSquareAperture(set).side, sieve, "sieve");
}

TEST(OrientationSearch, RejectsEmptySetsAndBadOptions) {
    EXPECT_THROW(supportOf(TriangleMesh{}), InputError);
    EXPECT_THROW(supportOf(std::vector<Sphere>{}), InputError);
    EXPECT_THROW(supportOf(std::vector<Sphere>{{Vec3::Zero(), -1.0}}), InputError);
    const SupportSet set = supportOf(test::boxMesh(Vec3::Zero(), Vec3::Ones()));
    OrientationSearchOptions bad;
    bad.coarseDirections = 0;
    EXPECT_THROW(leastWidth(set, bad), InputError);
    bad = {};
    bad.angularTolerance = 0;
    EXPECT_THROW(smallestSquareAperture(set, bad), InputError);
}

} // namespace orientation_search_test
} // namespace abrade
