#pragma once
/// A prepared sample on disk: the engine's checkpoint sections plus a "cell" section with
/// the ids and dimensions of the triaxial cell (docs/checkpoint-format.md).

#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/lab/SamplePreparation.hpp"

#include <filesystem>

namespace abrade {

/// The checkpoint of a simulation and its cell, assembled in memory.
CheckpointWriter sampleCheckpoint(const Simulation& sim, const TriaxialCell& cell);

/// Writes the simulation and the cell of `sample` to `path` atomically.
void saveSampleCheckpoint(const std::filesystem::path& path, const Simulation& sim,
                          const TriaxialCell& cell);

/// A simulation and its cell read back from `path` (the report is not stored), with
/// `threads` worker threads. Throws InputError naming the file for a missing, corrupted,
/// truncated or wrong-version file, or a cell that does not fit its simulation.
PreparedSample loadSampleCheckpoint(const std::filesystem::path& path, int threads);

} // namespace abrade
