#pragma once
/// The servos of the triaxial cell: each membrane vertex moves along its normal until the
/// particle force it carries balances its share of p·A; a platen moves until its force is
/// σ·A (physics.md §7; gains and caps in docs/triaxial-cell.md).

#include "abrade/lab/TriaxialCell.hpp"

#include <array>
#include <span>
#include <utility>
#include <vector>

namespace abrade {

/// Gains of the servos. A servo corrects a fraction `relaxation` of its force error per step
/// through the stiffness of the contacts it carries: v = relaxation · ΔF / (k Δt), which is
/// stable for relaxation < 1 (the contacts respond by k·v·Δt); |v| is capped.
struct ServoSettings {
    /// Fraction of the force error corrected per step, in (0, 1).
    Real relaxation = 0.2;
    /// Inward speed of a membrane vertex without contacts, m/s: with no stiffness (physics.md
    /// §7) the membrane wraps into the voids at the surface of the sample until it meets a
    /// particle. (Faster than this, measured on a small sample, the wrapping vertices outrun
    /// their neighbours' contacts and the membrane folds through the sample.)
    Real membraneWrapSpeed = 0.02;
    /// Largest inward speed of a membrane vertex that carries contacts in a shear test, m/s
    /// (isotropic stages: wrappingSettings). Its servo term is bounded by the stiffness of
    /// those contacts; the cap holds back only a vertex whose contacts barely touch it (k_v
    /// small). Capped at the wrapping speed, a tenth of the paper-scale membrane was held
    /// back so in shear and the membrane carried 3–5% less than p (docs/triaxial-cell.md).
    /// Outward a vertex is not capped.
    Real membraneContactSpeed = 0.1;
    /// Largest speed of a servo-controlled platen, m/s.
    Real platenMaxSpeed = 0.02;
};

/// The settings of an isotropic stage, where the membrane wraps the sample: every vertex moves
/// in no faster than the wrapping speed, with contacts or without. (With contacts at five
/// times that, vertices touching a particle only near a far corner of their facets ran ahead
/// of their neighbours into the voids of the sample's surface, and the membrane folded
/// through the small test sample.)
inline ServoSettings wrappingSettings(ServoSettings settings) {
    settings.membraneContactSpeed = settings.membraneWrapSpeed;
    return settings;
}

/// The membrane's stress as its vertices carry it.
struct MembraneStress {
    /// Total normal particle force on the membrane over its area, Pa.
    Real mean = 0;
    /// Least and largest normal stress of a single vertex (force over its third of the
    /// adjacent facets' area), Pa, and their standard deviation.
    Real least = 0, largest = 0, deviation = 0;
};

/// The membrane servo of one cell. Keeps per-vertex scratch; the Simulation owns the mesh.
class MembraneServo {
public:
    MembraneServo(const TriaxialCell& cell, const ServoSettings& settings);

    /// One servo step of the cell: the top platen at `topSpeed` (m/s along z) and every
    /// membrane vertex at its ring's axial velocity (ringAxialVelocity) plus its servo
    /// velocity for `pressure`, written into the mesh wall by the servo's threads: nothing is
    /// allocated or copied per step.
    void drive(Simulation& sim, Real pressure, Real topSpeed);

    /// The normal stress the particles exert on the membrane (last step), over the vertices,
    /// normals and areas the servo balances (all but the end rings).
    MembraneStress stress(const Simulation& sim);

private:
    /// What drive() asks of updateGeometry besides the geometry: the servo velocity of every
    /// membrane vertex for confining pressure `pressure` (Pa), from the forces and contacts of
    /// the last step, along the vertex normal, magnitude u_v + relaxation · (F_c·n − p A_v) /
    /// (k_v Δt), with u_v the normal speed of the particles at its contacts, outward when the
    /// particles push harder than the pressure, inward no faster than membraneContactSpeed (a
    /// vertex without contacts moves in at membraneWrapSpeed); an end ring following its
    /// neighbour ring radially, so the end rows stay upright (docs/triaxial-cell.md: servoed,
    /// the top ring tucked in; clamped, its row folded); then every vertex's ring axial
    /// velocity for a top platen at `topSpeed` added, into `velocities` (the membrane's, one
    /// per vertex, every one written).
    struct DriveRequest {
        Real pressure, topSpeed;
        std::span<Vec3> velocities;
    };

    /// Each vertex's area vector and normal, its contact stiffness k_v = Σ w² k_n, and u_v,
    /// the normal speed of the particle surface at its contacts weighted alike. Followed, a
    /// membrane moving with its particles keeps their overlaps, and the servo corrects only
    /// the force error: without it the error that drives the vertex at the particles' speed,
    /// k_v u_v Δt / relaxation, was a lag of several % of p at the paper's rate
    /// (docs/triaxial-cell.md). With `drive`, then the vertex velocities.
    void updateGeometry(const Simulation& sim, const DriveRequest* drive = nullptr);
    /// The velocities `drive` asks for, of the vertices [lo, hi) (whole rings, and at least
    /// two: an end ring's neighbour is in the same part), from `forces`, the vertex forces of
    /// the last step, and this part's sums of updateGeometry.
    void drivePart(const DriveRequest& drive, std::span<const Vec3> forces, Real dt, std::size_t lo,
                   std::size_t hi);
    /// The vertices the servo balances, [first, end): all but the two end rings.
    std::pair<std::size_t, std::size_t> servoedVertices() const;

    TriaxialCell m_cell;
    ServoSettings m_settings;
    std::vector<Vec3> m_facetThirds; ///< a third of each facet's outward area vector
    std::vector<Vec3> m_areaVectors; ///< Σ of a third of the adjacent facets' outward area vectors
    std::vector<Vec3> m_normals;     ///< the area vectors, normalised
    /// What one membrane contact gives its triangle's corners: w² k_n and w² k_n times the
    /// particle surface's speed along the corner's normal.
    struct ContactShares {
        std::array<std::int32_t, 3> vertex;
        std::array<Real, 3> stiffness, speed;
    };
    std::vector<std::size_t> m_firstShare; ///< per group: its contacts' first index in m_shares
    std::vector<ContactShares> m_shares;   ///< the membrane's contacts in group order
    /// Per chunk of contact groups: the lowest and highest vertex its shares reach.
    std::vector<std::array<std::int32_t, 2>> m_chunkVertices;
    /// The mesh chunks cut into one part per thread of about equal shares (weightedCuts).
    std::vector<std::int64_t> m_chunkCuts;
    std::vector<Real> m_stiffness;   ///< normal contact stiffness each vertex carries, N/m
    std::vector<Real> m_followSpeed; ///< u_v, m/s along the vertex normal
};

/// The velocity (m/s along z) that brings the top platen's axial stress to `stress` (Pa):
/// relaxation · (σ_measured − σ) A / (k Δt) with k the normal stiffness of its contacts,
/// capped at platenMaxSpeed; downward at the cap while it touches nothing.
Real topPlatenServoSpeed(const Simulation& sim, const TriaxialCell& cell, Real stress,
                         const ServoSettings& settings);

} // namespace abrade
