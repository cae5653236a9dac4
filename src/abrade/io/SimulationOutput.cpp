#include "abrade/io/SimulationOutput.hpp"

#include "abrade/io/VtkWriter.hpp"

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
    const SphereStore& spheres = sim.spheres();
    std::vector<Vec3> centres(spheres.size()), velocities(spheres.size());
    std::vector<Real> radii(spheres.size());
    for (std::size_t s = 0; s < spheres.size(); ++s) {
        centres[s] = spheres.geometry[s].position;
        radii[s] = spheres.geometry[s].radius;
        velocities[s] = spheres.motion[s].velocity;
    }
    const std::string particles = fmt::format("vtk/particles_{:05d}.vtu", m_frame);
    writeSpheresVtu(m_directory / particles,
                    SphereFrame{centres, radii, spheres.body, velocities, {}});

    // Each plane as a square (two triangles) centred on the projection of wallCentre.
    std::vector<Vec3> vertices;
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::vector<std::int32_t> wallIds;
    for (std::size_t w = 0; w < sim.planes().size(); ++w) {
        const PlaneWall& p = sim.planes()[w];
        const Vec3 centre = m_wallCentre - p.normal * p.normal.dot(m_wallCentre - p.point);
        const Vec3 u = p.normal.unitOrthogonal() * (0.5 * m_wallExtent);
        const Vec3 v = p.normal.cross(u);
        const std::int32_t base = std::int32_t(vertices.size());
        const Vec3 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
        vertices.insert(vertices.end(), corners, corners + 4);
        triangles.push_back({base, base + 1, base + 2});
        triangles.push_back({base, base + 2, base + 3});
        wallIds.insert(wallIds.end(), 2, std::int32_t(w));
    }
    const std::string walls = fmt::format("vtk/walls_{:05d}.vtu", m_frame);
    writeTrianglesVtu(m_directory / walls, TriangleSoup{vertices, triangles, wallIds});
    m_particles->addFrame(sim.time(), particles);
    m_walls->addFrame(sim.time(), walls);
    ++m_frame;
}

void SimulationOutput::finish() {
    m_series.finish();
}

} // namespace abrade
