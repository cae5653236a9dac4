// Longest-edge bisection: conforming and closed, exact vertex count, the solid unchanged, and
// Rosenberg & Stenger's angle bound (the smallest angle never below half the initial one).

#include "abrade/shape/MeshRefinement.hpp"

#include "../contact/MeshFixtures.hpp"
#include "ShapeFixtures.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace abrade {
namespace mesh_refinement_test {

Real smallestAngle(const TriangleMesh& mesh) {
    Real least = std::numeric_limits<Real>::infinity();
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[k])];
            const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[(k + 1) % 3])];
            const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[(k + 2) % 3])];
            least = std::min(least, std::atan2((b - a).cross(c - a).norm(), (b - a).dot(c - a)));
        }
    }
    return least;
}

Real longestEdge(const TriangleMesh& mesh) {
    Real longest = 0;
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            longest = std::max(longest, (mesh.vertices[static_cast<std::size_t>(t[k])] -
                                         mesh.vertices[static_cast<std::size_t>(t[(k + 1) % 3])])
                                            .norm());
        }
    }
    return longest;
}

TEST(MeshRefinement, BoxStaysTheSameClosedSolid) {
    const Vec3 lo(-0.5, -0.3, -0.2), hi(0.7, 0.3, 0.2);
    const TriangleMesh box = test::boxMesh(lo, hi);
    TriangleMesh mesh = box;
    refineLongestEdges(mesh, 1000);
    EXPECT_EQ(mesh.vertices.size(), 1000u);
    EXPECT_EQ(test::closedOrientedDefect(mesh), "");
    const Real volume = (hi - lo).prod();
    EXPECT_NEAR(test::signedVolume(mesh), volume, 1e-14);
    // Every new vertex on the surface of the box.
    for (const Vec3& x : mesh.vertices) {
        const Real inside = std::min((x - lo).minCoeff(), (hi - x).minCoeff());
        EXPECT_NEAR(inside, 0.0, 1e-15);
    }
    EXPECT_GE(smallestAngle(mesh), 0.5 * smallestAngle(box) - 1e-12);
    EXPECT_LT(longestEdge(mesh), 0.12 * longestEdge(box));
    RecordProperty("smallestAngleDeg",
                   fmt::format("{:.2f}", smallestAngle(mesh) * 180 / std::numbers::pi));
}

TEST(MeshRefinement, DeterministicAndNoOpBelowTheCount) {
    TriangleMesh a = test::icosphere(1), b = test::icosphere(1);
    refineLongestEdges(a, 500);
    refineLongestEdges(b, 500);
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.triangles, b.triangles);
    TriangleMesh c = test::icosphere(1);
    refineLongestEdges(c, 10);
    EXPECT_EQ(c.vertices.size(), test::icosphere(1).vertices.size());
}

TEST(MeshRefinement, RejectsOpenSurface) {
    TriangleMesh open = test::boxMesh(Vec3::Zero(), Vec3::Ones());
    open.triangles.pop_back();
    EXPECT_THROW(refineLongestEdges(open, 100), InputError);
}

} // namespace mesh_refinement_test
} // namespace abrade
