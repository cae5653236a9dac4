#pragma once
/// The check of the state after every step: NaN, infinities and runaway bodies stop the run
/// with a NumericalFault (docs/reliability.md, "Numerical faults"). A cheap screen of each
/// body runs where the body is integrated (Simulation::moveBodies, while its values are
/// at hand); the exact check and the message are made only when a body failed the screen.

#include "abrade/contact/MeshWall.hpp"
#include "abrade/core/Error.hpp"
#include "abrade/state/BodyStore.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace abrade {

/// The step a state was reached in.
struct StepClock {
    Real dt = 0;           ///< its time step, s
    std::int64_t step = 0; ///< its number (the first step is 1)
    Real time = 0;         ///< the time at its end, s
};

/// Whether every component is finite: x·0 is ±0 for a finite x and NaN for a NaN or ±∞, so
/// one comparison of the sum tells (no -ffast-math in any build).
template <class V> bool allFinite(const V& v) {
    return (v * 0).sum() == 0;
}

/// The screen Simulation::moveBodies applies to body i after its step of length `dt`,
/// given the velocities it has just computed for it: true if its velocity or angular velocity is
/// not finite or, for a free body, over the travel limits of bodyFault. A NaN or an infinity that
/// arises anywhere in a body's state reaches these two in the same step (v += F·Δt/m; ω from the
/// torque, the angular momentum and the orientation; x += v·Δt from a finite v stays finite), and
/// !(a ≤ b) is true for a NaN a: so the screen is never false in a step where bodyFault first finds
/// something, and it reads only what the integration has at hand (its cost: docs/reliability.md).
inline bool mayHaveFault(const BodyStore& b, std::size_t i, const Vec3& velocity,
                         const Vec3& angularVelocity, Real dt, Real maxTravel) {
    const Real dt2 = dt * dt;
    const Real move = velocity.squaredNorm() * dt2;
    const Real turn = angularVelocity.squaredNorm() * dt2;
    if (b.motion[i] != Motion::Free) return !(move + turn < std::numeric_limits<Real>::infinity());
    const Real limit = maxTravel * b.boundingRadius[i];
    return !(move <= limit * limit) | !(turn <= maxTravel * maxTravel);
}

/// The same, reading body i's velocities from the store.
inline bool mayHaveFault(const BodyStore& b, std::size_t i, Real dt, Real maxTravel) {
    return mayHaveFault(b, i, b.velocity[i], b.angularVelocity[i], dt, maxTravel);
}

/// What is wrong with body i after its step of length `dt`, in the order a step computes
/// it: its contact force or torque, velocity, angular momentum or velocity, position or
/// orientation is not finite, or, for a free body, its centroid moved by more than
/// `maxTravel` × its bounding radius (|v|·Δt) or its surface turned by as much (|ω|·Δt·R);
/// nothing if the body is sound.
std::optional<FaultQuantity> bodyFault(const BodyStore& b, std::size_t i, Real dt, Real maxTravel);

/// Throws NumericalFault for the first body (lowest id) with a bodyFault, naming it, where it
/// is, the quantity and its value, the step and the time; then for the first mesh-wall
/// vertex that is not finite. Only what the step's screens flagged is looked at: the bodies
/// with `bodiesFailed` (mayHaveFault was true for some body), the vertices with
/// `meshesFailed` (some vertex's travel was not finite). O(bodies + vertices) when flagged,
/// no allocation.
void checkState(const BodyStore& bodies, bool bodiesFailed, bool meshesFailed,
                const std::vector<MeshWall>& meshes, Real maxTravel, const StepClock& clock);

} // namespace abrade
