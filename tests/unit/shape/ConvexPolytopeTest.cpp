// Half-space intersection: volumes of cut boxes against the exact ones, closure of the
// triangulated surface, and the degenerate cuts.

#include "abrade/shape/ConvexPolytope.hpp"

#include "ShapeFixtures.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace abrade {
namespace convex_polytope_test {

TEST(ConvexPolytope, BoxIsClosedWithItsVolume) {
    const ConvexPolytope box(Vec3(1.0, 2.0, 3.0));
    const TriangleMesh mesh = box.triangulate();
    EXPECT_EQ(test::closedOrientedDefect(mesh), "");
    EXPECT_NEAR(test::signedVolume(mesh), 48.0, 1e-13);
    EXPECT_EQ(mesh.vertices.size(), 8u + 6u); // corners and one centre per face
}

TEST(ConvexPolytope, CornerCutRemovesItsTetrahedron) {
    // x + y + z ≤ 2 cuts the corner (1, 1, 1) of [−1, 1]³ at distance 1 along each edge:
    // the tetrahedron removed has volume 1/6.
    ConvexPolytope cube(Vec3::Ones());
    EXPECT_TRUE(cube.cut(Vec3(1, 1, 1), 2.0 / std::sqrt(3.0)));
    EXPECT_EQ(cube.faceCount(), 7u);
    const TriangleMesh mesh = cube.triangulate();
    EXPECT_EQ(test::closedOrientedDefect(mesh), "");
    EXPECT_NEAR(test::signedVolume(mesh), 8.0 - 1.0 / 6.0, 1e-13);
}

TEST(ConvexPolytope, PlaneThroughVerticesAndEdges) {
    // z ≤ x through the edges x = z = ±1 of the cube: half of it, a triangular prism.
    ConvexPolytope cube(Vec3::Ones());
    EXPECT_TRUE(cube.cut(Vec3(-1, 0, 1), 0.0));
    const TriangleMesh mesh = cube.triangulate();
    EXPECT_EQ(test::closedOrientedDefect(mesh), "");
    EXPECT_NEAR(test::signedVolume(mesh), 4.0, 1e-13);
    EXPECT_EQ(cube.faceCount(), 5u);
}

TEST(ConvexPolytope, ManyCutsGiveTheOctahedron) {
    // The eight planes |x| + |y| + |z| ≤ 1 inside a larger box: the regular octahedron,
    // volume 4/3, with all box faces gone.
    ConvexPolytope p(Vec3(2, 2, 2));
    for (int s = 0; s < 8; ++s)
        p.cut(Vec3(s & 1 ? 1 : -1, s & 2 ? 1 : -1, s & 4 ? 1 : -1), 1.0 / std::sqrt(3.0));
    EXPECT_EQ(p.faceCount(), 8u);
    const TriangleMesh mesh = p.triangulate();
    EXPECT_EQ(test::closedOrientedDefect(mesh), "");
    EXPECT_NEAR(test::signedVolume(mesh), 4.0 / 3.0, 1e-13);
    EXPECT_EQ(mesh.vertices.size(), 6u + 8u);
}

TEST(ConvexPolytope, MissingAndSwallowingPlanes) {
    ConvexPolytope cube(Vec3::Ones());
    EXPECT_FALSE(cube.cut(Vec3::UnitX(), 1.0)); // touches a face only
    EXPECT_FALSE(cube.cut(Vec3::UnitX(), 5.0));
    EXPECT_EQ(cube.faceCount(), 6u);
    EXPECT_THROW(cube.cut(Vec3::UnitX(), -1.0), InputError);
    EXPECT_THROW(cube.cut(Vec3::Zero(), 0.0), InputError);
    EXPECT_THROW(ConvexPolytope(Vec3(1, 0, 1)), InputError);
}

} // namespace convex_polytope_test
} // namespace abrade
