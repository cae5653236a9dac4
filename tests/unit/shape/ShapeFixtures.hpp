#pragma once
/// Test solids with known shape measures, and an independent check that a mesh is a closed,
/// consistently oriented manifold.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <string>

namespace abrade::test {

/// The unit icosahedron subdivided `levels` times (each triangle into four, new vertices
/// pushed out to the unit sphere), outward oriented: 10·4^levels + 2 vertices.
TriangleMesh icosphere(int levels);

/// Radius of the largest origin-centred ball inside icosphere(levels): the least distance
/// from the origin to the plane of a triangle.
Real inscribedRadius(const TriangleMesh& unitSphere);

/// The regular tetrahedron of edge `edge` centred at the origin, outward oriented.
TriangleMesh regularTetrahedron(Real edge);

/// The mesh with every vertex scaled by s_k along axis k.
TriangleMesh stretched(const TriangleMesh& mesh, const Vec3& s);

/// Empty if every directed edge of `mesh` occurs exactly once and its reverse exactly once
/// (a closed, edge-manifold, consistently oriented surface) and every vertex is used;
/// otherwise what is wrong.
std::string closedOrientedDefect(const TriangleMesh& mesh);

/// Signed volume of the mesh by (1/6) Σ a·(b × c), m³, independent of solidProperties.
Real signedVolume(const TriangleMesh& mesh);

} // namespace abrade::test
