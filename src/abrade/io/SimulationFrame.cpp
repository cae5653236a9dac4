#include "abrade/io/SimulationFrame.hpp"

#include "abrade/io/VtkWriter.hpp"

namespace abrade {

void writeSimulationFrame(Simulation& sim, const std::filesystem::path& particlesFile,
                          const std::filesystem::path& wallsFile, const WallView& view,
                          std::span<const Real> wornVolume) {
    const SphereStore& spheres = sim.spheres();
    std::vector<Vec3> centres(spheres.size()), velocities(spheres.size());
    std::vector<Real> radii(spheres.size());
    for (std::size_t s = 0; s < spheres.size(); ++s) {
        centres[s] = spheres.geometry[s].position;
        radii[s] = spheres.geometry[s].radius;
        velocities[s] = spheres.motion[s].velocity;
    }
    SphereFrame frame{centres, radii, spheres.body, velocities, {}};
    if (wornVolume.size() == spheres.size()) frame.extraScalars.emplace_back("worn_volume", wornVolume);
    writeSpheresVtu(particlesFile, frame);

    std::vector<Vec3> vertices;
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::vector<std::int32_t> wallIds;
    std::int32_t wall = 0;
    for (const PlaneWall& p : sim.planes()) {
        const Vec3 centre = view.centre - p.normal * p.normal.dot(view.centre - p.point);
        const Vec3 u = p.normal.unitOrthogonal() * (0.5 * view.extent);
        const Vec3 v = p.normal.cross(u);
        const std::int32_t base = std::int32_t(vertices.size());
        const Vec3 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
        vertices.insert(vertices.end(), corners, corners + 4);
        triangles.push_back({base, base + 1, base + 2});
        triangles.push_back({base, base + 2, base + 3});
        wallIds.insert(wallIds.end(), 2, wall++);
    }
    for (const MeshWall& mesh : sim.meshes()) {
        const std::int32_t base = std::int32_t(vertices.size());
        vertices.insert(vertices.end(), mesh.mesh.vertices.begin(), mesh.mesh.vertices.end());
        for (const auto& t : mesh.mesh.triangles)
            triangles.push_back({base + t[0], base + t[1], base + t[2]});
        wallIds.insert(wallIds.end(), mesh.mesh.triangles.size(), wall++);
    }
    writeTrianglesVtu(wallsFile, TriangleSoup{vertices, triangles, wallIds});
}

} // namespace abrade
