#include "abrade/wear/RemovedRegion.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <cmath>

namespace abrade {

MassProperties withRegionRemoved(const MassProperties& props, const RemovedRegion& region,
                                 Real density) {
    if (!std::isfinite(density) || density <= 0.0) {
        throw InputError(
            fmt::format("density {} kg/m^3, expected a positive finite density", density));
    }
    if (!std::isfinite(region.volume) || region.volume < 0.0 || region.volume >= props.volume) {
        throw InputError(fmt::format("removed volume {} m^3, expected a value in [0, {})",
                                     region.volume, props.volume));
    }
    // Everything about the old centroid g: the region's mass, first moment and second
    // moment there (x = g + y).
    const Vec3& g = props.centroid;
    const Real removedMass = density * region.volume;
    const Vec3 first = density * (region.firstMoment - region.volume * g);
    const Mat3 second =
        density * (region.secondMoment - region.firstMoment * g.transpose() -
                   g * region.firstMoment.transpose() + region.volume * g * g.transpose());
    // Body second moment about g from the inertia: J = tr(I)/2 1 - I (physics.md §3).
    const Mat3 bodySecond = 0.5 * props.inertia.trace() * Mat3::Identity() - props.inertia;

    MassProperties out = props;
    out.volume = props.volume - region.volume;
    out.mass = props.mass - removedMass;
    // The body's first moment about g is zero, so the remainder's is -first.
    const Vec3 shift = -first / out.mass;
    out.centroid = g + shift;
    const Mat3 remainder = bodySecond - second - out.mass * shift * shift.transpose();
    out.inertia = remainder.trace() * Mat3::Identity() - remainder;
    out.inertia = 0.5 * (out.inertia + out.inertia.transpose()).eval();
    diagonaliseInertia(out);
    return out;
}

} // namespace abrade
