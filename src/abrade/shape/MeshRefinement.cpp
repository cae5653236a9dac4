#include "abrade/shape/MeshRefinement.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

namespace abrade {

namespace {

using EdgeKey = std::uint64_t;

EdgeKey edgeKey(std::int32_t a, std::int32_t b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b));
    const auto hi = static_cast<std::uint64_t>(std::max(a, b));
    return lo << 32 | hi;
}

// The triangles on each edge, and the queue of edges by length.
class Bisection {
public:
    explicit Bisection(TriangleMesh& mesh) : m_mesh(mesh) {
        const MeshTopology topology(mesh);
        for (std::int32_t e = 0; e < topology.edgeCount(); ++e) {
            const auto& v = topology.edgeVertices(e);
            const auto& t = topology.edgeTriangles(e);
            if (t[1] == MeshTopology::kNone) {
                throw InputError(fmt::format("mesh refinement: the edge between vertices {} and "
                                             "{} has one triangle; expected a closed surface",
                                             v[0], v[1]));
            }
            m_edges.emplace(edgeKey(v[0], v[1]), t);
            push(v[0], v[1]);
        }
    }

    bool splitLongest() {
        while (!m_queue.empty()) {
            const EdgeKey key = m_queue.top().second;
            m_queue.pop();
            const auto it = m_edges.find(key);
            if (it == m_edges.end()) continue; // split already
            const std::array<std::int32_t, 2> sides = it->second;
            m_edges.erase(it);
            split(key, sides);
            return true;
        }
        return false;
    }

private:
    Vec3& vertex(std::int32_t v) { return m_mesh.vertices[static_cast<std::size_t>(v)]; }
    std::array<std::int32_t, 3>& triangle(std::int32_t t) {
        return m_mesh.triangles[static_cast<std::size_t>(t)];
    }

    void push(std::int32_t a, std::int32_t b) {
        m_queue.push({(vertex(a) - vertex(b)).squaredNorm(), edgeKey(a, b)});
    }

    void attach(std::int32_t a, std::int32_t b, std::int32_t t) {
        auto [it, inserted] =
            m_edges.try_emplace(edgeKey(a, b), std::array<std::int32_t, 2>{t, MeshTopology::kNone});
        if (!inserted) it->second[1] = t;
    }

    void replace(std::int32_t a, std::int32_t b, std::int32_t from, std::int32_t to) {
        auto& sides = m_edges.at(edgeKey(a, b));
        for (std::int32_t& s : sides) {
            if (s == from) s = to;
        }
    }

    void split(EdgeKey key, const std::array<std::int32_t, 2>& sides) {
        const auto a = static_cast<std::int32_t>(key >> 32);
        const auto b = static_cast<std::int32_t>(key & 0xffffffffu);
        const auto m = static_cast<std::int32_t>(m_mesh.vertices.size());
        m_mesh.vertices.push_back(0.5 * (vertex(a) + vertex(b)));
        for (const std::int32_t t : sides) {
            // Rotate the corners so that the split edge is (p, q) in the triangle's own order.
            std::array<std::int32_t, 3> tri = triangle(t);
            while (!((tri[0] == a && tri[1] == b) || (tri[0] == b && tri[1] == a)))
                tri = {tri[1], tri[2], tri[0]};
            const std::int32_t p = tri[0], q = tri[1], c = tri[2];
            const auto added = static_cast<std::int32_t>(m_mesh.triangles.size());
            triangle(t) = {p, m, c};
            m_mesh.triangles.push_back({m, q, c});
            attach(p, m, t);
            attach(m, q, added);
            attach(m, c, t);
            attach(m, c, added);
            replace(q, c, t, added);
            push(m, c);
        }
        push(a, m);
        push(m, b);
    }

    TriangleMesh& m_mesh;
    std::unordered_map<EdgeKey, std::array<std::int32_t, 2>> m_edges;
    // Longest first; equal lengths by the larger key, so the order never depends on hashing.
    std::priority_queue<std::pair<Real, EdgeKey>> m_queue;
};

} // namespace

void refineLongestEdges(TriangleMesh& mesh, std::int32_t targetVertexCount) {
    if (static_cast<std::int64_t>(mesh.vertices.size()) >= targetVertexCount) return;
    Bisection bisection(mesh);
    while (static_cast<std::int64_t>(mesh.vertices.size()) < targetVertexCount) {
        if (!bisection.splitLongest()) break;
    }
}

} // namespace abrade
