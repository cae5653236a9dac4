#include "abrade/io/SimulationOutput.hpp"

#include "abrade/io/SimulationFrame.hpp"

#include <fmt/core.h>

namespace abrade {

std::vector<std::string> SimulationOutput::seriesColumns() {
    return {"time",          "kinetic_energy",        "sphere_contacts",
            "wall_contacts", "mean_unbalanced_ratio", "max_unbalanced_ratio",
            "time_step"};
}

SimulationOutput::SimulationOutput(const std::filesystem::path& directory, bool vtk,
                                   const Vec3& wallCentre, Real wallExtent)
    : m_directory(directory), m_series(directory / "series.csv", seriesColumns()),
      m_wallCentre(wallCentre), m_wallExtent(wallExtent) {
    if (vtk) {
        std::filesystem::create_directories(directory / "vtk");
        m_particles.emplace(directory / "particles.pvd");
        m_walls.emplace(directory / "walls.pvd");
    }
}

void SimulationOutput::writeSeriesRow(Simulation& sim) {
    const SimulationStats s = sim.stats();
    const double row[] = {s.time,
                          s.kineticEnergy,
                          double(s.sphereContacts),
                          double(s.wallContacts),
                          s.meanUnbalancedRatio,
                          s.maxUnbalancedRatio,
                          sim.timeStep()};
    m_series.addRow(row);
}

void SimulationOutput::writeFrame(Simulation& sim) {
    if (!m_particles) return;
    const std::string particles = fmt::format("vtk/particles_{:05d}.vtu", m_frame);
    const std::string walls = fmt::format("vtk/walls_{:05d}.vtu", m_frame);
    writeSimulationFrame(sim, m_directory / particles, m_directory / walls,
                         WallView{m_wallCentre, m_wallExtent});
    m_particles->addFrame(sim.time(), particles);
    m_walls->addFrame(sim.time(), walls);
    ++m_frame;
}

void SimulationOutput::finish() {
    m_series.finish();
}

} // namespace abrade
