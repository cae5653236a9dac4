#pragma once
/// The isotropic compression stage: membrane and top platen servo-controlled to one
/// confining pressure until the sample is in equilibrium under it (physics.md §7).

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/lab/CellServo.hpp"
#include "abrade/lab/SamplePreparation.hpp"
#include "abrade/wear/ClumpWear.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace abrade {

/// The state at the end of an isotropic stage.
struct IsotropicResult {
    /// Membrane stress (mean over its area, vertex spread), Pa.
    MembraneStress membrane;
    /// Axial stress on the bottom and top platens, Pa.
    Real bottomStress = 0, topStress = 0;
    /// Mean unbalanced-force ratio (physics.md §7: mean |net| / mean |contact force|).
    Real unbalancedRatio = 0;
    /// Simulated time and steps the stage took.
    Real time = 0;
    std::int64_t steps = 0;
};

/// Where a running isotropic stage is. The servos keep nothing from step to step, so a stage
/// saved in a checkpoint with this continues bit for bit (lab/SampleCheckpoint.hpp).
struct IsotropicStageState {
    /// The stage's name, so that a checkpoint is continued only by its own stage.
    std::string stage;
    /// Simulated time (s) and step count at the stage's start; firstStep < 0: not started.
    Real startTime = 0;
    std::int64_t firstStep = -1;
};

/// Checkpoints inside an isotropic stage.
struct IsotropicCheckpoints {
    /// Called with the stage's state at the first convergence check after every `interval`-th
    /// step of the simulation (the point a continued stage starts from), unless the stage
    /// ended there.
    std::function<void(const IsotropicStageState&)> save;
    /// Steps between two checkpoints; 0: none.
    std::int64_t interval = 0;
};

/// Compresses the sample in `cell` to `stage.pressure`: every step the membrane servo sets
/// the vertex velocities and the top platen servo its speed (the bottom platen is fixed), and
/// `wear` abrades the particles (as in the paper, wear acts during compression too).
/// Ends when the membrane's mean stress and the top platen's stress are within
/// `stage.stressTolerance` of the pressure and the mean unbalanced-force ratio is below
/// `stage.restRatio`; NumericalError naming the stage if that takes longer than
/// `stage.maxTime` (counted from the stage's start). Starts from `state` (a fresh value:
/// from the beginning; a saved one: where it was saved).
IsotropicResult compressIsotropically(Simulation& sim, const TriaxialCell& cell,
                                      const IsotropicStageConfig& stage, const ServoSettings& servo,
                                      ClumpWear& wear, const ProgressSink& progress,
                                      IsotropicStageState state = {},
                                      const IsotropicCheckpoints& checkpoints = {});

} // namespace abrade
