#pragma once
/// Rigid bodies (clumps of member spheres; a lone sphere is a clump of one), stored as
/// structure-of-arrays. The body frame is the principal frame, origin at the centroid.

#include "abrade/core/Types.hpp"

#include <cstdint>
#include <vector>

namespace abrade {

/// How a body moves: by Newton–Euler, not at all, or at a prescribed velocity.
enum class Motion : std::uint8_t { Free, Fixed, Prescribed };

/// All bodies of a simulation. Owned by Simulation; indices are BodyId.
struct BodyStore {
    // Kinematic state. Velocities and angular momentum live at half steps (leapfrog).
    std::vector<Vec3> position;        ///< centroid, world, m
    std::vector<Quat> orientation;     ///< body → world rotation (unused for a lone sphere)
    std::vector<Vec3> velocity;        ///< m/s
    std::vector<Vec3> angularVelocity; ///< world frame, rad/s
    std::vector<Vec3> angularMomentum; ///< world frame, kg m²/s (clumps)

    // Mass properties.
    std::vector<Real> mass;                 ///< kg
    std::vector<Real> inverseMass;          ///< 1/kg
    std::vector<Vec3> principalInertia;     ///< body-frame principal moments, kg m²
    std::vector<Vec3> inverseInertia;       ///< their inverses
    std::vector<std::uint8_t> isLoneSphere; ///< 1: a single centred sphere, isotropic inertia

    // Loads of the current step.
    std::vector<Vec3> contactForce;  ///< sum of contact forces, N
    std::vector<Vec3> contactTorque; ///< about the centroid, N m
    std::vector<Vec3> appliedForce;  ///< user load (damped like contact forces), N
    std::vector<Vec3> appliedTorque; ///< user load, N m

    std::vector<Motion> motion;

    // Member spheres: a contiguous range of the SphereStore.
    std::vector<SphereId> firstSphere;
    std::vector<std::int32_t> sphereCount;
    std::vector<Real> memberReach;    ///< max distance of a member centre from the centroid, m
    std::vector<Real> boundingRadius; ///< max over members of |offset| + radius, m

    // Where the body was at the last contact-list build (Verlet skin test).
    std::vector<Vec3> positionAtBuild;
    std::vector<Quat> orientationAtBuild;
    /// Bound on how far a member reshaped by wear has left its sphere at the last build (its
    /// shift plus any growth of its radius), summed over the reshapes since, m: counted
    /// against the skin like a displacement (docs/engine.md, "Verlet skin").
    std::vector<Real> reshapeSinceBuild;

    /// Number of bodies.
    std::size_t size() const { return mass.size(); }
};

} // namespace abrade
