#pragma once
/// Member spheres of all bodies, structure-of-arrays with the per-step hot data packed
/// so the contact loop touches one cache line per sphere for geometry.

#include "abrade/core/Types.hpp"

#include <vector>

namespace abrade {

/// World position and radius of a sphere: what the narrow phase reads.
struct SphereGeometry {
    Vec3 position; ///< m
    Real radius;   ///< m
};
static_assert(sizeof(SphereGeometry) == 32, "hot sphere geometry must stay 32 bytes");

/// Velocity of the sphere's centre and the angular velocity of its body.
struct SphereMotion {
    Vec3 velocity;        ///< m/s (rigid-body velocity at the sphere centre)
    Vec3 angularVelocity; ///< rad/s (that of its body)
};
static_assert(sizeof(SphereMotion) == 48, "hot sphere motion must stay 48 bytes");

/// All member spheres. Owned by Simulation; indices are SphereId.
struct SphereStore {
    std::vector<SphereGeometry> geometry; ///< updated from the body after each drift
    std::vector<SphereMotion> motion;     ///< idem
    std::vector<BodyId> body;             ///< owning body
    std::vector<MaterialId> material;
    std::vector<Vec3> localPosition; ///< centre in the body frame, m

    /// Number of spheres.
    std::size_t size() const { return body.size(); }
};

} // namespace abrade
