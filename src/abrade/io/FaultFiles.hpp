#pragma once
/// The diagnostic files of a numerical fault: the state as a checkpoint and a VTK frame,
/// written next to the output of the stage that failed (docs/reliability.md).

#include "abrade/core/Error.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/io/SimulationFrame.hpp"

#include <filesystem>

namespace abrade {

/// Writes `checkpoint` (the state when `fault` was found) to FOLDER/fault.ckpt and a VTK
/// frame of `sim` to FOLDER/fault-particles.vtu and FOLDER/fault-walls.vtu (the folder is
/// created if missing), then throws a NumericalError whose message is the fault's followed
/// by the three paths. If a file cannot be written, the message says so instead.
[[noreturn]] void throwWithFaultFiles(const NumericalFault& fault,
                                      const std::filesystem::path& folder,
                                      const CheckpointWriter& checkpoint, Simulation& sim,
                                      const WallView& view);

} // namespace abrade
