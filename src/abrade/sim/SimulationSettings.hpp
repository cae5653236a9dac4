#pragma once
/// Run-wide numerical settings of a Simulation, in SI units.

#include "abrade/core/Types.hpp"

#include <optional>

namespace abrade {

/// Settings fixed when a Simulation is created.
struct SimulationSettings {
    Vec3 gravity = Vec3::Zero(); ///< m/s², not damped (physics.md §2)
    Real damping = 0;            ///< local damping α in [0, 1) (physics.md §2)
    /// Whether gravity is part of the unbalanced force that local damping scales. false
    /// (physics.md §2): a free fall is exact, but a body resting under gravity chatters, since
    /// its contact force α·mg is damped against the sign of a vanishing velocity. true (PFC's
    /// convention): rest is exact, a free fall runs at (1 − α) g. docs/engine.md.
    bool dampGravity = false;
    Real skin = 0;                     ///< Verlet skin, m; 0: a tenth of the median sphere radius
    std::optional<Real> fixedTimeStep; ///< s; nullopt: automatic (physics.md §4)
    Real safetyFactor = 0.2;           ///< fraction of the critical step used when automatic
    int timeStepRecheckInterval = 100; ///< steps between re-estimates of the critical step
    int threads = 1;                   ///< OpenMP threads; results do not depend on it
    /// A free body whose centroid moves more than this fraction of its bounding radius in one
    /// step (|v|·Δt > f·R), or whose surface turns as far (|ω|·Δt·R > f·R), stops the run with
    /// a NumericalFault, as does a NaN or an infinity in the state (sim/StateCheck.hpp). > 0.
    Real maxStepTravel = 0.05;
};

/// Whole-simulation figures of the current state (the CSV time series).
struct SimulationStats {
    Real time = 0;                  ///< s
    Real kineticEnergy = 0;         ///< translational + rotational, J (half-step velocities)
    std::size_t sphereContacts = 0; ///< sphere–sphere contacts with overlap > 0
    std::size_t wallContacts = 0;   ///< sphere–wall contacts with overlap > 0
    Real meanUnbalancedRatio = 0;   ///< mean |net force| of free bodies / mean |contact force|
    Real maxUnbalancedRatio = 0;    ///< max |net force| of free bodies / mean |contact force|
};

} // namespace abrade
