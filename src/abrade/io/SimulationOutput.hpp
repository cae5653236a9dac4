#pragma once
/// Writing a Simulation's state: the CSV time series of whole-system figures and VTK
/// frames of spheres and walls, listed in .pvd collections ParaView opens as series.

#include "abrade/io/CsvSeries.hpp"
#include "abrade/io/PvdSeries.hpp"
#include "abrade/sim/Simulation.hpp"

#include <filesystem>
#include <optional>

namespace abrade {

/// Owns the output files of one run in `directory` (which must exist):
/// series.csv, particles.pvd + vtk/particles_NNNNN.vtu, walls.pvd + vtk/walls_NNNNN.vtu.
class SimulationOutput {
public:
    /// Opens series.csv (as series.csv.partial until finish()) and, if `vtk`, the .pvd files.
    /// `wallExtent`: planes are drawn as squares of this side around `wallCentre`, m.
    SimulationOutput(const std::filesystem::path& directory, bool vtk, const Vec3& wallCentre,
                     Real wallExtent);

    /// Appends a row of Simulation::stats() and the time step.
    void writeSeriesRow(Simulation& sim);
    /// Writes a VTK frame of spheres and walls and adds it to the collections.
    void writeFrame(Simulation& sim);
    /// Completes series.csv (renames it from .partial).
    void finish();

    /// Column names of series.csv.
    static std::vector<std::string> seriesColumns();

private:
    std::filesystem::path m_directory;
    CsvSeries m_series;
    std::optional<PvdSeries> m_particles, m_walls;
    Vec3 m_wallCentre;
    Real m_wallExtent;
    int m_frame = 0;
};

} // namespace abrade
