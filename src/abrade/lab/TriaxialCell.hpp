#pragma once
/// The walls of the triaxial cell in a Simulation: two platens (planes) and the membrane (a
/// triangulated cylinder whose end rings ride with the platens). physics.md §7.

#include "abrade/sim/Simulation.hpp"

namespace abrade {

/// Ids and dimensions of the cell's walls; the Simulation owns the walls themselves.
struct TriaxialCell {
    /// The bottom platen: the plane z = 0 facing up, fixed.
    PlaneId bottom = 0;
    /// The top platen: a plane facing down at z = height.
    PlaneId top = 0;
    /// The membrane mesh (shape/CylinderMesh.hpp layout: vertex ring·around + k).
    MeshId membrane = 0;
    /// Vertices per ring and rows of quads of the membrane.
    int around = 0, rows = 0;
    /// Initial inner radius of the cell, m.
    Real radius = 0;
};

/// Adds the cell's walls to `sim`: platens at z = 0 and z = height, the membrane of
/// `around` × `rows` quads between them at `radius` (its facets' mid-lines at that radius, so
/// the inscribed polygon does not narrow the cell). Returns their ids.
TriaxialCell addTriaxialCell(Simulation& sim, Real radius, Real height, int around, int rows,
                             MaterialId platenMaterial, MaterialId membraneMaterial);

/// Current distance between the platens, m.
Real cellHeight(const Simulation& sim, const TriaxialCell& cell);

/// Cross-section area of the platens, m² (π r², r the initial radius).
Real platenArea(const TriaxialCell& cell);

/// Axial stress on each platen from the forces of the last step (Pa, compression positive):
/// {bottom, top}.
std::pair<Real, Real> platenStresses(const Simulation& sim, const TriaxialCell& cell);

/// The power the walls of the cell put into the particles in the last step, W: the platens'
/// and membrane vertices' velocities against the forces the particles exert on them
/// (−Σ F·v; positive when the cell compresses the sample). Exact for the membrane: a contact
/// point moves at the barycentric mean of its facet's vertex velocities, and its force is
/// shared among the vertices by the same weights, so Σ over contacts of F·v equals Σ over
/// vertices of their force share times their velocity.
Real boundaryPower(const Simulation& sim, const TriaxialCell& cell);

/// The axial velocity of membrane vertex v when the top platen moves at topSpeed (bottom
/// fixed): its ring's share ring/rows of the platen's, so the end rings ride with the platens.
inline Vec3 ringAxialVelocity(const TriaxialCell& cell, std::size_t v, Real topSpeed) {
    const Real ring = Real(v / std::size_t(cell.around));
    return Vec3(0, 0, topSpeed * ring / cell.rows);
}

/// Sets the top platen moving at `topSpeed` (m/s along z; negative compresses) with the
/// bottom one fixed, and every membrane vertex moving with the axial velocity of its ring
/// interpolated between the platens (so the end rings ride with them) plus the servo velocity
/// given per vertex in `servoVelocities` (m/s; empty: none).
void setCellMotion(Simulation& sim, const TriaxialCell& cell, Real topSpeed,
                   std::span<const Vec3> servoVelocities);

/// Volume enclosed by the membrane and the two platens, m³ (physics.md §7: the divergence
/// theorem over the closed surface; the platens close the membrane's end rings).
Real enclosedVolume(const Simulation& sim, const TriaxialCell& cell);

} // namespace abrade
