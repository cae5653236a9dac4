#pragma once
/// Refinement of a triangle mesh by longest-edge bisection.

#include "abrade/shape/TriangleMesh.hpp"

#include <cstdint>

namespace abrade {

/// Splits the longest edge of `mesh` at its midpoint, again and again, until the mesh has
/// `targetVertexCount` vertices. Each split cuts both triangles on the edge in two
/// (conforming, orientation kept), and the globally longest edge is always the longest of
/// its triangles, so this is Rivara's longest-edge bisection: the smallest angle never falls
/// below half the smallest angle of the input. New vertices lie on the old triangles, so a
/// planar face stays planar and a crease stays sharp. Ties between equal lengths are broken
/// by the vertex indices: the result is deterministic. Throws InputError if the mesh is not
/// a manifold (MeshTopology) or has boundary edges; a target below the current count leaves
/// the mesh as it is.
void refineLongestEdges(TriangleMesh& mesh, std::int32_t targetVertexCount);

} // namespace abrade
