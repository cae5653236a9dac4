#pragma once
/// Synthetic crushed-stone particles: angular closed meshes with set proportions, from a
/// seed. Method in docs/ballast-shape.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <cstdint>

namespace abrade {

/// Parameters of generateBallastShape. The defaults give a cubical railway-ballast stone
/// (L:W:T = 1.6:1.2:1, EN 13450 shape limits met with a wide margin).
struct BallastShapeParams {
    /// Seed of the random draws; equal seeds give bit-identical meshes.
    std::uint64_t seed = 1;
    /// Number of fracture planes cutting the stone, in [4, 200].
    int cutPlanes = 16;
    /// Length over thickness L/T of the principal-frame extents, ≥ widthRatio.
    Real lengthRatio = 1.6;
    /// Width over thickness W/T of the principal-frame extents, ≥ 1.
    Real widthRatio = 1.2;
    /// How much deeper than tangent to the proportioning ellipsoid a plane may cut, as a
    /// fraction of the ellipsoid's support distance, in [0, 0.6]; deeper cuts make larger,
    /// more varied fracture faces.
    Real cutDepthSpread = 0.35;
    /// Departure from a convex polyhedron, in [0, 1]: shallow concave chips (up to six, each
    /// at most 6% of the local radius deep) and a faint waviness of the faces (≤ 1%); 0 gives
    /// the convex polyhedron.
    Real irregularity = 0.5;
    /// Number of vertices of the result (the fracture faces are subdivided by longest-edge
    /// bisection until it is reached), in [500, 2'000'000].
    std::int32_t vertexCount = 4000;
    /// Principal-frame width W of the result, m, > 0. The other extents follow from the ratios.
    Real width = 1.0;
};

/// Throws InputError naming the first parameter of `params` that is out of range.
void validateBallastShapeParams(const BallastShapeParams& params);

/// A closed, outward-oriented, edge-manifold triangle mesh of a crushed stone, in its
/// principal frame: centroid at the origin, principal axes of inertia along x (length), y
/// (width) and z (thickness), with extents exactly lengthRatio : widthRatio : 1 scaled to
/// W = width. Built as the intersection of cutPlanes half-spaces whose normals are spread
/// over the sphere and whose planes touch (or cut into) an ellipsoid of the requested
/// proportions, subdivided, dented radially about the centroid (which keeps the surface
/// embedded), then stretched along its principal axes to the exact ratios. Deterministic for
/// a seed (SeededRandom). Throws InputError for bad parameters.
TriangleMesh generateBallastShape(const BallastShapeParams& params);

} // namespace abrade
