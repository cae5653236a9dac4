#pragma once
/// A member sphere of a clump, in whatever frame its owner states.

#include "abrade/core/Types.hpp"

#include <span>
#include <string_view>

namespace abrade {

/// A sphere: centre (m) in the frame of the owning container, radius (m, > 0).
/// A plain value; the container (a clump template, an input list) owns it.
struct Sphere {
    /// Centre, m, in the frame of the owner (input frame or clump body frame).
    Vec3 centre;
    /// Radius, m.
    Real radius;
};

/// Checks every sphere of a list: a finite centre and a positive finite radius. Throws
/// InputError "`what` I: ..." for the first sphere I that fails.
void validateSpheres(std::span<const Sphere> spheres, std::string_view what);

} // namespace abrade
