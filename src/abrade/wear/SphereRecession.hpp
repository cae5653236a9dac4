#pragma once
/// Recession of a worn member sphere into its clump (physics.md §9): the geometry of the
/// paper's abrasion model, as pure functions (docs/wear-geometry.md).

#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"
#include "abrade/wear/RemovedRegion.hpp"

#include <span>

namespace abrade {

/// Controls of recedeSphere.
struct RecessionOptions {
    /// Target accuracy of the removed union volume, as a fraction of the requested volume:
    /// the cells of the ray quadrature are split until three estimated standard errors are
    /// within it. Must be in (0, 0.1].
    Real volumeTolerance = 0.01;
    /// Splits of the touched cells below the polar grid (~0.4 rad) on the first try; each
    /// split halves the cell size. Must be in [0, maxDepth].
    int initialDepth = 3;
    /// Most splits. If the tolerance is not met this fine (or with 40 000 sampled cells),
    /// that result is returned with errorEstimate above a third of the tolerance (no throw:
    /// one event's volume is then a little off, the run goes on). Must be in
    /// [initialDepth, 12].
    int maxDepth = 9;
};

/// Outcome of one recession event. A plain value.
struct RecessionResult {
    /// The member sphere after the event (clump frame).
    Sphere sphere;
    /// Index of the parent in the member list, or -1 for a lone sphere (one that overlaps
    /// no other member), which shrinks concentrically.
    int parent;
    /// Requested volume that could not be removed, m^3 (> 0 only when merged).
    Real leftoverVolume;
    /// True when the member has nothing left to give: it lies inside its parent (already,
    /// or because the recession reached the parent: `sphere` is then the parent), or it is
    /// a lone sphere worn to radius 0. Such a member no longer adds to the union; the caller
    /// should drop it from the clump and carry leftoverVolume on (docs/wear-geometry.md).
    bool merged;
    /// Moments of the removed region, clump frame; region.volume is the union volume
    /// removed, m^3 (the requested volume within the tolerance unless merged).
    RemovedRegion region;
    /// Number of removed-volume evaluations of the quadrature (0 for the exact cases).
    int iterations;
    /// Estimated standard error of region.volume against the true removed union volume,
    /// as a fraction of the requested volume (0 when the result is exact).
    Real errorEstimate;
};

/// The member sphere that member `index` recedes towards: the largest other member whose
/// ball overlaps it (|c_j - c| < r_j + r), not counting members that lie inside it (they
/// add nothing to the union); ties in radius go to the nearest centre, then the lowest
/// index. Returns -1 when no member qualifies (a lone sphere). Throws InputError if index is
/// out of range.
int recessionParent(std::span<const Sphere> members, int index);

/// Recedes member `index` of a clump (members in the clump frame, m) so that the union of
/// the members loses `volume` (m^3, >= 0), following physics.md §9: the member moves
/// towards its parent's centre keeping their intersection circle fixed, r(d) =
/// sqrt((d - a)^2 + rho^2). The move is found from the two-sphere estimate and then an
/// exact-per-ray count of the union volume removed (docs/wear-geometry.md), refined until
/// options.volumeTolerance is met. The removed region lies inside the old member, so only
/// the members overlapping it are looked at. A zero volume changes nothing; a lone sphere
/// shrinks concentrically (exact); a member inside its parent, or one whose protrusion
/// runs out, stops there (merged) and reports the volume it could not remove. The radius
/// stays finite and non-negative, the member never leaves its parent. Deterministic; may
/// run on several threads at once (its work buffers are per thread). Throws InputError on a bad
/// index, a non-finite centre, a non-positive or non-finite radius, a negative or non-finite
/// volume, or bad options.
RecessionResult recedeSphere(std::span<const Sphere> members, int index, Real volume,
                             const RecessionOptions& options = {});

} // namespace abrade
