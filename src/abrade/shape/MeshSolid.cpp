#include "abrade/shape/MeshSolid.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace abrade {
namespace {

[[noreturn]] void fail(std::string_view source, std::string_view what) {
    throw InputError(fmt::format("{}: {}", source, what));
}

void checkVerticesAndTriangles(const TriangleMesh& mesh, std::string_view source) {
    if (mesh.triangles.empty())
        fail(source, "the mesh has no triangles: expected a closed surface");
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        const Vec3& p = mesh.vertices[v];
        if (!p.allFinite()) {
            fail(source,
                 fmt::format("vertex {} ({}, {}, {}) is not finite", v, p.x(), p.y(), p.z()));
        }
    }
    const auto vertexCount = static_cast<std::int64_t>(mesh.vertices.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        for (const std::int32_t v : tri) {
            if (v < 0 || v >= vertexCount) {
                fail(source, fmt::format("triangle {} refers to vertex {}; expected an index in "
                                         "[0, {})",
                                         t, v, vertexCount));
            }
        }
        for (int k = 0; k < 3; ++k) {
            if (tri[k] == tri[(k + 1) % 3]) {
                fail(source, fmt::format("degenerate triangle {}: vertex {} appears twice in "
                                         "({}, {}, {}), so its area is zero",
                                         t, tri[k], tri[0], tri[1], tri[2]));
            }
        }
        const Vec3& a = mesh.vertices[asIndex(tri[0])];
        const Vec3& b = mesh.vertices[asIndex(tri[1])];
        const Vec3& c = mesh.vertices[asIndex(tri[2])];
        const Real longest2 =
            std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
        if (triangleCross(a, b, c).norm() <= kDegenerateTriangleRelativeArea * longest2) {
            fail(source, fmt::format("degenerate triangle {} (vertices {}, {}, {}): zero area, "
                                     "its corners are collinear",
                                     t, tri[0], tri[1], tri[2]));
        }
    }
}

/// Which way triangle t runs along edge e: +1 from the smaller vertex to the larger.
int direction(const TriangleMesh& mesh, const MeshTopology& topology, std::int32_t t,
              std::int32_t e) {
    const auto& tri = mesh.triangles[asIndex(t)];
    const auto& edges = topology.triangleEdges(t);
    for (int k = 0; k < 3; ++k) {
        if (edges[k] == e) return tri[k] < tri[(k + 1) % 3] ? 1 : -1;
    }
    return 0; // not reached: e is an edge of t by construction of the topology
}

void checkClosedAndOriented(const TriangleMesh& mesh, const MeshTopology& topology,
                            std::string_view source) {
    for (std::int32_t e = 0; e < topology.edgeCount(); ++e) {
        const auto [u, v] = topology.edgeVertices(e);
        const auto [t0, t1] = topology.edgeTriangles(e);
        if (t1 == MeshTopology::kNone) {
            fail(source, fmt::format("open surface: edge between vertices {} and {} belongs to "
                                     "1 triangle ({}); expected 2 (a closed surface)",
                                     u, v, t0));
        }
        const int d0 = direction(mesh, topology, t0, e);
        if (d0 == direction(mesh, topology, t1, e)) {
            const auto from = d0 > 0 ? u : v;
            const auto to = d0 > 0 ? v : u;
            fail(source, fmt::format("inconsistent orientation: triangles {} and {} both run "
                                     "from vertex {} to vertex {} along their shared edge; "
                                     "expected opposite directions (a consistently oriented "
                                     "surface)",
                                     t0, t1, from, to));
        }
    }
}

std::int32_t findRoot(std::vector<std::int32_t>& parent, std::int32_t i) {
    while (parent[asIndex(i)] != i) {
        parent[asIndex(i)] = parent[asIndex(parent[asIndex(i)])]; // path halving
        i = parent[asIndex(i)];
    }
    return i;
}

void checkConnected(const TriangleMesh& mesh, const MeshTopology& topology,
                    std::string_view source) {
    std::vector<std::int32_t> parent(mesh.triangles.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::int32_t e = 0; e < topology.edgeCount(); ++e) {
        const auto [t0, t1] = topology.edgeTriangles(e);
        const std::int32_t r0 = findRoot(parent, t0), r1 = findRoot(parent, t1);
        if (r0 != r1) parent[asIndex(std::max(r0, r1))] = std::min(r0, r1);
    }
    std::size_t pieces = 0;
    for (std::int32_t t = 0; t < topology.triangleCount(); ++t)
        pieces += findRoot(parent, t) == t ? 1 : 0;
    if (pieces > 1) {
        // Each piece could be oriented either way, so the volume of the whole is not defined.
        fail(source, fmt::format("the surface has {} separate pieces; expected one closed "
                                 "surface",
                                 pieces));
    }
}

/// Drops vertices that no triangle uses; returns how many.
std::size_t removeUnusedVertices(TriangleMesh& mesh) {
    std::vector<std::int32_t> newIndex(mesh.vertices.size(), -1);
    for (const auto& tri : mesh.triangles) {
        for (const std::int32_t v : tri)
            newIndex[asIndex(v)] = 0;
    }
    std::vector<Vec3> kept;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        if (newIndex[v] < 0) continue;
        newIndex[v] = static_cast<std::int32_t>(kept.size());
        kept.push_back(mesh.vertices[v]);
    }
    const std::size_t removed = mesh.vertices.size() - kept.size();
    if (removed == 0) return 0;
    for (auto& tri : mesh.triangles) {
        for (std::int32_t& v : tri)
            v = newIndex[asIndex(v)];
    }
    mesh.vertices = std::move(kept);
    return removed;
}

Vec3 boundingBoxCentre(const TriangleMesh& mesh) {
    Vec3 lo = mesh.vertices.front(), hi = mesh.vertices.front();
    for (const Vec3& p : mesh.vertices) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    return 0.5 * (lo + hi);
}

/// Volume integrals of a closed surface about `reference`: volume, first moment and
/// covariance (second moment) tensor, from the signed tetrahedra (reference, a, b, c).
struct VolumeIntegrals {
    Real volume = 0;
    Vec3 first = Vec3::Zero();
    Mat3 covariance = Mat3::Zero();
};

VolumeIntegrals volumeIntegrals(const TriangleMesh& mesh, const Vec3& reference) {
    VolumeIntegrals sums;
    for (const auto& tri : mesh.triangles) {
        const Vec3 a = mesh.vertices[asIndex(tri[0])] - reference;
        const Vec3 b = mesh.vertices[asIndex(tri[1])] - reference;
        const Vec3 c = mesh.vertices[asIndex(tri[2])] - reference;
        // det = 6 x signed volume of the tetrahedron (0, a, b, c); positive when the triangle
        // faces away from the reference point.
        const Real det = a.dot(b.cross(c));
        const Vec3 s = a + b + c;
        sums.volume += det / 6.0;
        sums.first += det / 24.0 * s;
        // Tonon (2004), eq. for the canonical tetrahedron mapped by (a, b, c):
        // integral of x x' = det/120 (aa' + bb' + cc' + ss').
        sums.covariance +=
            det / 120.0 *
            (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
    return sums;
}

} // namespace

ClosedSolid checkClosedSolid(TriangleMesh mesh, std::string_view source) {
    checkVerticesAndTriangles(mesh, source);
    ClosedSolid solid;
    const std::size_t removed = removeUnusedVertices(mesh);
    if (removed > 0) {
        solid.notes.push_back(fmt::format("removed {} vertices that no triangle uses; the "
                                          "others are renumbered",
                                          removed));
    }
    MeshTopology topology;
    try {
        topology = MeshTopology(mesh);
    } catch (const InputError& e) {
        // Only an edge shared by more than two triangles is left to report here.
        fail(source, fmt::format("not a closed solid: {}", e.what()));
    }
    checkClosedAndOriented(mesh, topology, source);
    checkConnected(mesh, topology, source);

    const Real volume = volumeIntegrals(mesh, boundingBoxCentre(mesh)).volume;
    const Real area = surfaceArea(mesh);
    if (std::abs(volume) <= kZeroVolumeRelative * area * std::sqrt(area)) {
        fail(source, fmt::format("zero volume: the closed surface of area {:.6g} m^2 encloses "
                                 "{:.6g} m^3; expected a solid (it is flat, or its sides "
                                 "cancel)",
                                 area, volume));
    }
    if (volume < 0) {
        for (auto& tri : mesh.triangles)
            std::swap(tri[1], tri[2]);
        solid.notes.push_back(fmt::format("the surface was oriented inwards (signed volume "
                                          "{:.6g} m^3); all {} triangles were flipped to face "
                                          "outwards",
                                          volume, mesh.triangles.size()));
    }
    solid.mesh = std::move(mesh);
    return solid;
}

MassProperties solidMassProperties(const TriangleMesh& outwardMesh, Real density) {
    if (outwardMesh.triangles.empty()) {
        throw InputError("solid mass properties: the mesh has no triangles");
    }
    if (!std::isfinite(density) || density <= 0.0) {
        throw InputError(
            fmt::format("density {} kg/m^3, expected a positive finite density", density));
    }
    const Vec3 reference = boundingBoxCentre(outwardMesh);
    const VolumeIntegrals sums = volumeIntegrals(outwardMesh, reference);
    if (!(sums.volume > 0)) {
        throw InputError(fmt::format("solid mass properties: volume {} m^3; expected a closed, "
                                     "outward-oriented surface (see checkClosedSolid)",
                                     sums.volume));
    }
    const Vec3 offset = sums.first / sums.volume;
    // Covariance about the centroid (parallel-axis theorem), then I = tr(C) 1 - C.
    const Mat3 central = sums.covariance - sums.volume * offset * offset.transpose();
    MassProperties props{};
    props.volume = sums.volume;
    props.mass = density * sums.volume;
    props.centroid = reference + offset;
    props.inertia = density * (central.trace() * Mat3::Identity() - central);
    props.voxelSize = 0.0;
    diagonaliseInertia(props);
    return props;
}

Real surfaceArea(const TriangleMesh& mesh) {
    Real area = 0;
    for (const auto& tri : mesh.triangles) {
        area += 0.5 * triangleCross(mesh.vertices[asIndex(tri[0])], mesh.vertices[asIndex(tri[1])],
                                    mesh.vertices[asIndex(tri[2])])
                          .norm();
    }
    return area;
}

TriangleMesh subdivided(const TriangleMesh& mesh) {
    TriangleMesh out;
    out.vertices = mesh.vertices;
    out.triangles.reserve(4 * mesh.triangles.size());
    std::unordered_map<std::uint64_t, std::int32_t> midpoints;
    auto midpoint = [&](std::int32_t u, std::int32_t v) {
        const auto lo = static_cast<std::uint64_t>(std::min(u, v));
        const auto hi = static_cast<std::uint64_t>(std::max(u, v));
        const auto [found, inserted] =
            midpoints.try_emplace(lo << 32 | hi, static_cast<std::int32_t>(out.vertices.size()));
        if (inserted)
            out.vertices.push_back(0.5 * (mesh.vertices[asIndex(u)] + mesh.vertices[asIndex(v)]));
        return found->second;
    };
    for (const auto& tri : mesh.triangles) {
        const std::int32_t ab = midpoint(tri[0], tri[1]);
        const std::int32_t bc = midpoint(tri[1], tri[2]);
        const std::int32_t ca = midpoint(tri[2], tri[0]);
        // Three corner triangles and the middle one, all with the parent's orientation.
        out.triangles.push_back({tri[0], ab, ca});
        out.triangles.push_back({ab, tri[1], bc});
        out.triangles.push_back({ca, bc, tri[2]});
        out.triangles.push_back({ab, bc, ca});
    }
    return out;
}

} // namespace abrade
