#pragma once
/// Closest point of a triangle to a point, with the Voronoi region it lies in.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <cstdint>

namespace abrade {

/// Voronoi region of a triangle (a, b, c) = corners 0, 1, 2 that holds a closest point.
/// Edge k joins corners k and (k + 1) % 3 (the MeshTopology::triangleEdges convention).
enum class TriangleRegion : std::uint8_t { Face, Edge0, Edge1, Edge2, Vertex0, Vertex1, Vertex2 };

/// True for Edge0, Edge1 and Edge2.
constexpr bool isEdgeRegion(TriangleRegion r) {
    return r == TriangleRegion::Edge0 || r == TriangleRegion::Edge1 || r == TriangleRegion::Edge2;
}
/// True for Vertex0, Vertex1 and Vertex2.
constexpr bool isVertexRegion(TriangleRegion r) {
    return r == TriangleRegion::Vertex0 || r == TriangleRegion::Vertex1 ||
           r == TriangleRegion::Vertex2;
}
/// The edge or corner number k (0, 1, 2) of an edge or vertex region; 0 for Face.
constexpr int regionIndex(TriangleRegion r) {
    if (isEdgeRegion(r)) return static_cast<int>(r) - static_cast<int>(TriangleRegion::Edge0);
    if (isVertexRegion(r)) return static_cast<int>(r) - static_cast<int>(TriangleRegion::Vertex0);
    return 0;
}

/// The closest point of a triangle to a query point.
struct TriangleClosestPoint {
    /// The closest point, m.
    Vec3 point;
    /// Its barycentric coordinates (weights of corners 0, 1, 2; non-negative, sum 1). In an
    /// edge region the weight of the opposite corner is exactly 0; in a vertex region the
    /// weight of that corner is exactly 1 and the point is that corner, bit for bit.
    Vec3 barycentric;
    /// The region of the triangle the point lies in.
    TriangleRegion region;
};

/// Closest point of the triangle (a, b, c) to p. The face is tested first, with barycentric
/// coordinates from sub-triangle areas measured along the triangle normal; when the projection
/// of p falls outside, the nearest point of the one or two edge segments it lies beyond is
/// taken, each segment clamped to its ends. A sliver whose largest angle has a sine below 1e-8 (so
/// that its normal would be inaccurate) is treated as its three edges only, which costs at most
/// 1e-8 of its shortest edge in distance. Accuracy otherwise: the edge vectors carry a roundoff
/// of ε X (ε = 2.2e-16, X = |p| + size), so the normal of a triangle whose smallest height is h
/// tilts by ε X / h, and a face point, its distance and its barycentric coordinates (times the
/// size) are good to ε X size / h: roundoff for a well-shaped triangle, 2e-8 X for
/// h = 1e-8 size. Edge and vertex results are good to ε X. See docs/sphere-mesh-contact.md.
TriangleClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                            const Vec3& c);

/// The same, given triangleShape(a, b, c), which a caller that has measured the triangle
/// already passes on instead of measuring it again (the same result, bit for bit).
TriangleClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                            const Vec3& c, const TriangleShape& shape);

} // namespace abrade
