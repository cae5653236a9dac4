#include "abrade/shape/ClumpTemplate.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace abrade {

TemplateFit makeClumpTemplate(std::span<const Sphere> spheresInAnyFrame,
                              const VoxelOptions& options) {
    // Density 1 turns the mass properties into volume and inertia per density (m^5).
    const MassProperties props = unionMassProperties(spheresInAnyFrame, 1.0, options);

    TemplateFit fit;
    fit.centroid = props.centroid;
    fit.bodyToInput = Quat(props.principalAxes).normalized();
    // Body coordinates through the same quaternion that places the clump, so that
    // centroid + q * body reproduces the input to round-off.
    const Quat inputToBody = fit.bodyToInput.conjugate();

    ClumpTemplate& shape = fit.shape;
    shape.volume = props.volume;
    shape.principalMomentsPerDensity = props.principalMoments;
    shape.boundingRadius = 0.0;
    shape.minRadius = spheresInAnyFrame.front().radius;
    shape.maxRadius = spheresInAnyFrame.front().radius;
    shape.spheres.reserve(spheresInAnyFrame.size());
    for (const Sphere& s : spheresInAnyFrame) {
        const Sphere body{inputToBody * (s.centre - fit.centroid), s.radius};
        shape.spheres.push_back(body);
        shape.boundingRadius = std::max(shape.boundingRadius, body.centre.norm() + body.radius);
        shape.minRadius = std::min(shape.minRadius, s.radius);
        shape.maxRadius = std::max(shape.maxRadius, s.radius);
    }
    return fit;
}

ClumpTemplate scaled(const ClumpTemplate& shape, Real s) {
    if (!std::isfinite(s) || s <= 0.0) {
        throw InputError(
            fmt::format("clump scale factor {}, expected a positive finite factor", s));
    }
    ClumpTemplate out = shape;
    for (Sphere& member : out.spheres) {
        member.centre *= s;
        member.radius *= s;
    }
    const Real s3 = s * s * s;
    out.volume *= s3;
    out.principalMomentsPerDensity *= s3 * s * s;
    out.boundingRadius *= s;
    out.minRadius *= s;
    out.maxRadius *= s;
    return out;
}

} // namespace abrade
