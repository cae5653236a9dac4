#pragma once
/// Narrow phase between a sphere and a triangle mesh: pure geometry, no forces.
/// The rule (one contact per local minimum of the distance) is explained in
/// docs/sphere-mesh-contact.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace abrade {

/// The kind of mesh feature a contact point lies on.
enum class MeshFeature : std::uint8_t { Face, Edge, Vertex };

/// Tolerance of the local-minimum tests, dimensionless: the largest cosine between the
/// contact direction and an in-plane direction into a neighbouring face (or along an edge)
/// that still counts as "not pointing there". Roundoff in that cosine is ~1e-16 times the
/// coordinate magnitude over the sphere–surface distance (1e-13 for a 0.3 m membrane and
/// a 0.3 mm gap); 1e-9 is far above it and far below any angle that matters mechanically.
/// docs/sphere-mesh-contact.md gives the argument.
inline constexpr Real kMeshAngleTolerance = 1e-9;

/// Two accepted contacts of one sphere whose points are closer than this times
/// kMeshAngleTolerance times the radius are one contact seen from two features. A point
/// accepted within the tolerance lies at most sqrt(2) kMeshAngleTolerance times the distance
/// from the true local minimum, so 4 covers any pair with a margin.
inline constexpr Real kMeshMergeFactor = 4;

/// One contact between a sphere and a triangle mesh.
struct MeshContact {
    /// Unit normal from the mesh surface point towards the sphere centre.
    Vec3 normal;
    /// Overlap = radius − distance from the centre to `point`, m; always > 0.
    Real overlap;
    /// Closest point on the mesh surface, m.
    Vec3 point;
    /// A triangle that owns `point`.
    std::int32_t triangle;
    /// Barycentric coordinates of `point` in `triangle` (weights of its corners 0, 1, 2),
    /// for interpolating vertex velocities.
    Vec3 barycentric;
    /// The feature `point` lies on.
    MeshFeature feature;
    /// Triangle id (Face), MeshTopology edge id (Edge) or vertex id (Vertex).
    std::int32_t featureIndex;
};

/// True when the sphere (centre, radius) lies farther than its radius from the plane of the
/// triangle (a, b, c) whose triangleShape is `shape`, and so cannot touch it (the distance to
/// the plane is a lower bound of the distance to the triangle): a dot product where
/// closestPointOnTriangle costs several and branches. Conservative, so that every triangle it
/// rejects the closest point would also find out of reach: the plane distance must exceed the
/// radius by a millionth of (radius + |centre − a|₁), far above the roundoff of the normal
/// (triangleCross: ε over the sine of the largest angle), and a sliver (twice its area below
/// 1e-4 of its longest edge squared) is never rejected.
/// Inline, so that the shape its caller has just measured stays in registers: called, it
/// read the shape's cross product back from the caller's stack across two of its stores, and
/// the load stalled (a third of its time; perf, session 24).
inline bool sphereBeyondTrianglePlane(const Vec3& centre, Real radius, const Vec3& a,
                                      const TriangleShape& shape) {
    const Vec3& n = shape.cross;
    const Vec3 offset = centre - a;
    const Real n2 = n.squaredNorm();
    const Real height = n.dot(offset);
    const Real reach = radius + 1e-6 * (radius + offset.cwiseAbs().sum());
    if (!(height * height > reach * reach * n2)) return false;
    // A sliver: its normal carries a roundoff of ε over the sine of its largest angle, which
    // is at least |n| / (longest edge)², so its plane is not trusted. (Asked only of a plane
    // that would reject the sphere: two thirds of the membrane's candidates cross theirs.)
    const Real longest2 = std::max({shape.lab, shape.lbc, shape.lca});
    return !(n2 < 1e-8 * longest2 * longest2);
}

/// Appends to `out` the contacts of one sphere (centre m, radius m) with one mesh, looking only
/// at `candidateTriangles`, which must include every triangle closer to the centre than
/// `radius` (a superset is fine, repeats too). `topology` must have been built from `mesh`'s
/// triangles. The mesh is two-sided: a normal points to whichever side the centre is on.
/// A closest point is kept if it is a local minimum of the distance over the surface (faces
/// always; an edge or vertex only if the sphere does not lie over a neighbouring face or along
/// an edge), then duplicates of one minimum are merged, keeping a face before an edge before a
/// vertex. Contacts are appended in that order of preference, then by decreasing overlap; the
/// result does not depend on the order of the candidates. Allocates nothing beyond `out`.
void sphereMeshContacts(const TriangleMesh& mesh, const MeshTopology& topology, const Vec3& centre,
                        Real radius, std::span<const std::int32_t> candidateTriangles,
                        std::vector<MeshContact>& out);

} // namespace abrade
