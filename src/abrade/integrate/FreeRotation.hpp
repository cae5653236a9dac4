#pragma once
/// Torque-free rotation of a rigid body in its principal frame: the symmetric splitting
/// of Dullweber, Leimkuhler & McLachlan (J. Chem. Phys. 107, 5840, 1997) and
/// McLachlan (1993). The free-rotor Hamiltonian Σ L_i²/(2 I_i) is split into three
/// one-axis rotors, each solved exactly; R1(h/2) R2(h/2) R3(h) R2(h/2) R1(h/2) is
/// symplectic, time-reversible and second order. It integrates Euler's equations with
/// the world angular momentum conserved to round-off and bounded energy error (no
/// drift); see docs/integration.md for why it replaces Omelyan's scheme here.

#include "abrade/core/Types.hpp"

namespace abrade {

namespace detail {

/// One exact rotor about body axis `axis` over h: the body turns by φ about that axis
/// and the body-frame angular momentum turns by −φ. The angle is φ = 2 atan(θ/2),
/// θ = L_axis h / I_axis (a Cayley step): within θ³/12 of the exact θ, an exact rotation
/// (so |L| and L_axis are kept), and free of trigonometric calls.
inline void rotor(int axis, Quat& q, Vec3& bodyMomentum, const Vec3& inverseInertia, Real h) {
    const Real t = Real(0.5) * bodyMomentum[axis] * h * inverseInertia[axis];
    // 1/(1 + t²): a DEM step turns a body by far less than 1e-3 rad, where the series
    // (error below t⁸ < 1e-24) replaces a long-latency division in this serial chain.
    const Real t2 = t * t;
    const Real inv = t2 < 1e-6 ? 1 - t2 * (1 - t2 * (1 - t2)) : 1 / (1 + t2);
    const Real c = (1 - t2) * inv, s = 2 * t * inv;
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    const Real li = bodyMomentum[i], lj = bodyMomentum[j];
    bodyMomentum[i] = c * li + s * lj;
    bodyMomentum[j] = -s * li + c * lj;
    // q ← q ⊗ (1, t e_axis), written out (the factor is sparse); the caller normalises q
    // once per step. With (i, j) the cyclic successors of the axis:
    // w' = w − t q_axis, q'_axis = q_axis + t w, q'_i = q_i + t q_j, q'_j = q_j − t q_i.
    Eigen::Matrix<Real, 4, 1>& c4 = q.coeffs(); // (x, y, z, w)
    const Real w = c4[3], qa = c4[axis], qi = c4[i], qj = c4[j];
    c4[3] = w - t * qa;
    c4[axis] = qa + t * w;
    c4[i] = qi + t * qj;
    c4[j] = qj - t * qi;
}

} // namespace detail

/// Advances orientation q (body → world) over dt with world angular momentum
/// `worldMomentum` held constant (no torque during the drift). `inverseInertia`: the
/// inverse principal moments. Returns the body-frame angular momentum at the end, from
/// which ω follows.
inline Vec3 freeRotation(Quat& q, const Vec3& worldMomentum, const Vec3& inverseInertia, Real dt) {
    Vec3 lb = q.conjugate() * worldMomentum;
    const Real half = Real(0.5) * dt;
    detail::rotor(0, q, lb, inverseInertia, half);
    detail::rotor(1, q, lb, inverseInertia, half);
    detail::rotor(2, q, lb, inverseInertia, dt);
    detail::rotor(1, q, lb, inverseInertia, half);
    detail::rotor(0, q, lb, inverseInertia, half);
    q.normalize();
    return lb;
}

} // namespace abrade
