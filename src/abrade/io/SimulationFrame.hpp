#pragma once
/// One VTK frame of a Simulation: its spheres, and its walls (planes drawn as squares, mesh
/// walls as their current triangles).

#include "abrade/sim/Simulation.hpp"

#include <filesystem>

namespace abrade {

/// How the walls of a frame are drawn.
struct WallView {
    /// Planes are drawn as squares centred on the projection of this point, m.
    Vec3 centre = Vec3::Zero();
    /// Side of the squares, m.
    Real extent = 1;
};

/// Writes the spheres of `sim` to `particlesFile` (radius, body_id, velocity per point, and
/// worn_volume in m³ when `wornVolume` has one value per sphere: ClumpWear::wornVolume) and
/// its walls to `wallsFile` (wall_id per triangle: planes first, then mesh walls, in the
/// order the simulation holds them). Throws InputError if a file cannot be written.
void writeSimulationFrame(Simulation& sim, const std::filesystem::path& particlesFile,
                          const std::filesystem::path& wallsFile, const WallView& view,
                          std::span<const Real> wornVolume = {});

} // namespace abrade
