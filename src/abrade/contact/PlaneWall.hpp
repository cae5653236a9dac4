#pragma once
/// An infinite plane wall: particles live on the side its normal points to.

#include "abrade/core/Types.hpp"

namespace abrade {

/// A rigid plane moving by translation. Its curvature is zero, so a sphere of radius r
/// touching it has R* = r (physics.md §1: R_eff = 2r).
struct PlaneWall {
    Vec3 point;  ///< a point of the plane, m
    Vec3 normal; ///< unit normal pointing into the particle side
    MaterialId material = 0;
    Vec3 velocity = Vec3::Zero(); ///< prescribed translation velocity, m/s
    Vec3 force = Vec3::Zero();    ///< total force the particles exert on the wall this step, N
    Real travelSinceBuild = 0;    ///< distance moved since the last contact-list build, m
};

} // namespace abrade
