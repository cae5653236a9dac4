#pragma once
/// A prepared sample on disk: the engine's checkpoint sections plus a "cell" section with
/// the ids and dimensions of the triaxial cell (docs/checkpoint-format.md).

#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/lab/IsotropicCompression.hpp"
#include "abrade/lab/SamplePreparation.hpp"
#include "abrade/lab/ShearTest.hpp"
#include "abrade/wear/ClumpWear.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace abrade {

/// The checkpoint of a simulation and its cell, assembled in memory, with the wear state when
/// `wear` is given (section "lab.wear"), the state of a running shear test when `test` is
/// (section "lab.shear-test"), that of a running isotropic stage when `stage` is (section
/// "lab.isotropic-stage") and the experiment settings that made the state when `settings` is
/// not empty (section "lab.settings"; lab/StateSettings.hpp).
CheckpointWriter sampleCheckpoint(const Simulation& sim, const TriaxialCell& cell,
                                  const ClumpWear* wear = nullptr,
                                  const ShearTestState* test = nullptr,
                                  const IsotropicStageState* stage = nullptr,
                                  std::string_view settings = {});

/// Writes sampleCheckpoint(sim, cell, wear, test, stage, settings) to `path` atomically.
void saveSampleCheckpoint(const std::filesystem::path& path, const Simulation& sim,
                          const TriaxialCell& cell, const ClumpWear* wear = nullptr,
                          const ShearTestState* test = nullptr,
                          const IsotropicStageState* stage = nullptr,
                          std::string_view settings = {});

/// A simulation and its cell read back from `path` (the report is not stored), with
/// `threads` worker threads. Throws InputError naming the file for a missing, corrupted,
/// truncated or wrong-version file, or a cell that does not fit its simulation.
PreparedSample loadSampleCheckpoint(const std::filesystem::path& path, int threads);
/// The same from an open checkpoint (whose other sections the caller reads).
PreparedSample readSampleCheckpoint(const CheckpointReader& reader, int threads);

/// A sample read back with its wear state.
struct WornSample {
    PreparedSample sample;
    /// Restored from the file's "lab.wear" section, or, for a file without one (a fresh
    /// sample), wear starting from the sample as it is.
    std::unique_ptr<ClumpWear> wear;
    /// The running shear test saved with it, or a fresh state (a stage checkpoint).
    ShearTestState test;
    /// The running isotropic stage saved with it, if any.
    std::optional<IsotropicStageState> stage;
    /// The experiment settings recorded with it; none in a file written before checkpoints
    /// recorded them.
    std::optional<std::string> settings;
};

/// The experiment settings recorded in the checkpoint at `path` (section "lab.settings"), or
/// none for a file written before checkpoints recorded them. Throws InputError as
/// CheckpointReader does for a damaged file.
std::optional<std::string> recordedSettings(const std::filesystem::path& path);
/// The same from an open checkpoint.
std::optional<std::string> recordedSettings(const CheckpointReader& reader);

/// loadSampleCheckpoint, and the wear state with `settings`, and the recorded settings. Throws
/// InputError naming the file for a damaged or mismatched wear section, or an inconsistent test or
/// stage state.
WornSample loadWornSample(const std::filesystem::path& path, int threads,
                          const WearSettings& settings);

} // namespace abrade
