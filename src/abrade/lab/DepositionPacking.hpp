#pragma once
/// Placing clumps without overlap in a vertical cylinder by sequential deposition on a height
/// map: each clump is lowered until it rests on what is already there (docs/sample-preparation.md).

#include "abrade/core/SeededRandom.hpp"
#include "abrade/core/Types.hpp"
#include "abrade/shape/ClumpTemplate.hpp"

#include <span>
#include <vector>

namespace abrade {

/// Where a clump was placed: its centroid and body → world rotation.
struct ClumpPose {
    /// Centroid, m.
    Vec3 position;
    /// Body → world rotation.
    Quat orientation;
};

/// Controls of depositInCylinder.
struct DepositionOptions {
    /// Random poses tried per clump; the lowest resting one is kept (more: denser).
    int trials = 8;
    /// Edge of the height-map cells, as a fraction of the smallest member radius of all the
    /// shapes (the map is conservative, so this only costs density, never overlap).
    Real cellFraction = 1.0;
    /// Gap kept to the wall, the floor and the clumps below, m.
    Real clearance = 1e-4;
};

/// Poses of `shapes` (body frames; placed in the order given) in the cylinder of radius
/// `radius` (m) about the z axis standing on the floor z = 0: for each clump, `trials` random
/// orientations and horizontal positions (inside the cylinder for the clump's extent), each
/// lowered onto the height map of the clumps already placed; the lowest centroid wins. The
/// height map records, per cell, an upper bound of the surface of the placed spheres over the
/// cell, and a candidate sphere clears it over the whole of every cell it covers, so no two
/// spheres overlap and none crosses the wall or the floor. Clumps never hang under an
/// overhang (the pack is looser than a settled one; gravity finishes the job). Throws
/// InputError if a clump is wider than the cylinder.
std::vector<ClumpPose> depositInCylinder(std::span<const ClumpTemplate> shapes, Real radius,
                                         SeededRandom& random,
                                         const DepositionOptions& options = {});

} // namespace abrade
