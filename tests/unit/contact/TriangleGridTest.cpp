// The triangle grid of the mesh broad phase returns exactly the triangles whose bounding
// sphere comes within reach of the query point, each once, on meshes of very different
// shapes: the paper's membrane, an irregular disc, a box and a single far-flung triangle.

#include "abrade/contact/TriangleGrid.hpp"

#include "abrade/contact/ClosestPointOnTriangle.hpp"

#include "abrade/shape/CylinderMesh.hpp"
#include "MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <vector>

namespace abrade {
namespace triangle_grid_test {

struct NamedMesh {
    std::string name;
    TriangleMesh mesh;
};

// The corners of triangle t of `mesh`.
std::array<Vec3, 3> cornersOf(const TriangleMesh& mesh, std::size_t t) {
    const auto& tri = mesh.triangles[t];
    return {mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
            mesh.vertices[std::size_t(tri[2])]};
}

std::vector<NamedMesh> meshes() {
    TriangleMesh apart;
    apart.vertices = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0),  Vec3(0, 1e-3, 0),
                      Vec3(5, 5, 5), Vec3(5, 5.002, 5), Vec3(5.001, 5, 5)};
    apart.triangles = {{0, 1, 2}, {3, 4, 5}};
    return {{"membrane", cylinderMesh(0.15, 0.45, 48, 45)},
            {"ring patch", test::transformed(test::ringPatch(0.01, 7), test::genericRotation(),
                                             Vec3(0.3, -0.2, 0.1))},
            {"box", test::boxMesh(Vec3(-0.1, -0.2, -0.05), Vec3(0.2, 0.1, 0.3))},
            {"two triangles far apart", apart}};
}

TEST(TriangleGrid, BoundingSpheresHoldTheirTriangles) {
    for (const NamedMesh& m : meshes()) {
        TriangleGrid grid;
        grid.build(m.mesh);
        for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
            const std::int32_t id = std::int32_t(t);
            for (const std::int32_t v : m.mesh.triangles[t])
                EXPECT_LE((m.mesh.vertices[std::size_t(v)] - grid.boundCentre(id)).norm(),
                          grid.boundRadius(id) * (1 + 1e-15))
                    << m.name << " triangle " << t;
        }
    }
}

TEST(TriangleGrid, QueryReturnsExactlyTheTrianglesWhoseBoundingSphereIsWithinReach) {
    std::mt19937_64 random(314);
    std::size_t totalFound = 0;
    for (const NamedMesh& m : meshes()) {
        TriangleGrid grid;
        grid.build(m.mesh);
        Vec3 lo = m.mesh.vertices[0], hi = lo;
        for (const Vec3& x : m.mesh.vertices) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        const Vec3 size = hi - lo;
        std::uniform_real_distribution<Real> unit(-0.2, 1.2); // also outside the mesh's box
        std::uniform_real_distribution<Real> reachOf(0, 0.1 * size.norm());
        std::vector<std::int32_t> found;
        for (int q = 0; q < 2000; ++q) {
            const Vec3 centre =
                lo + Vec3(unit(random), unit(random), unit(random)).cwiseProduct(size);
            const Real reach = reachOf(random);
            found.clear();
            grid.query(centre, reach, found);
            std::vector<std::int32_t> sorted = found;
            std::sort(sorted.begin(), sorted.end());
            EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end())
                << m.name << ": a triangle reported twice";
            std::vector<std::int32_t> expected;
            for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
                const std::int32_t id = std::int32_t(t);
                const Real r = reach + grid.boundRadius(id);
                if ((grid.boundCentre(id) - centre).squaredNorm() < r * r) expected.push_back(id);
            }
            ASSERT_EQ(sorted, expected) << m.name << ", query " << q;
            totalFound += found.size();
        }
    }
    EXPECT_GT(totalFound, 10000u); // the queries did hit triangles
}

TEST(TriangleGrid, PlaneDistanceIsALowerBoundOfTheTriangleDistance) {
    std::mt19937_64 random(2718);
    std::uniform_real_distribution<Real> unit(-1, 1);
    int equal = 0;
    for (const NamedMesh& m : meshes()) {
        TriangleGrid grid;
        grid.build(m.mesh);
        for (std::size_t t = 0; t < m.mesh.triangles.size(); t += 7) {
            const auto [a, b, c] = cornersOf(m.mesh, t);
            const std::int32_t id = std::int32_t(t);
            for (int q = 0; q < 20; ++q) {
                const Vec3 x =
                    grid.boundCentre(id) +
                    2 * grid.boundRadius(id) * Vec3(unit(random), unit(random), unit(random));
                const TriangleClosestPoint p = closestPointOnTriangle(x, a, b, c);
                const Real distance = (x - p.point).norm();
                // The distance to the triangle's plane (through its centroid, the centre of
                // its bounding sphere) bounds the distance to the triangle from below.
                const Real planeDistance =
                    std::abs(grid.planeNormal(id).dot(x - grid.boundCentre(id)));
                EXPECT_LE(planeDistance, distance * (1 + 1e-12) + 1e-15)
                    << m.name << " triangle " << t;
                // Over the face the two are the same.
                if (p.region == TriangleRegion::Face) {
                    EXPECT_NEAR(planeDistance, distance, 1e-12 * (1 + distance));
                    ++equal;
                }
            }
        }
    }
    EXPECT_GT(equal, 100);
}

TEST(TriangleGrid, SidePlanesBoundTheTriangleDistanceFromBelow) {
    // m_k·(x − c_t) − h_k never exceeds the distance to the triangle, and equals it for a
    // point in the triangle's plane beside the middle of an edge, where the closest point is
    // on that edge.
    std::mt19937_64 random(31);
    std::uniform_real_distribution<Real> unit(-1, 1);
    int tight = 0;
    for (const NamedMesh& m : meshes()) {
        TriangleGrid grid;
        grid.build(m.mesh);
        for (std::size_t t = 0; t < m.mesh.triangles.size(); t += 5) {
            const std::array<Vec3, 3> corner = cornersOf(m.mesh, t);
            const std::int32_t id = std::int32_t(t);
            const Vec3& c = grid.boundCentre(id);
            const Real size = grid.boundRadius(id);
            const TriangleGrid::SidePlanes& sides = grid.sidePlanes(id);
            const auto expectBelow = [&](const Vec3& x, const char* what) {
                const TriangleClosestPoint p =
                    closestPointOnTriangle(x, corner[0], corner[1], corner[2]);
                const Real distance = (x - p.point).norm();
                for (std::size_t k = 0; k < 3; ++k)
                    EXPECT_LE(sides.normal[k].dot(x - c) - sides.distance[k],
                              distance + 1e-12 * size)
                        << m.name << " triangle " << t << " side " << k << ", " << what;
            };
            for (int q = 0; q < 20; ++q)
                expectBelow(c + 2 * size * Vec3(unit(random), unit(random), unit(random)),
                            "a random point");
            for (std::size_t k = 0; k < 3; ++k) {
                if (sides.normal[k].squaredNorm() == 0) continue;
                // Half the triangle's size beyond the middle of edge k, in its plane.
                const Vec3 beside =
                    0.5 * (corner[k] + corner[(k + 1) % 3]) + 0.5 * size * sides.normal[k];
                expectBelow(beside, "beside an edge");
                const TriangleClosestPoint p =
                    closestPointOnTriangle(beside, corner[0], corner[1], corner[2]);
                if (isEdgeRegion(p.region) && regionIndex(p.region) == int(k)) {
                    EXPECT_NEAR(sides.normal[k].dot(beside - c) - sides.distance[k],
                                (beside - p.point).norm(), 1e-12 * size)
                        << m.name << " triangle " << t << " side " << k;
                    ++tight;
                }
            }
        }
    }
    EXPECT_GT(tight, 100);
}

TEST(TriangleGrid, EmptyMeshFindsNothing) {
    TriangleGrid grid;
    grid.build(TriangleMesh{});
    std::vector<std::int32_t> found;
    grid.query(Vec3::Zero(), 1.0, found);
    EXPECT_TRUE(found.empty());
}

} // namespace triangle_grid_test
} // namespace abrade
