#include "abrade/shape/TriangleMesh.hpp"

#include "../contact/MeshFixtures.hpp"
#include "abrade/core/Error.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <utility>

namespace abrade {
namespace triangle_mesh_test {

using EdgeKey = std::pair<std::int32_t, std::int32_t>;

// The edges of a mesh and their triangles, found the slow way for comparison.
std::map<EdgeKey, std::vector<std::int32_t>> bruteForceEdges(const TriangleMesh& mesh) {
    std::map<EdgeKey, std::vector<std::int32_t>> edges;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            const auto u = tri[k], v = tri[(k + 1) % 3];
            edges[{std::min(u, v), std::max(u, v)}].push_back(static_cast<std::int32_t>(t));
        }
    }
    return edges;
}

// Checks every array of the topology against brute force.
void expectConsistent(const TriangleMesh& mesh, const MeshTopology& topo) {
    const auto edges = bruteForceEdges(mesh);
    ASSERT_EQ(topo.edgeCount(), static_cast<std::int32_t>(edges.size()));
    ASSERT_EQ(topo.triangleCount(), static_cast<std::int32_t>(mesh.triangles.size()));
    ASSERT_EQ(topo.vertexCount(), static_cast<std::int32_t>(mesh.vertices.size()));
    std::int32_t e = 0;
    for (const auto& [key, tris] : edges) {
        EXPECT_EQ(topo.edgeVertices(e)[0], key.first);
        EXPECT_EQ(topo.edgeVertices(e)[1], key.second);
        EXPECT_EQ(topo.edgeTriangles(e)[0], tris[0]);
        EXPECT_EQ(topo.edgeTriangles(e)[1], tris.size() == 2 ? tris[1] : MeshTopology::kNone);
        ++e;
    }
    for (std::int32_t t = 0; t < topo.triangleCount(); ++t) {
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        for (int k = 0; k < 3; ++k) {
            const auto& ends = topo.edgeVertices(topo.triangleEdges(t)[k]);
            EXPECT_EQ(ends[0], std::min(tri[k], tri[(k + 1) % 3]));
            EXPECT_EQ(ends[1], std::max(tri[k], tri[(k + 1) % 3]));
        }
    }
    for (std::int32_t v = 0; v < topo.vertexCount(); ++v) {
        std::vector<std::int32_t> tris, vedges;
        for (std::int32_t t = 0; t < topo.triangleCount(); ++t) {
            const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
            if (std::find(tri.begin(), tri.end(), v) != tri.end()) tris.push_back(t);
        }
        for (std::int32_t i = 0; i < topo.edgeCount(); ++i) {
            if (topo.edgeVertices(i)[0] == v || topo.edgeVertices(i)[1] == v) vedges.push_back(i);
        }
        const auto gotTris = topo.vertexTriangles(v);
        const auto gotEdges = topo.vertexEdges(v);
        EXPECT_EQ(std::vector<std::int32_t>(gotTris.begin(), gotTris.end()), tris);
        EXPECT_EQ(std::vector<std::int32_t>(gotEdges.begin(), gotEdges.end()), vedges);
    }
}

TEST(MeshTopology, GridPatchMatchesBruteForceAndEuler) {
    const TriangleMesh mesh = test::flatGrid(0, 7, 0, 5, 1.0);
    const MeshTopology topo(mesh);
    expectConsistent(mesh, topo);
    // A disc: V − E + F = 1; the boundary of 7 × 5 cells has 24 edges with one triangle.
    EXPECT_EQ(topo.vertexCount() - topo.edgeCount() + topo.triangleCount(), 1);
    int boundary = 0;
    for (std::int32_t e = 0; e < topo.edgeCount(); ++e)
        boundary += topo.edgeTriangles(e)[1] == MeshTopology::kNone;
    EXPECT_EQ(boundary, 24);
}

TEST(MeshTopology, RingPatchHasTheHighValenceCentre) {
    const TriangleMesh mesh = test::ringPatch(1.0, 7);
    const MeshTopology topo(mesh);
    expectConsistent(mesh, topo);
    EXPECT_EQ(topo.vertexTriangles(0).size(), 20u);
    EXPECT_EQ(topo.vertexEdges(0).size(), 20u);
    EXPECT_EQ(topo.vertexCount() - topo.edgeCount() + topo.triangleCount(), 1);
}

TEST(MeshTopology, ClosedBoxIsASphereTopologically) {
    const TriangleMesh mesh = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 2, 3));
    const MeshTopology topo(mesh);
    expectConsistent(mesh, topo);
    EXPECT_EQ(topo.edgeCount(), 18);
    EXPECT_EQ(topo.vertexCount() - topo.edgeCount() + topo.triangleCount(), 2);
    for (std::int32_t e = 0; e < topo.edgeCount(); ++e)
        EXPECT_NE(topo.edgeTriangles(e)[1], MeshTopology::kNone);
}

TEST(MeshTopology, UnusedVertexHasEmptyRows) {
    TriangleMesh mesh;
    mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 5, 5)};
    mesh.triangles = {{0, 1, 2}};
    const MeshTopology topo(mesh);
    expectConsistent(mesh, topo);
    EXPECT_TRUE(topo.vertexTriangles(3).empty());
    EXPECT_TRUE(topo.vertexEdges(3).empty());
}

TEST(MeshTopology, RejectsBadConnectivity) {
    TriangleMesh mesh;
    mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
    mesh.triangles = {{0, 1, 5}};
    EXPECT_THROW(MeshTopology{mesh}, InputError);
    mesh.triangles = {{0, -1, 2}};
    EXPECT_THROW(MeshTopology{mesh}, InputError);
    mesh.triangles = {{0, 1, 1}};
    EXPECT_THROW(MeshTopology{mesh}, InputError);
    // Three triangles on the edge (0, 1): not a manifold.
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    EXPECT_THROW(MeshTopology{mesh}, InputError);
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
    EXPECT_NO_THROW(MeshTopology{mesh});
}

TEST(TriangleCross, EqualsTheCrossProductForAnyVertexOrder) {
    const Vec3 a(0.3, -1.2, 2.0), b(1.7, 0.4, -0.5), c(-0.8, 2.2, 1.1);
    const Vec3 expected = (b - a).cross(c - a);
    for (const auto& got : {triangleCross(a, b, c), triangleCross(b, c, a), triangleCross(c, a, b)})
        EXPECT_LT((got - expected).norm(), 1e-14 * expected.norm());
    EXPECT_LT((triangleCross(a, c, b) + expected).norm(), 1e-14 * expected.norm());
}

TEST(TriangleCross, NeedleKeepsAnAccurateNormal) {
    // A needle 1 long and 1e-9 wide in a generic plane. Two long, nearly parallel edges
    // would cancel to a relative error of ~1e-16 / 1e-9 = 1e-7; the short edge (exact by
    // Sterbenz's lemma) times a long one keeps it at roundoff. Reference: (b − a) × (c − b) of
    // the same vertices in long double (64-bit mantissa), also free of the cancellation.
    const Mat3 rot = test::genericRotation();
    const Vec3 shift(0.3, -0.2, 0.1);
    const Vec3 a = rot * Vec3(0, 0, 0) + shift;
    const Vec3 b = rot * Vec3(1, 0, 0) + shift;
    const Vec3 c = rot * Vec3(1, 1e-9, 0) + shift;
    using Vec3L = Eigen::Matrix<long double, 3, 1>;
    const Vec3L al = a.cast<long double>(), bl = b.cast<long double>(), cl = c.cast<long double>();
    const Vec3L ref = (bl - al).cross(cl - bl);
    const Vec3 n = triangleCross(a, b, c);
    const long double err = (n.cast<long double>() - ref).norm();
    EXPECT_LT(static_cast<double>(err / ref.norm()), 1e-12);
}

} // namespace triangle_mesh_test
} // namespace abrade
