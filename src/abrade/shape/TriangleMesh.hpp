#pragma once
/// Triangulated surfaces (the triaxial membrane, user mesh walls) and their connectivity.

#include "abrade/core/Types.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace abrade {

/// A triangulated surface: vertex positions (m) and triangles given as three vertex indices.
/// The owner (a membrane, a mesh wall) may move the vertices at every step; the triangles,
/// and therefore the MeshTopology built from them, stay fixed.
struct TriangleMesh {
    /// Vertex positions, m.
    std::vector<Vec3> vertices;
    /// Vertex indices of each triangle. Corner k of a triangle is triangles[t][k]; the
    /// orientation (right-hand rule) only matters to callers that need an outward side.
    std::vector<std::array<std::int32_t, 3>> triangles;
};

/// What the narrow phase measures of a triangle (a, b, c) once per candidate and its tests
/// share (triangleShape): the squared edges and triangleCross.
/// The cross product comes first: a callee that loads its first two components as one
/// vector then finds them within one of the caller's stores (with the edges first they
/// straddled two, and the load stalled; perf, session 24).
struct TriangleShape {
    Vec3 cross;         ///< triangleCross(a, b, c), m²
    Real lab, lbc, lca; ///< |b − a|², |c − b|², |a − c|², m²
};

/// The edges of (a, b, c) and (b − a) × (c − a), the right-hand normal times twice the area.
/// The cross product is evaluated as that of the two shortest edges, whose angle is the
/// largest of the triangle (at least 60°), so a needle-shaped triangle keeps an accurate
/// normal. Inline: the narrow phase calls it for every candidate triangle.
inline TriangleShape triangleShape(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a;
    const Vec3 bc = c - b;
    const Vec3 ca = a - c;
    TriangleShape shape{Vec3::Zero(), ab.squaredNorm(), bc.squaredNorm(), ca.squaredNorm()};
    // Every cyclic pair gives the same exact vector: ab × bc = bc × ca = ca × ab
    // = (b − a) × (c − a). Leaving out the longest edge keeps the best-conditioned pair.
    if (shape.lab >= shape.lbc && shape.lab >= shape.lca)
        shape.cross = bc.cross(ca);
    else if (shape.lbc >= shape.lca)
        shape.cross = ca.cross(ab);
    else
        shape.cross = ab.cross(bc);
    return shape;
}

/// (b − a) × (c − a) of the triangle (a, b, c), m² (triangleShape).
inline Vec3 triangleCross(const Vec3& a, const Vec3& b, const Vec3& c) {
    return triangleShape(a, b, c).cross;
}

/// Connectivity of a TriangleMesh: its unique edges, and which triangles and edges meet at
/// each edge and vertex. It depends only on the triangles, not on vertex positions, so it is
/// built once and stays valid while the vertices move. Edge k of a triangle joins its corners
/// k and (k + 1) % 3, matching TriangleRegion::Edge0..Edge2 of closestPointOnTriangle.
class MeshTopology {
public:
    /// Marks the missing second triangle of a boundary edge.
    static constexpr std::int32_t kNone = -1;

    /// An empty topology (no vertices, no triangles).
    MeshTopology() = default;

    /// Builds the topology of `mesh`. Throws InputError if a triangle refers to a vertex
    /// that does not exist, repeats a vertex, or if an edge is shared by more than two
    /// triangles (the surface must be a manifold, possibly with boundary).
    explicit MeshTopology(const TriangleMesh& mesh);

    /// Number of vertices of the mesh it was built from.
    std::int32_t vertexCount() const { return static_cast<std::int32_t>(m_vertexCount); }
    /// Number of triangles of the mesh it was built from.
    std::int32_t triangleCount() const { return static_cast<std::int32_t>(m_triangleEdges.size()); }
    /// Number of unique edges.
    std::int32_t edgeCount() const { return static_cast<std::int32_t>(m_edgeVertices.size()); }

    /// The two vertices of edge e, smaller index first. Edges are numbered in increasing
    /// order of this pair.
    const std::array<std::int32_t, 2>& edgeVertices(std::int32_t e) const {
        return m_edgeVertices[static_cast<std::size_t>(e)];
    }
    /// The triangles sharing edge e, smaller index first; the second is kNone on a boundary.
    const std::array<std::int32_t, 2>& edgeTriangles(std::int32_t e) const {
        return m_edgeTriangles[static_cast<std::size_t>(e)];
    }
    /// The edge ids of triangle t: entry k is the edge joining its corners k and (k + 1) % 3.
    const std::array<std::int32_t, 3>& triangleEdges(std::int32_t t) const {
        return m_triangleEdges[static_cast<std::size_t>(t)];
    }
    /// The triangles that have vertex v as a corner, in increasing order.
    std::span<const std::int32_t> vertexTriangles(std::int32_t v) const;
    /// The edges that end at vertex v, in increasing order.
    std::span<const std::int32_t> vertexEdges(std::int32_t v) const;

private:
    std::size_t m_vertexCount = 0;
    std::vector<std::array<std::int32_t, 2>> m_edgeVertices;
    std::vector<std::array<std::int32_t, 2>> m_edgeTriangles;
    std::vector<std::array<std::int32_t, 3>> m_triangleEdges;
    // Compressed rows: the triangles of vertex v are
    // m_vertexTriangles[m_vertexTriangleStart[v] .. m_vertexTriangleStart[v + 1]), and the
    // same for edges.
    std::vector<std::int32_t> m_vertexTriangleStart{0};
    std::vector<std::int32_t> m_vertexTriangles;
    std::vector<std::int32_t> m_vertexEdgeStart{0};
    std::vector<std::int32_t> m_vertexEdges;
};

} // namespace abrade
