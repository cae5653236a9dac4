#pragma once
/// A member sphere of a clump, in whatever frame its owner states.

#include "abrade/core/Types.hpp"

namespace abrade {

/// A sphere: centre (m) in the frame of the owning container, radius (m, > 0).
/// A plain value; the container (a clump template, an input list) owns it.
struct Sphere {
    /// Centre, m, in the frame of the owner (input frame or clump body frame).
    Vec3 centre;
    /// Radius, m.
    Real radius;
};

} // namespace abrade
