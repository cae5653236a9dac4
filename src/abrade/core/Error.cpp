#include "abrade/core/Error.hpp"

#include <fmt/format.h>

namespace abrade {

namespace {

std::string faultMessage(const NumericalFault::Details& d) {
    const std::string item = d.mesh < 0 ? fmt::format("body {}", d.index)
                                        : fmt::format("mesh {} vertex {}", d.mesh, d.index);
    return fmt::format("{}{}step {} (t = {:.6g} s): {} at ({:.6g}, {:.6g}, {:.6g}) m: {}", d.stage,
                       d.stage.empty() ? "" : ", ", d.step, d.time, item, d.position.x(),
                       d.position.y(), d.position.z(), d.description);
}

} // namespace

std::string_view faultQuantityName(FaultQuantity quantity) {
    switch (quantity) {
    case FaultQuantity::ContactForce:
        return "contact force";
    case FaultQuantity::ContactTorque:
        return "contact torque";
    case FaultQuantity::Velocity:
        return "velocity";
    case FaultQuantity::AngularMomentum:
        return "angular momentum";
    case FaultQuantity::AngularVelocity:
        return "angular velocity";
    case FaultQuantity::Position:
        return "position";
    case FaultQuantity::Orientation:
        return "orientation";
    case FaultQuantity::Travel:
        return "travel in one step";
    case FaultQuantity::Rotation:
        return "rotation in one step";
    case FaultQuantity::VertexPosition:
        return "vertex position";
    }
    return "unknown quantity";
}

NumericalFault::NumericalFault(Details details)
    : NumericalError(faultMessage(details)), m_details(std::move(details)) {}

NumericalFault NumericalFault::inStage(std::string stage) const {
    Details d = m_details;
    d.stage = std::move(stage);
    return NumericalFault(std::move(d));
}

} // namespace abrade
