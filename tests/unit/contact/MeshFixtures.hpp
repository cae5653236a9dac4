#pragma once
/// Test meshes for the sphere–mesh narrow phase: flat, bent and irregular patches and a box.

#include "abrade/contact/SphereMeshContacts.hpp"
#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace abrade::test {

/// A grid of (iu1 − iu0) × (iv1 − iv0) square cells of side `cell` in parameter space,
/// vertex (i, j) placed at map(i·cell, j·cell), each cell split into two triangles along
/// alternating diagonals (vertices of valence 4 and 8). Triangles are counter-clockwise in
/// (u, v).
TriangleMesh gridMesh(int iu0, int iu1, int iv0, int iv1, Real cell,
                      const std::function<Vec3(Real, Real)>& map);

/// A flat grid in the plane z = 0: cells [iu0, iu1] × [iv0, iv1] of side `cell`.
TriangleMesh flatGrid(int iu0, int iu1, int iv0, int iv1, Real cell);

/// An irregular flat disc in z = 0 around the origin: a centre vertex of valence 20, then
/// rings of 20, 20, 24, 32, 32, 40, 48, 48 vertices at radii ≈ 1..8 cells, each radius and
/// angle jittered from `seed`, adjacent rings joined by a strip of triangles.
TriangleMesh ringPatch(Real cell, std::uint64_t seed);

/// Radius of the largest disc around the origin that ringPatch(cell, ·) always covers.
Real ringPatchInnerRadius(Real cell);

/// The closed box [lo, hi] as 12 outward-oriented triangles (two per face).
TriangleMesh boxMesh(const Vec3& lo, const Vec3& hi);

/// The mesh with every vertex mapped to rotation · x + shift.
TriangleMesh transformed(const TriangleMesh& mesh, const Mat3& rotation, const Vec3& shift);

/// A fixed, generic rotation (no axis aligned with a coordinate axis).
Mat3 genericRotation();

/// 0, 1, ..., triangles − 1: every triangle as a candidate.
std::vector<std::int32_t> allTriangles(const TriangleMesh& mesh);

/// The contacts of one sphere with every triangle of the mesh as a candidate.
std::vector<MeshContact> contactsWithAll(const TriangleMesh& mesh, const MeshTopology& topology,
                                         const Vec3& centre, Real radius);

} // namespace abrade::test
