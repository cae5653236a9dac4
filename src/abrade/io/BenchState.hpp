#pragma once
/// Readers for the initial states of the benchmarks shared with YADE and LIGGGHTS
/// (shared/bench/README.md; the formats are defined by shared/bench/common/lattice.py).
/// Files may be plain text or gzip; any deviation from the format throws InputError
/// "FILE:LINE: what was expected".

#include "abrade/core/Types.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace abrade {

/// Spheres in the box [0, L]^2 x [0, H] of cases B1 and B1d.
struct SphereState {
    /// Sphere centres (m).
    std::vector<Vec3> centres;
    /// Sphere radii (m), all > 0.
    std::vector<Real> radii;
    /// Side L of the square base of the box (m).
    Real boxSide = 0;
    /// Height H of the box (m).
    Real boxHeight = 0;
};

/// Reads a sphere state: a header line `# ... N=<n> L=<L> H=<H> ; x y z r [m]` then n lines
/// `x y z r` (blank lines are skipped).
SphereState readSphereState(const std::filesystem::path& path);

/// As readSphereState(), on the (uncompressed) file contents `text`; `sourceName` is the file
/// name used in error messages.
SphereState parseSphereState(std::string_view text, const std::string& sourceName);

/// Clumps of one template in the box [0, L]^2 x [0, H] of case B2. Member k of clump c is the
/// sphere of centre positions[c] + scales[c] * orientations[c] * templateCentres[k] and
/// radius scales[c] * templateRadii[k] (lattice.py b2_spheres).
struct ClumpState {
    /// Template sphere centres (m) at unit scale, as written: about the mean of the centres
    /// (to the file's 10 digits), not about the mass centre of the union.
    std::vector<Vec3> templateCentres;
    /// Template sphere radii (m) at unit scale, all > 0.
    std::vector<Real> templateRadii;
    /// Clump reference points (m).
    std::vector<Vec3> positions;
    /// Body-to-world rotations, normalised (the file's 10 digits leave |q| - 1 ~ 1e-10).
    std::vector<Quat> orientations;
    /// Scale factor of each clump (> 0), applied to template centres and radii.
    std::vector<Real> scales;
    /// Side L of the square base of the box (m).
    Real boxSide = 0;
    /// Height H of the box (m).
    Real boxHeight = 0;
};

/// Reads a B2 clump state as written by `lattice.py b2`: a header line
/// `# B2 NC=<nc> L=<L> H=<H> ; <k> template lines dx dy dz r, then cx cy cz qw qx qy qz scale`,
/// then k template lines `dx dy dz r`, then nc clump lines `cx cy cz qw qx qy qz scale`.
/// A quaternion whose norm is off 1 by more than 1e-6 is rejected.
ClumpState readClumpState(const std::filesystem::path& path);

/// As readClumpState(), on the (uncompressed) file contents `text`; `sourceName` is the file
/// name used in error messages.
ClumpState parseClumpState(std::string_view text, const std::string& sourceName);

} // namespace abrade
