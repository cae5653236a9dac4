#pragma once
/// The part of a clump worn away by one recession event, as moments, and the update of the
/// clump's mass properties by it (docs/wear-geometry.md).

#include "abrade/core/Types.hpp"
#include "abrade/shape/UnionMassProperties.hpp"

namespace abrade {

/// Geometric moments of a removed region, in the frame of the clump's member spheres
/// (the frame of the member list that was receded). A plain value.
struct RemovedRegion {
    /// Volume, m^3 (>= 0).
    Real volume = 0.0;
    /// First moment: integral of x dV over the region, m^4.
    Vec3 firstMoment = Vec3::Zero();
    /// Second moment about the frame's origin: integral of x x^T dV, m^5 (symmetric).
    Mat3 secondMoment = Mat3::Zero();
};

/// The mass properties of a body after `region` (moments in the body's frame, as `props`)
/// is cut out of it at uniform `density` (kg/m^3): volume and mass decrease, the centroid
/// moves, the inertia is taken about the new centroid (parallel-axis theorem, worked about
/// the old centroid so that nothing is lost to cancellation) and re-diagonalised with
/// diagonaliseInertia. props.voxelSize is kept: the result is as accurate as `props` and
/// the region's moments. Throws InputError if density is not positive and finite, if the
/// region's volume is negative or not finite, or if it is not smaller than props.volume.
MassProperties withRegionRemoved(const MassProperties& props, const RemovedRegion& region,
                                 Real density);

} // namespace abrade
