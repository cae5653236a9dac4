#pragma once
/// What made a checkpoint of the triaxial sequence: the experiment settings its state depends
/// on, recorded in the checkpoint (section "lab.settings") and compared with the experiment
/// file when `--resume` takes the checkpoint up again. Without it a run resumed after the file
/// changed (another pressure, another rate) would carry on from a state the file no longer
/// describes, and report it as the file's (docs/triaxial-cell.md, "Resuming a run").

#include "abrade/config/TriaxialExperiment.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace abrade {

/// Whether the state's last phase (the preparation, or its last stage) has ended. The end
/// criteria of a phase still running (rest ratio and speed, stress tolerance, time limit) are
/// left out of its record: its state so far does not depend on them, and a phase stopped at
/// its time limit is resumed with them raised, as the limit's error message says.
enum class PhaseEnd { Reached, Open };

/// The settings a prepared sample depends on, one "key = value" line each: the damping and
/// the seed, the materials, the particles (the clump template by its content, so that two
/// files naming the same template by different paths agree), and the sample. The numerical
/// settings a stage or test takes from the file when it starts (the time step's safety
/// factor, the Verlet skins) are left out: a state made with others is as valid a start, and
/// re-using one that way is a documented practice (docs/paper-run.md, "The time step").
std::string sampleSettings(const TriaxialExperimentConfig& config,
                           PhaseEnd end = PhaseEnd::Reached);

/// sampleSettings plus what the isotropic stages up to and including `stage` add: the cell,
/// the wear settings with the series' coefficient, and each stage's settings.
std::string stageSettings(const TriaxialExperimentConfig& config, Real wearCoefficient,
                          std::size_t stage, PhaseEnd end = PhaseEnd::Reached);

/// stageSettings of the test's stage plus the test's own settings. Its final axial strain is
/// left out: a test stopped midway may go on to another end, the rows it made being the same.
std::string testSettings(const TriaxialExperimentConfig& config, Real wearCoefficient,
                         std::size_t test);

/// Throws InputError if `recorded` (the settings a checkpoint was made with) differs from
/// `expected`, naming the checkpoint and the first setting that differs, with both values.
/// A checkpoint written before checkpoints recorded their settings has none and passes.
void checkStateSettings(const std::filesystem::path& checkpoint,
                        const std::optional<std::string>& recorded, const std::string& expected);

} // namespace abrade
