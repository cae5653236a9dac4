#pragma once
/// Caliper widths of a solid and the searches over orientations behind its shape measures:
/// the greatest and least width (EN 933-4 length and thickness) and the smallest square
/// aperture it passes (its sieve size). Method and accuracy in docs/ballast-shape.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <span>
#include <vector>

namespace abrade {

/// What the widths of a solid depend on: points with radii. A mesh gives its vertices with
/// radius 0 (widths of a mesh are those of the convex hull of its vertices); a clump gives
/// its member spheres. A plain value owned by the caller.
struct SupportSet {
    /// Point or sphere centres, m.
    std::vector<Vec3> centres;
    /// Radii, m, one per centre; all zero for a point set.
    std::vector<Real> radii;
};

/// The vertices of `mesh` as a point set. Throws InputError if the mesh has no vertex.
SupportSet supportOf(const TriangleMesh& mesh);
/// The member spheres of a clump. Throws InputError on an empty list or a negative radius.
SupportSet supportOf(std::span<const Sphere> spheres);

/// Width along the unit vector d: the distance between the two planes normal to d that touch
/// the solid, max(c·d + r) − min(c·d − r), m.
Real widthAlong(const SupportSet& set, const Vec3& d);

/// Resolution of the orientation searches: a quasi-uniform grid of directions over a
/// hemisphere, then a local pattern search from the best few grid points.
struct OrientationSearchOptions {
    /// Directions of the coarse hemisphere grid (Fibonacci lattice), > 0.
    int coarseDirections = 1200;
    /// Distinct grid minima refined by the local search, > 0.
    int refineStarts = 6;
    /// The local search stops when its step falls below this angle, rad, > 0.
    Real angularTolerance = 1e-9;
};

/// A width and the direction it is measured along.
struct DirectionalWidth {
    /// Width, m.
    Real width;
    /// Unit direction.
    Vec3 direction;
};

/// The greatest width (the diameter of the set): exact, from the farthest pair of
/// points, max |ci − cj| + ri + rj. O(n²).
DirectionalWidth greatestWidth(const SupportSet& set);

/// The least width over all directions (the thickness of the thinnest slot the solid passes),
/// by the orientation search; each of `hints` (non-zero vectors, e.g. the principal axes) is
/// refined as an extra start. The result is an upper bound of the exact value, within the
/// search resolution of it (docs/ballast-shape.md gives the measured accuracy).
DirectionalWidth leastWidth(const SupportSet& set, const OrientationSearchOptions& options = {},
                            std::span<const Vec3> hints = {});

/// A square aperture and how the solid is held to pass it.
struct SquareAperture {
    /// Side of the square, m.
    Real side;
    /// Direction of travel through the aperture (normal to its plane), unit.
    Vec3 passingDirection;
    /// The two edge directions of the square, unit, orthogonal to each other and to
    /// passingDirection.
    Vec3 edge1, edge2;
};

/// The smallest square aperture the solid passes by translation: the least a over
/// orientations such that the projection onto the aperture plane fits an a × a square, i.e.
/// the least max(width(e1), width(e2)) over orthonormal pairs (e1, e2). For each passing
/// direction the best in-plane angle is found exactly (point sets: the convex hull of the
/// projection, on whose angle intervals both widths are concave sinusoids) or by a fine
/// scan and golden-section refinement (spheres); the passing direction comes from the
/// orientation search, with each of `hints` (non-zero vectors) as an extra start: the
/// principal axes catch the narrow minimum of a box that passes diagonally along its length
/// axis, which no grid point may fall in. An upper bound of the exact value, within the
/// search resolution.
SquareAperture smallestSquareAperture(const SupportSet& set,
                                      const OrientationSearchOptions& options = {},
                                      std::span<const Vec3> hints = {});

} // namespace abrade
