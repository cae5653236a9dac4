#include "abrade/shape/Sphere.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <cmath>

namespace abrade {

void validateSpheres(std::span<const Sphere> spheres, std::string_view what) {
    for (std::size_t i = 0; i < spheres.size(); ++i) {
        const Sphere& s = spheres[i];
        if (!s.centre.allFinite()) {
            throw InputError(fmt::format("{} {}: centre ({}, {}, {}) is not finite", what, i,
                                         s.centre.x(), s.centre.y(), s.centre.z()));
        }
        if (!std::isfinite(s.radius) || s.radius <= 0.0) {
            throw InputError(fmt::format("{} {}: radius {} m, expected a positive finite radius",
                                         what, i, s.radius));
        }
    }
}

} // namespace abrade
