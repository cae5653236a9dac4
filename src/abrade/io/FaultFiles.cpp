#include "abrade/io/FaultFiles.hpp"

#include <fmt/format.h>

#include <system_error>

namespace abrade {

void throwWithFaultFiles(const NumericalFault& fault, const std::filesystem::path& folder,
                         const CheckpointWriter& checkpoint, Simulation& sim,
                         const WallView& view) {
    const std::filesystem::path state = folder / "fault.ckpt";
    const std::filesystem::path particles = folder / "fault-particles.vtu";
    const std::filesystem::path walls = folder / "fault-walls.vtu";
    try {
        std::error_code ignored; // a folder that cannot be made fails the first write below
        std::filesystem::create_directories(folder, ignored);
        checkpoint.write(state);
        writeSimulationFrame(sim, particles, walls, view);
    } catch (const InputError& e) {
        // The fault is what the user must see; the missing diagnostics come second.
        throw NumericalError(
            fmt::format("{}\n  (no diagnostic files: {})", fault.what(), e.what()));
    }
    throw NumericalError(fmt::format("{}\n  state at the fault: {}\n  VTK frame: {}, {}",
                                     fault.what(), state.string(), particles.string(),
                                     walls.string()));
}

} // namespace abrade
