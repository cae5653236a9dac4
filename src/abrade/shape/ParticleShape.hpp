#pragma once
/// Shape measures of one particle (a closed mesh or a clump of spheres): volume, principal
/// dimensions, the caliper length and thickness of EN 933-4, the sieve size, and the
/// flakiness (EN 933-3) and shape index (EN 933-4) classifications built on them.
/// Definitions and references in docs/ballast-shape.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/OrientationSearch.hpp"
#include "abrade/shape/Sphere.hpp"
#include "abrade/shape/TriangleMesh.hpp"
#include "abrade/shape/UnionMassProperties.hpp"

#include <optional>
#include <span>

namespace abrade {

/// Volume, centroid and second moment of a closed solid of unit density.
struct SolidProperties {
    /// Volume, m³ (signed: positive for an outward-oriented closed mesh).
    Real volume;
    /// Centroid, m, in the frame of the input.
    Vec3 centroid;
    /// Second moment about the centroid, ∫ (x − g)(x − g)ᵀ dV, m⁵, input axes. Its
    /// eigenvectors are the principal axes of inertia (I = tr(C)·1 − C).
    Mat3 secondMoment;
};

/// Exact SolidProperties of the solid bounded by a closed triangle mesh, by the divergence
/// theorem: the sum over triangles of the signed tetrahedra they span with a reference point.
/// The mesh is not checked for closure; an open or inverted mesh gives a meaningless or
/// negative volume.
SolidProperties solidProperties(const TriangleMesh& mesh);

/// Shape measures of a particle; all lengths in m, in the frame of the input.
struct ShapeMeasures {
    /// Volume, m³ (mesh: exact; clump: voxel integration of the union).
    Real volume;
    /// Centroid, m.
    Vec3 centroid;
    /// Principal axes of inertia as columns, ordered as length, width, thickness (det = +1).
    Mat3 principalAxes;
    /// Extents along the principal axes, L ≥ W ≥ T, m: the edges of the principal-frame
    /// bounding box.
    Real length, width, thickness;
    /// EN 933-4 particle length L: the greatest distance between two parallel planes
    /// tangent to the particle (its diameter), m. Exact.
    Real feretLength;
    /// EN 933-4 particle thickness E: the least distance between two parallel planes tangent
    /// to the particle, m. From the orientation search.
    Real feretThickness;
    /// Normal of the two planes that give feretThickness, unit.
    Vec3 thicknessDirection;
    /// Sieve size: the smallest square aperture the particle passes, m (smallestSquareAperture).
    Real sieveSize;
    /// How the particle passes that aperture.
    SquareAperture passage;
};

/// Shape measures of the solid bounded by a closed, outward-oriented mesh. Throws InputError
/// if the mesh is empty or its volume is not positive (inverted or open).
ShapeMeasures measureShape(const TriangleMesh& mesh, const OrientationSearchOptions& search = {});

/// Shape measures of a clump: the union of `spheres` (volume and axes by unionMassProperties,
/// widths exact for the spheres). Throws InputError as unionMassProperties does.
ShapeMeasures measureShape(std::span<const Sphere> spheres,
                           const OrientationSearchOptions& search = {},
                           const VoxelOptions& voxels = {});

/// EN 933-4: a particle is non-cubical when L/E exceeds this ratio.
inline constexpr Real kNonCubicalRatio = 3.0;

/// The EN 933-4 ratio L/E = feretLength / feretThickness (dimensionless, scale free).
inline Real shapeRatio(const ShapeMeasures& m) {
    return m.feretLength / m.feretThickness;
}

/// EN 933-4: true if L/E > 3.
inline bool isNonCubical(const ShapeMeasures& m) {
    return shapeRatio(m) > kNonCubicalRatio;
}

/// A particle size fraction d/D of EN 933-3, apertures in m: a particle whose sieve size a
/// satisfies lower ≤ a < upper belongs to it.
struct SizeFraction {
    /// Lower test sieve d, m.
    Real lower;
    /// Upper test sieve D, m.
    Real upper;
    /// Width of the bar-sieve slot of the fraction, D/2, m.
    Real slotWidth() const { return 0.5 * upper; }
};

/// The EN 933-3 fraction (4/5, 5/6.3, ..., 80/100 mm) holding a particle of sieve size a (m),
/// or nothing outside 4–100 mm, where the standard does not apply.
std::optional<SizeFraction> flakinessFraction(Real sieveSize);

/// The largest slot-to-sieve ratio over the EN 933-3 fractions, max D/(2d) = 16/25: a shape
/// with E/a at least this is not flaky at any scale.
inline constexpr Real kNeverFlakyThicknessRatio = 0.64;

/// EN 933-3: a particle is flaky when it passes the bar sieve of its fraction, i.e. when its
/// least width E is below the slot width D/2. `unit` holds the measures at scale 1 and the
/// particle is the shape scaled by `scale`. Throws InputError if the scaled sieve size is
/// outside 4–100 mm.
bool isFlaky(const ShapeMeasures& unit, Real scale);

/// EN 933-3 flakiness index FI, % by mass: the mass of flaky particles over the mass of the
/// particles tested (sieve size within 4–100 mm), for copies of one shape at the given
/// scales (mass ∝ scale³). Throws InputError if no particle is within 4–100 mm.
Real flakinessIndex(const ShapeMeasures& unit, std::span<const Real> scales);

/// EN 933-4 shape index SI, % by mass: the mass of non-cubical particles (L/E > 3) over the
/// mass of the particles tested (sieve size within 4–63 mm, the scope of EN 933-4:2008), for
/// copies of one shape at the given scales. For one shape it is 0 or 100. Throws InputError
/// if no particle is within 4–63 mm.
Real shapeIndex(const ShapeMeasures& unit, std::span<const Real> scales);

} // namespace abrade
