#pragma once
/// Mass, centroid and inertia of a union of overlapping spheres (each point counted once),
/// by voxel integration; method and convergence rule in docs/mass-properties.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"

#include <cstdint>
#include <span>

namespace abrade {

/// Controls of the voxel integration in unionMassProperties.
struct VoxelOptions {
    /// Target relative accuracy: the volume (and the polar moment of inertia) should lie
    /// within this fraction of the converged value. Must be in (0, 0.1].
    Real relativeTolerance = 1e-3;
    /// Largest voxel grid (cells of the union's bounding box) that may be used; if the
    /// tolerance needs a finer grid, the call throws InputError instead of running for ever.
    std::int64_t maxVoxels = 400'000'000;
};

/// Mass properties of a rigid body, in the frame of its input.
struct MassProperties {
    /// Volume, m^3 (the union: overlaps counted once).
    Real volume;
    /// Mass, kg.
    Real mass;
    /// Centre of mass, m, in the input frame.
    Vec3 centroid;
    /// Inertia tensor about the centroid, input axes, kg m^2.
    Mat3 inertia;
    /// Principal moments of inertia, kg m^2, ascending.
    Vec3 principalMoments;
    /// Principal directions (columns, matching principalMoments) in the input frame; a proper
    /// rotation (det = +1).
    Mat3 principalAxes;
    /// Edge of the voxels of the final resolution, m; 0 when the result is analytic (a
    /// single sphere, or a union that one member sphere contains entirely).
    Real voxelSize;
};

/// Fills props.principalMoments (ascending) and props.principalAxes from props.inertia
/// (SelfAdjointEigenSolver). The axes are made unique for a non-degenerate tensor: the
/// largest component of each of the first two columns is positive and the third is their
/// cross product, so the frame is a proper rotation. Throws NumericalError if the solver
/// fails.
void diagonaliseInertia(MassProperties& props);

/// Mass properties of the union of `spheres` (input frame, m) at uniform `density` (kg/m^3).
/// A voxel whose centre lies in any member counts once (physics.md §3); the voxel size is
/// refined until `options.relativeTolerance` is met. A union equal to one of its members is
/// computed exactly. Deterministic. Throws InputError on an empty list, a non-finite centre,
/// a non-positive or non-finite radius or density, bad options, or when the tolerance would
/// need more than options.maxVoxels voxels.
MassProperties unionMassProperties(std::span<const Sphere> spheres, Real density,
                                   const VoxelOptions& options = {});

} // namespace abrade
