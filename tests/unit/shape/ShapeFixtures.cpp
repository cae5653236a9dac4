#include "ShapeFixtures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace abrade::test {

TriangleMesh icosphere(int levels) {
    const Real g = (1.0 + std::sqrt(5.0)) / 2.0;
    TriangleMesh mesh;
    for (const Vec3& v : {Vec3(-1, g, 0), Vec3(1, g, 0), Vec3(-1, -g, 0), Vec3(1, -g, 0),
                          Vec3(0, -1, g), Vec3(0, 1, g), Vec3(0, -1, -g), Vec3(0, 1, -g),
                          Vec3(g, 0, -1), Vec3(g, 0, 1), Vec3(-g, 0, -1), Vec3(-g, 0, 1)})
        mesh.vertices.push_back(v.normalized());
    mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                      {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                      {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> midpoints;
        const auto midpoint = [&](std::int32_t a, std::int32_t b) {
            const auto key = std::minmax(a, b);
            const auto it = midpoints.find(key);
            if (it != midpoints.end()) return it->second;
            const auto m = static_cast<std::int32_t>(mesh.vertices.size());
            mesh.vertices.push_back((mesh.vertices[static_cast<std::size_t>(a)] +
                                     mesh.vertices[static_cast<std::size_t>(b)])
                                        .normalized());
            midpoints.emplace(key, m);
            return m;
        };
        std::vector<std::array<std::int32_t, 3>> finer;
        for (const auto& t : mesh.triangles) {
            const std::int32_t ab = midpoint(t[0], t[1]);
            const std::int32_t bc = midpoint(t[1], t[2]);
            const std::int32_t ca = midpoint(t[2], t[0]);
            finer.push_back({t[0], ab, ca});
            finer.push_back({ab, t[1], bc});
            finer.push_back({ca, bc, t[2]});
            finer.push_back({ab, bc, ca});
        }
        mesh.triangles = std::move(finer);
    }
    return mesh;
}

Real inscribedRadius(const TriangleMesh& mesh) {
    Real r = std::numeric_limits<Real>::infinity();
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
        const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
        r = std::min(r, std::abs((b - a).cross(c - a).normalized().dot(a)));
    }
    return r;
}

TriangleMesh regularTetrahedron(Real edge) {
    // Alternate corners of a cube of side edge/√2.
    const Real h = edge / (2.0 * std::sqrt(2.0));
    TriangleMesh mesh;
    mesh.vertices = {Vec3(h, h, h), Vec3(h, -h, -h), Vec3(-h, h, -h), Vec3(-h, -h, h)};
    mesh.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    return mesh;
}

TriangleMesh stretched(const TriangleMesh& mesh, const Vec3& s) {
    TriangleMesh out = mesh;
    for (Vec3& x : out.vertices)
        x = x.cwiseProduct(s);
    return out;
}

std::string closedOrientedDefect(const TriangleMesh& mesh) {
    std::map<std::pair<std::int32_t, std::int32_t>, int> directed;
    std::vector<char> used(mesh.vertices.size(), 0);
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size())
                return "a triangle refers to a missing vertex";
            used[static_cast<std::size_t>(t[k])] = 1;
            ++directed[{t[k], t[(k + 1) % 3]}];
        }
    }
    for (const auto& [edge, count] : directed) {
        if (count != 1) return "a directed edge occurs more than once";
        const auto reverse = directed.find({edge.second, edge.first});
        if (reverse == directed.end()) return "an edge has no opposite triangle";
    }
    if (std::find(used.begin(), used.end(), 0) != used.end()) return "an unused vertex";
    return {};
}

Real signedVolume(const TriangleMesh& mesh) {
    Real sum = 0;
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
        const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
        sum += a.dot(b.cross(c));
    }
    return sum / 6.0;
}

} // namespace abrade::test
