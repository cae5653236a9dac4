#pragma once
/// Turning a clump template into a body of the simulation.

#include "abrade/shape/ClumpTemplate.hpp"
#include "abrade/sim/Simulation.hpp"

namespace abrade {

/// The body of a clump of `shape` (body frame) with uniform `density`, centroid at
/// `position` and body → world rotation `orientation`.
inline BodyDescription placeClump(const ClumpTemplate& shape, Real density, const Vec3& position,
                                  const Quat& orientation, MaterialId material) {
    BodyDescription d;
    d.members = shape.spheres;
    d.mass = density * shape.volume;
    d.principalInertia = density * shape.principalMomentsPerDensity;
    d.position = position;
    d.orientation = orientation;
    d.material = material;
    return d;
}

} // namespace abrade
