#include "abrade/contact/SphereMeshContacts.hpp"

#include "abrade/contact/ClosestPointOnTriangle.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace abrade {

namespace {

// Unit vector in the plane of triangle (start, end, opposite), perpendicular to the edge
// (start, end) and pointing into the triangle; zero for a degenerate triangle, which then
// constrains nothing. Inlined: returned from a call, the vector came back through memory and
// its caller's load of it stalled on the callee's stores (perf, session 24).
[[gnu::always_inline]] inline Vec3 inwardPerpendicular(const Vec3& start, const Vec3& end,
                                                       const Vec3& opposite) {
    const Vec3 edge = end - start;
    const Vec3 across = opposite - start;
    const Real len2 = edge.squaredNorm();
    const Vec3 w = len2 > 0 ? Vec3(across - (across.dot(edge) / len2) * edge) : across;
    const Real norm = w.norm();
    return norm > 0 ? Vec3(w / norm) : Vec3::Zero();
}

const Vec3& vertexOf(const TriangleMesh& mesh, std::int32_t v) {
    return mesh.vertices[static_cast<std::size_t>(v)];
}

const std::array<std::int32_t, 3>& cornersOf(const TriangleMesh& mesh, std::int32_t t) {
    return mesh.triangles[static_cast<std::size_t>(t)];
}

// An edge point is a local minimum unless the direction d to the centre leans over one of the
// adjacent faces, i.e. has a positive component along the face's inward edge perpendicular
// (equivalently d·m ≥ −eps for the outward perpendicular m; docs/sphere-mesh-contact.md).
bool edgeIsLocalMinimum(const TriangleMesh& mesh, const MeshTopology& topology, std::int32_t e,
                        const Vec3& d) {
    const auto [v0, v1] = topology.edgeVertices(e);
    for (const std::int32_t t : topology.edgeTriangles(e)) {
        if (t == MeshTopology::kNone) continue;
        const auto& tri = cornersOf(mesh, t);
        // The corner that is not on the edge.
        const std::int32_t o = tri[0] != v0 && tri[0] != v1   ? tri[0]
                               : tri[1] != v0 && tri[1] != v1 ? tri[1]
                                                              : tri[2];
        const Vec3 w =
            inwardPerpendicular(vertexOf(mesh, v0), vertexOf(mesh, v1), vertexOf(mesh, o));
        if (d.dot(w) > kMeshAngleTolerance) return false;
    }
    return true;
}

// A vertex is a local minimum unless d has a positive component along one of its edges
// (moving along that edge brings the surface closer), or d lies over one of its faces, i.e.
// inside the corner wedge of that face by more than the tolerance on both sides. For exact
// arithmetic the edge test implies the face test; the face test bounds how far from the true
// minimum a vertex accepted within the tolerance can be when a corner is nearly straight.
bool vertexIsLocalMinimum(const TriangleMesh& mesh, const MeshTopology& topology, std::int32_t v,
                          const Vec3& d) {
    const Vec3& p = vertexOf(mesh, v);
    for (const std::int32_t e : topology.vertexEdges(v)) {
        const auto& ends = topology.edgeVertices(e);
        const Vec3 u = vertexOf(mesh, ends[0] == v ? ends[1] : ends[0]) - p;
        if (d.dot(u) > kMeshAngleTolerance * u.norm()) return false;
    }
    for (const std::int32_t t : topology.vertexTriangles(v)) {
        const auto& tri = cornersOf(mesh, t);
        const int k = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
        const Vec3& p1 = vertexOf(mesh, tri[(k + 1) % 3]);
        const Vec3& p2 = vertexOf(mesh, tri[(k + 2) % 3]);
        if (d.dot(inwardPerpendicular(p, p1, p2)) > kMeshAngleTolerance &&
            d.dot(inwardPerpendicular(p, p2, p1)) > kMeshAngleTolerance)
            return false;
    }
    return true;
}

// Strict order of preference among the accepted contacts of one sphere: faces (whose normal
// is the exact face normal) before edges before vertices, then larger overlap, then smaller
// ids. Being total, it makes the merge independent of the order of the candidates.
bool preferred(const MeshContact& x, const MeshContact& y) {
    if (x.feature != y.feature) return x.feature < y.feature;
    if (x.overlap != y.overlap) return x.overlap > y.overlap;
    if (x.featureIndex != y.featureIndex) return x.featureIndex < y.featureIndex;
    return x.triangle < y.triangle;
}

} // namespace

void sphereMeshContacts(const TriangleMesh& mesh, const MeshTopology& topology, const Vec3& centre,
                        Real radius, std::span<const std::int32_t> candidateTriangles,
                        std::vector<MeshContact>& out) {
    assert(topology.triangleCount() == static_cast<std::int32_t>(mesh.triangles.size()));
    const std::size_t first = out.size();
    const Real radius2 = radius * radius;

    for (const std::int32_t t : candidateTriangles) {
        const auto& tri = cornersOf(mesh, t);
        const Vec3& a = vertexOf(mesh, tri[0]);
        const Vec3& b = vertexOf(mesh, tri[1]);
        const Vec3& c = vertexOf(mesh, tri[2]);
        // Measured once for the plane test, the closest point and the face normal.
        const TriangleShape shape = triangleShape(a, b, c);
        // Most candidates of a step lie within the skin but touch nothing.
        if (sphereBeyondTrianglePlane(centre, radius, a, shape)) continue;
        const TriangleClosestPoint closest = closestPointOnTriangle(centre, a, b, c, shape);
        const Vec3 gap = centre - closest.point;
        const Real dist2 = gap.squaredNorm();
        if (!(dist2 < radius2)) continue;

        MeshContact contact{};
        contact.point = closest.point;
        contact.triangle = t;
        contact.barycentric = closest.barycentric;
        if (closest.region == TriangleRegion::Face) {
            // The face normal itself, not the roundoff-tilted gap direction: on a flat patch
            // every face contact then has the same normal to the last bit of the normal.
            const Vec3 n = shape.cross.normalized();
            const Real height = n.dot(centre - a);
            contact.normal = height < 0 ? Vec3(-n) : n;
            contact.overlap = radius - std::abs(height);
            contact.feature = MeshFeature::Face;
            contact.featureIndex = t;
        } else {
            const Real dist = std::sqrt(dist2);
            // A centre exactly on the surface has no direction to it: take the face normal.
            const Vec3 d = dist > 0 ? Vec3(gap / dist) : shape.cross.normalized();
            const int k = regionIndex(closest.region);
            if (isEdgeRegion(closest.region)) {
                const std::int32_t e = topology.triangleEdges(t)[static_cast<std::size_t>(k)];
                if (!edgeIsLocalMinimum(mesh, topology, e, d)) continue;
                contact.feature = MeshFeature::Edge;
                contact.featureIndex = e;
            } else {
                const std::int32_t v = tri[static_cast<std::size_t>(k)];
                if (!vertexIsLocalMinimum(mesh, topology, v, d)) continue;
                contact.feature = MeshFeature::Vertex;
                contact.featureIndex = v;
            }
            contact.normal = d;
            contact.overlap = radius - dist;
        }
        if (contact.overlap > 0) out.push_back(contact);
    }

    // Merge the reports of one minimum: the same edge or vertex seen from several triangles,
    // a point on a shared boundary reported as a face by two triangles, or a face point and
    // an edge or vertex accepted within the tolerance next to it.
    const auto begin = out.begin() + static_cast<std::ptrdiff_t>(first);
    std::sort(begin, out.end(), preferred);
    const Real mergeDistance = kMeshMergeFactor * kMeshAngleTolerance * radius;
    const Real mergeDistance2 = mergeDistance * mergeDistance;
    std::size_t kept = first;
    for (std::size_t i = first; i < out.size(); ++i) {
        bool duplicate = false;
        for (std::size_t j = first; j < kept && !duplicate; ++j)
            duplicate = (out[i].point - out[j].point).squaredNorm() <= mergeDistance2;
        if (!duplicate) out[kept++] = out[i];
    }
    out.resize(kept);
}

} // namespace abrade
