#include "abrade/lab/TriaxialCell.hpp"

#include "abrade/shape/CylinderMesh.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace abrade {

TriaxialCell addTriaxialCell(Simulation& sim, Real radius, Real height, int around, int rows,
                             MaterialId platenMaterial, MaterialId membraneMaterial) {
    TriaxialCell cell;
    cell.around = around;
    cell.rows = rows;
    cell.radius = radius;
    cell.bottom = sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), platenMaterial);
    cell.top = sim.addPlane(Vec3(0, 0, height), Vec3(0, 0, -1), platenMaterial);
    const Real vertexRadius = radius / std::cos(std::numbers::pi / around);
    cell.membrane = sim.addMesh(cylinderMesh(vertexRadius, height, around, rows), membraneMaterial);
    return cell;
}

Real cellHeight(const Simulation& sim, const TriaxialCell& cell) {
    return sim.planes()[cell.top].point.z() - sim.planes()[cell.bottom].point.z();
}

Real platenArea(const TriaxialCell& cell) {
    return std::numbers::pi * cell.radius * cell.radius;
}

std::pair<Real, Real> platenStresses(const Simulation& sim, const TriaxialCell& cell) {
    // PlaneWall::force is what the particles exert on the wall: down on the bottom platen,
    // up on the top one.
    const Real area = platenArea(cell);
    return {-sim.planes()[cell.bottom].force.z() / area, sim.planes()[cell.top].force.z() / area};
}

Real boundaryPower(const Simulation& sim, const TriaxialCell& cell) {
    Real power = 0;
    for (const PlaneId platen : {cell.bottom, cell.top})
        power -= sim.planes()[platen].force.dot(sim.planes()[platen].velocity);
    const MeshWall& membrane = sim.meshes()[cell.membrane];
    for (std::size_t v = 0; v < membrane.vertexForces.size(); ++v)
        power -= membrane.vertexForces[v].dot(membrane.vertexVelocities[v]);
    return power;
}

void setCellMotion(Simulation& sim, const TriaxialCell& cell, Real topSpeed,
                   std::span<const Vec3> servoVelocities) {
    const std::size_t count = std::size_t(cell.around) * std::size_t(cell.rows + 1);
    if (!servoVelocities.empty() && servoVelocities.size() != count)
        throw std::invalid_argument("setCellMotion: one servo velocity per membrane vertex");
    sim.setPlaneVelocity(cell.top, Vec3(0, 0, topSpeed));
    std::vector<Vec3> velocities(count);
    for (std::size_t v = 0; v < count; ++v) {
        velocities[v] = ringAxialVelocity(cell, v, topSpeed);
        if (!servoVelocities.empty()) velocities[v] += servoVelocities[v];
    }
    sim.setMeshVertexVelocities(cell.membrane, velocities);
}

Real enclosedVolume(const Simulation& sim, const TriaxialCell& cell) {
    const std::span<const Vec3> x = sim.meshVertices(cell.membrane);
    const TriangleMesh& mesh = sim.meshes()[cell.membrane].mesh;
    // V = (1/6) Σ x_a · (x_b × x_c) over the outward-oriented closed surface (physics.md §7).
    Real sixV = 0;
    for (const auto& t : mesh.triangles)
        sixV += x[t[0]].dot(x[t[1]].cross(x[t[2]]));
    // The platens close the end rings: a fan from each ring's centre on the platen plane,
    // facing down at the bottom and up at the top.
    const int n = cell.around;
    const Real zBottom = sim.planes()[cell.bottom].point.z();
    const Real zTop = sim.planes()[cell.top].point.z();
    for (const auto& [ring, z, up] :
         {std::tuple{0, zBottom, false}, std::tuple{cell.rows, zTop, true}}) {
        Vec3 centre = Vec3::Zero();
        for (int k = 0; k < n; ++k)
            centre += x[std::size_t(ring * n + k)];
        centre /= n;
        centre.z() = z;
        for (int k = 0; k < n; ++k) {
            Vec3 a = x[std::size_t(ring * n + k)], b = x[std::size_t(ring * n + (k + 1) % n)];
            a.z() = z, b.z() = z;
            // Ring vertices run anticlockwise seen from above: (centre, a, b) faces up.
            sixV += up ? centre.dot(a.cross(b)) : centre.dot(b.cross(a));
        }
    }
    return sixV / 6;
}

} // namespace abrade
