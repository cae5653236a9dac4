#pragma once
/// Closed triangulated surfaces as solids: validity checks, mass properties by the divergence
/// theorem, and refinement. Method and thresholds in docs/clump-generation.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"
#include "abrade/shape/UnionMassProperties.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace abrade {

/// A triangle counts as degenerate (zero area) when twice its area is at most this fraction
/// of its longest edge squared, i.e. its height is below 1e-12 of its longest edge: its
/// corners are collinear to round-off.
inline constexpr Real kDegenerateTriangleRelativeArea = 1e-12;

/// A closed surface encloses zero volume when |volume| is at most this fraction of
/// area^(3/2) (a sphere has 0.094, a plate of thickness t and side L about 0.35 t / L), i.e.
/// it is flat or cancels itself to within round-off.
inline constexpr Real kZeroVolumeRelative = 1e-9;

/// A surface mesh accepted by checkClosedSolid, with what the check changed.
struct ClosedSolid {
    /// The surface, oriented outwards (corners counter-clockwise seen from outside), every
    /// vertex used by a triangle. Owned by the caller.
    TriangleMesh mesh;
    /// One sentence per change made to the input (vertices removed, orientation flipped);
    /// empty if the input was used as it was.
    std::vector<std::string> notes;
};

/// Checks that `mesh` bounds a solid and returns it oriented outwards. `source` (a file
/// name) begins every message. Requires: at least one triangle; finite vertices; vertex
/// indices in range; no degenerate triangle (repeated vertex, or zero area by
/// kDegenerateTriangleRelativeArea); closed (every edge belongs to exactly two triangles);
/// consistently oriented (those two triangles traverse the edge in opposite directions);
/// one connected piece; non-zero volume (kZeroVolumeRelative). A mesh consistently
/// oriented inwards (negative volume) is flipped, and vertices that no triangle uses are
/// removed, each with a note. Self-intersection is not checked. Throws InputError
/// "SOURCE: <defect>", e.g. "open surface: edge between vertices 3 and 7 belongs to 1
/// triangle (triangle 4)".
ClosedSolid checkClosedSolid(TriangleMesh mesh, std::string_view source);

/// Volume, centroid and inertia of the homogeneous solid (density kg/m^3) bounded by a closed,
/// outward-oriented surface (one accepted by checkClosedSolid), exact for the polyhedron:
/// the divergence theorem applied as a sum of signed tetrahedra (reference point, triangle),
/// each contributing its volume, first moment and covariance
/// det/120 (aa' + bb' + cc' + (a+b+c)(a+b+c)') (Tonon 2004, J. Math. Stat. 1:8-11; the same
/// integrals as Eberly 2002, "Polyhedral Mass Properties (Revisited)", and Mirtich 1996).
/// voxelSize is 0 (no voxels). The reference point is the bounding-box centre, so that
/// round-off does not grow with the distance of the mesh from the origin.
MassProperties solidMassProperties(const TriangleMesh& outwardMesh, Real density);

/// Total area of the triangles, m^2.
Real surfaceArea(const TriangleMesh& mesh);

/// The mesh with every triangle split into four at its edge midpoints (vertices shared along
/// common edges): the same surface, about four times the vertices, orientation kept. The
/// original vertices keep their indices; the new ones follow.
TriangleMesh subdivided(const TriangleMesh& mesh);

} // namespace abrade
