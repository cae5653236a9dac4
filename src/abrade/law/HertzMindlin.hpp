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
    Real frictionalWork = 0;        ///< accumulated frictional work Σ F_s S, J (paper Eq. 2)
};

/// What the law returns for one contact and one step.
struct ContactResponse {
    Vec3 force;           ///< total contact force on body B (minus on A), N
    Real normalForce;     ///< F_n ≥ 0, N
    Real sliding;         ///< S of this step: tangential increment removed by the cap, m
    Real normalStiffness; ///< k_n = dF_n/dδ = 2 E* √(R*δ), N/m (for the time step)
    Real shearStiffness;  ///< k_s = 8 G* √(R*δ), N/m
};

/// Turns the stored shear force into the current tangent plane (normal n, unit), keeping
/// its magnitude, after a twist of `twistAngle` (rad) about n: a rotation of the spring
/// with the contact, so that a rigidly rotating pair does not load its spring.
inline void rotateShearForce(Vec3& shearForce, const Vec3& n, Real twistAngle) {
    // Branch-free (selects only), so that a loop over contacts vectorises.
    const Real before2 = shearForce.squaredNorm();
    const Real normal = n.dot(shearForce);
    Vec3 fs = shearForce - n * normal;
    fs += twistAngle * n.cross(fs);
    // |fs|² = (before2 − normal²)(1 + twist²) = before2 (1 + u): rescale by (1 + u)^(−1/2).
    // The tangent plane turns little per step, so u is tiny and a 4-term series (error
    // below 3e-21 for |u| < 1e-5) stands in for the square root. A zero spring (before2 =
    // 0, so normal = 0 and fs = 0) stays zero whatever the scale; a spring lying along
    // the new normal (1 + u ≤ 0) is cut.
    const Real twist2 = twistAngle * twistAngle;
    const Real u = twist2 - (normal * normal / (before2 > 0 ? before2 : Real(1))) * (1 + twist2);
    const Real onePlusU = 1 + u;
    const Real series = 1 - u * (0.5 - u * (0.375 - 0.3125 * u));
    const Real exact = 1 / std::sqrt(onePlusU > 0 ? onePlusU : Real(1));
    const Real scale = onePlusU > 0 ? (std::abs(u) < 1e-5 ? series : exact) : Real(0);
    shearForce = fs * scale;
}

/// Advances one contact by one step. n: unit normal from A to B; overlap δ > 0;
/// effRadius R* (R1R2/(R1+R2), or R for a wall); tangentialIncrement: this step's
/// relative tangential displacement of B with respect to A at the contact point (m).
/// The stored shear force must already be rotated into the tangent plane of n.
inline ContactResponse hertzMindlin(const Vec3& n, Real overlap, Real effRadius,
                                    const Vec3& tangentialIncrement, const PairParams& pair,
                                    ShearHistory& history) {
    const Real contactRadius = std::sqrt(effRadius * overlap); // a = √(R*δ)
    const Real fn = (Real(4) / 3) * pair.eStar * contactRadius * overlap;
    const Real kn = 2 * pair.eStar * contactRadius;
    const Real ks = 8 * pair.gStar * contactRadius;
    Vec3 fs = history.shearForce - ks * tangentialIncrement;
    const Real fsMax = pair.friction * fn;
    // Gross sliding when |F_s,trial| > μF_n: the cap removes (|F_s,trial| − μF_n)/k_s of
    // the increment. Written with selects only, so that contact loops vectorise.
    const Real trial2 = fs.squaredNorm();
    const bool slides = trial2 > fsMax * fsMax;
    const Real trial = std::sqrt(trial2);
    const Real sliding = slides ? (trial - fsMax) / (ks > 0 ? ks : Real(1)) : Real(0);
    fs *= slides ? fsMax / trial : Real(1);
    history.slidingDistance += sliding;
    history.frictionalWork += fsMax * sliding;
    history.shearForce = fs;
    return ContactResponse{fn * n + fs, fn, sliding, kn, ks};
}

} // namespace abrade
