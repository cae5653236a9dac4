#pragma once
/// A triangulated wall whose vertices each move with their own velocity (a user mesh, later
/// the flexible triaxial membrane). See docs/engine.md, "Mesh walls".

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <cstdint>
#include <vector>

namespace abrade {

/// Index of a mesh wall in the Simulation.
using MeshId = std::int32_t;

/// A mesh wall, owned by the Simulation. Like a plane it has zero curvature (R* = r of the
/// sphere, physics.md §1) and no mass: its vertices move at prescribed velocities. The
/// triangles, hence the topology, are fixed; normals follow the moving vertices.
struct MeshWall {
    TriangleMesh mesh;                  ///< current vertex positions (m) and fixed triangles
    MeshTopology topology;              ///< built once from mesh.triangles
    MaterialId material = 0;            ///< wall material (rigid allowed)
    std::vector<Vec3> vertexVelocities; ///< one per vertex, m/s; x ← x + v·Δt every step
    /// Force the particles exert on each vertex this step, N: every contact force on the mesh
    /// shared among its triangle's three corners by the barycentric weights of the contact
    /// point (what a membrane servo balances against its share of p·A).
    std::vector<Vec3> vertexForces;
    Vec3 force = Vec3::Zero();         ///< total force of the particles on the mesh this step, N
    std::vector<Vec3> verticesAtBuild; ///< vertex positions at the last contact-list build, m
    Real displacementSinceBuild = 0;   ///< largest vertex displacement since that build, m
    /// Each vertex's squared displacement since that build, m² (derived from the two
    /// position lists: not saved in checkpoints).
    std::vector<Real> squaredTravelSinceBuild;
};

} // namespace abrade
