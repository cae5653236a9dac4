#pragma once
/// The isotropic compression stage: membrane and top platen servo-controlled to one
/// confining pressure until the sample is in equilibrium under it (physics.md §7).

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/lab/CellServo.hpp"
#include "abrade/lab/SamplePreparation.hpp"
#include "abrade/wear/ClumpWear.hpp"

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

/// Compresses the sample in `cell` to `stage.pressure`: every step the membrane servo sets
/// the vertex velocities and the top platen servo its speed (the bottom platen is fixed), and
/// `wear` abrades the particles (as in the paper, wear acts during compression too).
/// Ends when the membrane's mean stress and the top platen's stress are within
/// `stage.stressTolerance` of the pressure and the mean unbalanced-force ratio is below
/// `stage.restRatio`; NumericalError naming the stage if that takes longer than
/// `stage.maxTime`.
IsotropicResult compressIsotropically(Simulation& sim, const TriaxialCell& cell,
                                      const IsotropicStageConfig& stage, const ServoSettings& servo,
                                      ClumpWear& wear, const ProgressSink& progress);

} // namespace abrade
