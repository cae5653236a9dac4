#include "abrade/sim/StateCheck.hpp"

#include <fmt/format.h>

#include <utility>

namespace abrade {

namespace {

std::string text(const Vec3& v) {
    return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z());
}

// The vector quantities of body i.
const Vec3& vectorOf(const BodyStore& b, std::size_t i, FaultQuantity quantity) {
    switch (quantity) {
    case FaultQuantity::ContactForce:
        return b.contactForce[i];
    case FaultQuantity::ContactTorque:
        return b.contactTorque[i];
    case FaultQuantity::Velocity:
        return b.velocity[i];
    case FaultQuantity::AngularMomentum:
        return b.angularMomentum[i];
    case FaultQuantity::AngularVelocity:
        return b.angularVelocity[i];
    default:
        return b.position[i];
    }
}

// What body i shows of `quantity`, with its value.
std::string describe(const BodyStore& b, std::size_t i, FaultQuantity quantity, Real maxTravel,
                     Real dt) {
    const Real radius = b.boundingRadius[i];
    switch (quantity) {
    case FaultQuantity::Travel:
        return fmt::format("moved {:.4g} m in one step (velocity {} m/s, time step {:.4g} s), "
                           "more than {:.4g} of its bounding radius {:.4g} m",
                           b.velocity[i].norm() * dt, text(b.velocity[i]), dt, maxTravel, radius);
    case FaultQuantity::Rotation:
        return fmt::format("its surface turned by {:.4g} m in one step (angular velocity {} "
                           "rad/s, time step {:.4g} s), more than {:.4g} of its bounding radius "
                           "{:.4g} m",
                           b.angularVelocity[i].norm() * dt * radius, text(b.angularVelocity[i]),
                           dt, maxTravel, radius);
    case FaultQuantity::Orientation: {
        const Quat& q = b.orientation[i];
        return fmt::format("orientation is not finite: (x {:.6g}, y {:.6g}, z {:.6g}, w {:.6g})",
                           q.x(), q.y(), q.z(), q.w());
    }
    default:
        return fmt::format("{} is not finite: {}", faultQuantityName(quantity),
                           text(vectorOf(b, i, quantity)));
    }
}

} // namespace

std::optional<FaultQuantity> bodyFault(const BodyStore& b, std::size_t i, Real dt, Real maxTravel) {
    if (!allFinite(b.contactForce[i])) return FaultQuantity::ContactForce;
    if (!allFinite(b.contactTorque[i])) return FaultQuantity::ContactTorque;
    if (!allFinite(b.velocity[i])) return FaultQuantity::Velocity;
    if (!allFinite(b.angularMomentum[i])) return FaultQuantity::AngularMomentum;
    if (!allFinite(b.angularVelocity[i])) return FaultQuantity::AngularVelocity;
    if (!allFinite(b.position[i])) return FaultQuantity::Position;
    if (!allFinite(b.orientation[i].coeffs())) return FaultQuantity::Orientation;
    if (b.motion[i] != Motion::Free) return std::nullopt;
    // Compared squared: no square root per body (the same comparisons as mayHaveFault).
    const Real limit = maxTravel * b.boundingRadius[i], dt2 = dt * dt;
    if (b.velocity[i].squaredNorm() * dt2 > limit * limit) return FaultQuantity::Travel;
    if (b.angularVelocity[i].squaredNorm() * dt2 > maxTravel * maxTravel)
        return FaultQuantity::Rotation;
    return std::nullopt;
}

void checkState(const BodyStore& b, bool bodiesFailed, bool meshesFailed,
                const std::vector<MeshWall>& meshes, Real maxTravel, const StepClock& clock) {
    for (std::size_t i = 0; bodiesFailed && i < b.size(); ++i)
        if (const std::optional<FaultQuantity> quantity = bodyFault(b, i, clock.dt, maxTravel))
            throw NumericalFault(
                NumericalFault::Details{std::int64_t(i),
                                        -1,
                                        b.position[i],
                                        *quantity,
                                        describe(b, i, *quantity, maxTravel, clock.dt),
                                        clock.step,
                                        clock.time,
                                        {}});
    for (std::size_t m = 0; meshesFailed && m < meshes.size(); ++m) {
        const std::vector<Vec3>& vertices = meshes[m].mesh.vertices;
        for (std::size_t v = 0; v < vertices.size(); ++v)
            if (!allFinite(vertices[v]))
                throw NumericalFault(NumericalFault::Details{
                    std::int64_t(v),
                    std::int32_t(m),
                    vertices[v],
                    FaultQuantity::VertexPosition,
                    fmt::format("vertex position is not finite (its velocity {} m/s)",
                                text(meshes[m].vertexVelocities[v])),
                    clock.step,
                    clock.time,
                    {}});
    }
}

} // namespace abrade
