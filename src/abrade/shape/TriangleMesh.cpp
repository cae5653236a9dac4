#include "abrade/shape/TriangleMesh.hpp"

#include "abrade/core/Error.hpp"

#include <algorithm>
#include <fmt/core.h>
#include <limits>

namespace abrade {

namespace {

// One side of a triangle, before the sides of all triangles are grouped into edges.
struct Side {
    std::int32_t low;
    std::int32_t high;
    std::int32_t triangle;
    std::int32_t corner; // the side joins corners `corner` and (corner + 1) % 3
};

} // namespace

MeshTopology::MeshTopology(const TriangleMesh& mesh) : m_vertexCount(mesh.vertices.size()) {
    constexpr auto kMaxIndex = static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
    if (mesh.vertices.size() > kMaxIndex || 3 * mesh.triangles.size() > kMaxIndex) {
        throw InputError(fmt::format("triangle mesh: {} vertices and {} triangles; 32-bit "
                                     "indices allow at most {} vertices and {} triangles",
                                     mesh.vertices.size(), mesh.triangles.size(), kMaxIndex,
                                     kMaxIndex / 3));
    }
    const auto vertexCount = static_cast<std::int32_t>(mesh.vertices.size());
    const auto triangleCount = static_cast<std::int32_t>(mesh.triangles.size());

    std::vector<Side> sides;
    sides.reserve(3 * mesh.triangles.size());
    for (std::int32_t t = 0; t < triangleCount; ++t) {
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        for (int k = 0; k < 3; ++k) {
            if (tri[k] < 0 || tri[k] >= vertexCount) {
                throw InputError(fmt::format("triangle mesh: triangle {} refers to vertex {}; "
                                             "expected an index in [0, {})",
                                             t, tri[k], vertexCount));
            }
        }
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
            throw InputError(fmt::format("triangle mesh: triangle {} has vertices ({}, {}, {}); "
                                         "expected three different vertices",
                                         t, tri[0], tri[1], tri[2]));
        }
        for (std::int32_t k = 0; k < 3; ++k) {
            const std::int32_t u = tri[k];
            const std::int32_t v = tri[(k + 1) % 3];
            sides.push_back({std::min(u, v), std::max(u, v), t, k});
        }
    }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
        if (x.low != y.low) return x.low < y.low;
        if (x.high != y.high) return x.high < y.high;
        return x.triangle < y.triangle;
    });

    m_triangleEdges.assign(mesh.triangles.size(), {kNone, kNone, kNone});
    for (std::size_t i = 0; i < sides.size();) {
        std::size_t j = i + 1;
        while (j < sides.size() && sides[j].low == sides[i].low && sides[j].high == sides[i].high)
            ++j;
        if (j - i > 2) {
            throw InputError(fmt::format("triangle mesh: the edge between vertices {} and {} is "
                                         "shared by {} triangles ({}, {}, {}, ...); expected at "
                                         "most two (a manifold surface)",
                                         sides[i].low, sides[i].high, j - i, sides[i].triangle,
                                         sides[i + 1].triangle, sides[i + 2].triangle));
        }
        const auto e = static_cast<std::int32_t>(m_edgeVertices.size());
        m_edgeVertices.push_back({sides[i].low, sides[i].high});
        m_edgeTriangles.push_back({sides[i].triangle, j - i == 2 ? sides[i + 1].triangle : kNone});
        for (std::size_t s = i; s < j; ++s) {
            m_triangleEdges[static_cast<std::size_t>(sides[s].triangle)]
                           [static_cast<std::size_t>(sides[s].corner)] = e;
        }
        i = j;
    }

    // Compressed rows by counting sort; filling in increasing triangle and edge order keeps
    // each row sorted.
    const auto rows = static_cast<std::size_t>(vertexCount);
    m_vertexTriangleStart.assign(rows + 1, 0);
    m_vertexEdgeStart.assign(rows + 1, 0);
    for (const auto& tri : mesh.triangles) {
        for (const std::int32_t v : tri)
            ++m_vertexTriangleStart[static_cast<std::size_t>(v) + 1];
    }
    for (const auto& edge : m_edgeVertices) {
        for (const std::int32_t v : edge)
            ++m_vertexEdgeStart[static_cast<std::size_t>(v) + 1];
    }
    for (std::size_t v = 0; v < rows; ++v) {
        m_vertexTriangleStart[v + 1] += m_vertexTriangleStart[v];
        m_vertexEdgeStart[v + 1] += m_vertexEdgeStart[v];
    }
    m_vertexTriangles.resize(static_cast<std::size_t>(m_vertexTriangleStart[rows]));
    m_vertexEdges.resize(static_cast<std::size_t>(m_vertexEdgeStart[rows]));
    std::vector<std::int32_t> fill(m_vertexTriangleStart.begin(), m_vertexTriangleStart.end() - 1);
    for (std::int32_t t = 0; t < triangleCount; ++t) {
        for (const std::int32_t v : mesh.triangles[static_cast<std::size_t>(t)])
            m_vertexTriangles[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = t;
    }
    fill.assign(m_vertexEdgeStart.begin(), m_vertexEdgeStart.end() - 1);
    for (std::int32_t e = 0; e < edgeCount(); ++e) {
        for (const std::int32_t v : m_edgeVertices[static_cast<std::size_t>(e)])
            m_vertexEdges[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = e;
    }
}

std::span<const std::int32_t> MeshTopology::vertexTriangles(std::int32_t v) const {
    const auto i = static_cast<std::size_t>(v);
    const auto begin = static_cast<std::size_t>(m_vertexTriangleStart[i]);
    const auto end = static_cast<std::size_t>(m_vertexTriangleStart[i + 1]);
    return {m_vertexTriangles.data() + begin, end - begin};
}

std::span<const std::int32_t> MeshTopology::vertexEdges(std::int32_t v) const {
    const auto i = static_cast<std::size_t>(v);
    const auto begin = static_cast<std::size_t>(m_vertexEdgeStart[i]);
    const auto end = static_cast<std::size_t>(m_vertexEdgeStart[i + 1]);
    return {m_vertexEdges.data() + begin, end - begin};
}

} // namespace abrade
