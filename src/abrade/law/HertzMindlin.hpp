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

/// The law on plain numbers: the one implementation, which the sphere–sphere loop and
/// sphereWallStep below call. Branch-free (selects only, no Eigen), so that a loop over contacts
/// vectorises.
namespace law {

/// Rotates the spring (fx, fy, fz) into the tangent plane of the unit normal n, after a
/// twist of `twist` rad about n, keeping its magnitude: a rotation of the spring with the
/// contact, so that a rigidly rotating pair does not load its spring.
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

/// The sphere's side of a sphere–wall contact (the wall is body A): its material point at
/// p = x − arm·n (arm = r − δ/2, n from the wall towards the centre) moves at v − arm ω × n; the
/// tangential part of its velocity relative to the wall's material point (u), times dt, is the
/// increment du, and the spring turns by `twist` = ½ (n·ω) dt about n, the pair's mean spin.
inline void wallIncrement(Real nx, Real ny, Real nz, Real arm, Real vx, Real vy, Real vz, Real wx,
                          Real wy, Real wz, Real ux, Real uy, Real uz, Real dt, Real& dux,
                          Real& duy, Real& duz, Real& twist) {
    const Real rx = vx - arm * (wy * nz - wz * ny) - ux;
    const Real ry = vy - arm * (wz * nx - wx * nz) - uy;
    const Real rz = vz - arm * (wx * ny - wy * nx) - uz;
    twist = 0.5 * (nx * wx + ny * wy + nz * wz) * dt;
    const Real rn = nx * rx + ny * ry + nz * rz;
    dux = (rx - nx * rn) * dt, duy = (ry - ny * rn) * dt, duz = (rz - nz * rn) * dt;
}

/// The torque about the sphere centre of the force F on the sphere at the contact point of a
/// sphere–wall contact: the arm lies along −n, so it is −arm · (n × F).
inline void wallTorque(Real nx, Real ny, Real nz, Real arm, Real fx, Real fy, Real fz, Real& tx,
                       Real& ty, Real& tz) {
    tx = -arm * (ny * fz - nz * fy), ty = -arm * (nz * fx - nx * fz),
    tz = -arm * (nx * fy - ny * fx);
}

} // namespace law

/// What one step of a sphere–wall contact gives the sphere.
struct SphereWallResponse {
    Vec3 force;       ///< on the sphere (body B), N; the wall receives −force
    Vec3 torque;      ///< on the sphere about its centre, N m
    Real normalForce; ///< F_n ≥ 0, N
    Real sliding;     ///< S of this step, m
};

/// One step of a contact between a sphere and a wall (body A), the form plane and mesh walls
/// use: n is the unit normal from the wall towards the sphere centre, δ > 0 the overlap, r
/// the radius (R* = r), v and ω the sphere's velocity and spin, u the velocity of the wall's
/// material point at the contact. The sphere's material point at p = x − arm·n (arm = r − δ/2)
/// moves at v − arm ω × n; the tangential part of its velocity relative to u, times dt, is the
/// increment, and the spring first turns with the pair's mean spin ½ n·ω about n. Written on
/// plain numbers and stored once: GCC kept the Eigen form's temporaries on the stack, and the
/// loads of them stalled on their stores (perf of the membrane's contact loop, session 24).
inline SphereWallResponse sphereWallStep(const Vec3& n, Real overlap, Real radius, const Vec3& v,
                                         const Vec3& w, const Vec3& u, Real dt,
                                         const PairParams& pair, ShearHistory& history) {
    const Real nx = n.x(), ny = n.y(), nz = n.z();
    const Real arm = radius - 0.5 * overlap;
    Real dux, duy, duz, twist;
    law::wallIncrement(nx, ny, nz, arm, v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), u.x(), u.y(),
                       u.z(), dt, dux, duy, duz, twist);
    Real sx = history.shearForce.x(), sy = history.shearForce.y(), sz = history.shearForce.z();
    law::rotateShear(nx, ny, nz, twist, sx, sy, sz);
    Real fx, fy, fz, kn, ks;
    SphereWallResponse r;
    law::hertzMindlin(nx, ny, nz, overlap, radius, dux, duy, duz, pair, sx, sy, sz,
                      history.slidingDistance, history.frictionalWork, fx, fy, fz, r.normalForce,
                      r.sliding, kn, ks);
    history.shearForce = Vec3(sx, sy, sz);
    r.force = Vec3(fx, fy, fz);
    Real tx, ty, tz;
    law::wallTorque(nx, ny, nz, arm, fx, fy, fz, tx, ty, tz);
    r.torque = Vec3(tx, ty, tz);
    return r;
}

} // namespace abrade
