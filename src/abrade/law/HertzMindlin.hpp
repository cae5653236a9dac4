#pragma once
/// Hertz–Mindlin (no-slip) contact law with a Coulomb cap, exactly as PFC's `hertz`
/// model (physics.md §1). One code path for every pair kind: a wall is a body of
/// infinite radius, so only R* and the pair constants differ.

#include "abrade/core/Types.hpp"
#include "abrade/law/Material.hpp"

#include <cmath>

namespace abrade {

/// History a contact carries from step to step (the law's `size_history`).
struct ShearHistory {
    Vec3 shearForce = Vec3::Zero(); ///< tangential force on body B, world frame, N
    Real slidingDistance = 0;       ///< accumulated sliding displacement ΣS, m
    /// Frictional work Σ F_s S since the wear model last consumed it, J (paper Eq. 2;
    /// Simulation::consumeFrictionalWork)
    Real frictionalWork = 0;
};
static_assert(sizeof(ShearHistory) == 5 * sizeof(Real), "history is read as 5 plain numbers");

/// What the law returns for one contact and one step.
struct ContactResponse {
    Vec3 force;           ///< total contact force on body B (minus on A), N
    Real normalForce;     ///< F_n ≥ 0, N
    Real sliding;         ///< S of this step: tangential increment removed by the cap, m
    Real normalStiffness; ///< k_n = dF_n/dδ = 2 E* √(R*δ), N/m (for the time step)
    Real shearStiffness;  ///< k_s = 8 G* √(R*δ), N/m
};

/// The law on plain numbers: the one implementation, which the Vec3 forms below wrap.
/// Branch-free (selects only, no Eigen), so that a loop over contacts vectorises.
namespace law {

/// Rotates the spring (fx, fy, fz) into the tangent plane of the unit normal n, after a
/// twist of `twist` rad about n, keeping its magnitude (see rotateShearForce).
inline void rotateShear(Real nx, Real ny, Real nz, Real twist, Real& fx, Real& fy, Real& fz) {
    const Real before2 = fx * fx + fy * fy + fz * fz;
    const Real normal = nx * fx + ny * fy + nz * fz;
    const Real px = fx - nx * normal, py = fy - ny * normal, pz = fz - nz * normal;
    const Real qx = px + twist * (ny * pz - nz * py);
    const Real qy = py + twist * (nz * px - nx * pz);
    const Real qz = pz + twist * (nx * py - ny * px);
    // |q|² = (before2 − normal²)(1 + twist²) = before2 (1 + u): rescale by (1 + u)^(−1/2).
    // The tangent plane turns little per step, so u is tiny and a 4-term series (error
    // below 3e-21 for |u| < 1e-5) stands in for the square root. A zero spring (before2 =
    // 0, so normal = 0 and q = 0) stays zero whatever the scale; a spring lying along the
    // new normal (1 + u ≤ 0) is cut.
    const Real twist2 = twist * twist;
    const Real u = twist2 - (normal * normal / (before2 > 0 ? before2 : Real(1))) * (1 + twist2);
    const Real onePlusU = 1 + u;
    const Real series = 1 - u * (0.5 - u * (0.375 - 0.3125 * u));
    const Real exact = 1 / std::sqrt(onePlusU > 0 ? onePlusU : Real(1));
    const Real scale = onePlusU > 0 ? (std::abs(u) < 1e-5 ? series : exact) : Real(0);
    fx = qx * scale, fy = qy * scale, fz = qz * scale;
}

/// One Hertz–Mindlin step on an already rotated spring (fx, fy, fz): normal n (unit, A→B),
/// overlap δ ≥ 0, R*, tangential increment du. Updates the spring, ΣS and Σ work; returns
/// the force on B in (Fx, Fy, Fz) and F_n, S, k_n, k_s.
inline void hertzMindlin(Real nx, Real ny, Real nz, Real overlap, Real effRadius, Real dux,
                         Real duy, Real duz, const PairParams& pair, Real& fx, Real& fy, Real& fz,
                         Real& slidingDistance, Real& frictionalWork, Real& forceX, Real& forceY,
                         Real& forceZ, Real& fn, Real& sliding, Real& kn, Real& ks) {
    const Real contactRadius = std::sqrt(effRadius * overlap); // a = √(R*δ)
    fn = (Real(4) / 3) * pair.eStar * contactRadius * overlap;
    kn = 2 * pair.eStar * contactRadius;
    ks = 8 * pair.gStar * contactRadius;
    Real sx = fx - ks * dux, sy = fy - ks * duy, sz = fz - ks * duz;
    const Real fsMax = pair.friction * fn;
    // Gross sliding when |F_s,trial| > μF_n: the cap removes (|F_s,trial| − μF_n)/k_s of
    // the increment.
    const Real trial2 = sx * sx + sy * sy + sz * sz;
    const bool slides = trial2 > fsMax * fsMax;
    const Real trial = std::sqrt(trial2);
    sliding = slides ? (trial - fsMax) / (ks > 0 ? ks : Real(1)) : Real(0);
    const Real cap = slides ? fsMax / (trial > 0 ? trial : Real(1)) : Real(1);
    sx *= cap, sy *= cap, sz *= cap;
    slidingDistance += sliding;
    frictionalWork += fsMax * sliding;
    fx = sx, fy = sy, fz = sz;
    forceX = fn * nx + sx, forceY = fn * ny + sy, forceZ = fn * nz + sz;
}

} // namespace law

/// Turns the stored shear force into the current tangent plane (normal n, unit), keeping
/// its magnitude, after a twist of `twistAngle` (rad) about n: a rotation of the spring
/// with the contact, so that a rigidly rotating pair does not load its spring.
inline void rotateShearForce(Vec3& shearForce, const Vec3& n, Real twistAngle) {
    law::rotateShear(n.x(), n.y(), n.z(), twistAngle, shearForce.x(), shearForce.y(),
                     shearForce.z());
}

/// Advances one contact by one step. n: unit normal from A to B; overlap δ > 0;
/// effRadius R* (R1R2/(R1+R2), or R for a wall); tangentialIncrement: this step's
/// relative tangential displacement of B with respect to A at the contact point (m).
/// The stored shear force must already be rotated into the tangent plane of n.
inline ContactResponse hertzMindlin(const Vec3& n, Real overlap, Real effRadius,
                                    const Vec3& tangentialIncrement, const PairParams& pair,
                                    ShearHistory& history) {
    ContactResponse r;
    law::hertzMindlin(n.x(), n.y(), n.z(), overlap, effRadius, tangentialIncrement.x(),
                      tangentialIncrement.y(), tangentialIncrement.z(), pair,
                      history.shearForce.x(), history.shearForce.y(), history.shearForce.z(),
                      history.slidingDistance, history.frictionalWork, r.force.x(), r.force.y(),
                      r.force.z(), r.normalForce, r.sliding, r.normalStiffness, r.shearStiffness);
    return r;
}

/// One step of a contact from its kinematics (the form walls use): the tangential part of
/// the relative velocity of B's material point w.r.t. A's, times dt, is the increment; the
/// spring first turns with the pair's mean spin `meanSpin` (rad/s) about the normal n.
inline ContactResponse contactStep(const Vec3& n, Real overlap, Real effRadius,
                                   const Vec3& relativeVelocity, Real meanSpin, Real dt,
                                   const PairParams& pair, ShearHistory& history) {
    const Vec3 tangential = relativeVelocity - n * n.dot(relativeVelocity);
    rotateShearForce(history.shearForce, n, meanSpin * dt);
    return hertzMindlin(n, overlap, effRadius, tangential * dt, pair, history);
}

} // namespace abrade
