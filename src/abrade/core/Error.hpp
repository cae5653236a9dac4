#pragma once
/// Errors that carry where they happened (file, line or key) and what was expected.

#include "abrade/core/Types.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace abrade {

/// Bad user input: a file that cannot be read, a key with a wrong value, a malformed
/// mesh. The message names the file, the line or key, and what was expected.
/// The command line turns it into exit code 2.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A numerical fault during a run (NaN, runaway body, a stage that does not converge).
/// Exit code 3.
class NumericalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The part of the state a NumericalFault is about, in the order a step computes them.
enum class FaultQuantity : std::uint8_t {
    ContactForce,
    ContactTorque,
    Velocity,
    AngularMomentum,
    AngularVelocity,
    Position,
    Orientation,
    Travel,        ///< a free body moved too far in one step
    Rotation,      ///< a free body's surface turned too far in one step
    VertexPosition ///< a mesh-wall vertex
};

/// The quantity's name in messages ("velocity", "travel in one step", ...).
std::string_view faultQuantityName(FaultQuantity quantity);

/// A NaN, an infinity or a runaway body found in the state after a step (sim/StateCheck.hpp):
/// which body or mesh vertex, where it is, what was wrong, in which step and, inside a lab
/// stage, which stage. A NumericalError: exit code 3.
class NumericalFault : public NumericalError {
public:
    /// Where and what.
    struct Details {
        std::int64_t index = 0;       ///< the body id, or the vertex index of a mesh vertex
        std::int32_t mesh = -1;       ///< the mesh of a vertex; −1 for a body
        Vec3 position = Vec3::Zero(); ///< the body's centroid or the vertex, m (maybe NaN)
        FaultQuantity quantity = FaultQuantity::Position;
        std::string description; ///< what was found, with the values ("velocity is ...")
        std::int64_t step = 0;   ///< the step that produced it (the first step is 1)
        Real time = 0;           ///< simulated time at the end of that step, s
        std::string stage;       ///< the lab stage ("stage 'iso5'"); empty outside one
    };

    /// The message reads "STAGE, step N (t = T s): body B at (x, y, z) m: DESCRIPTION".
    explicit NumericalFault(Details details);
    const Details& details() const { return m_details; }
    /// This fault with `stage` named in its message (the lab stages add theirs).
    NumericalFault inStage(std::string stage) const;

private:
    Details m_details;
};

/// Exit codes of the command-line program, documented in the README.
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kInputError = 2;
inline constexpr int kNumericalError = 3;
} // namespace exit_code

} // namespace abrade
