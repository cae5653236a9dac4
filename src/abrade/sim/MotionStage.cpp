/// The motion stages of a step: local damping, leapfrog kick and drift of every body,
/// then member spheres follow rigidly (x = X + q·r_local, v = V + ω × (x − X)).

#include "abrade/integrate/FreeRotation.hpp"
#include "abrade/sim/ParallelFor.hpp"
#include "abrade/sim/Simulation.hpp"

#include <cmath>

namespace abrade {

namespace {

inline Real sign(Real x) { return Real((x > 0) - (x < 0)); }

// Local (non-viscous) damping per degree of freedom (physics.md §2):
// F_i ← F_i − α |F_i| sgn(v_i), with the on-step velocity estimate v + ½ a Δt.
inline void dampComponents(Vec3& load, const Vec3& velocity, const Vec3& acceleration, Real alpha,
                           Real dt) {
    for (int i = 0; i < 3; ++i)
        load[i] -= alpha * std::abs(load[i]) * sign(velocity[i] + 0.5 * dt * acceleration[i]);
}

// q ← exp(ω dt) q: a prescribed rotation at constant world angular velocity.
inline Quat rotatedBy(const Quat& q, const Vec3& omega, Real dt) {
    const Real angle = omega.norm() * dt;
    if (angle == 0) return q;
    return (Quat(Eigen::AngleAxis<Real>(angle, omega.normalized())) * q).normalized();
}

} // namespace

void Simulation::integrateBodies() {
    const Real dt = m_dt, alpha = m_settings.damping;
    const Vec3 g = m_settings.gravity;
    BodyStore& b = m_bodies;
    const std::int64_t n = std::int64_t(b.size());
    parallelFor(m_settings.threads, n, [&](std::int64_t i) {
        const bool lone = b.isLoneSphere[i];
        switch (b.motion[i]) {
        case Motion::Fixed:
            return;
        case Motion::Prescribed:
            b.position[i] += b.velocity[i] * dt;
            if (!lone) b.orientation[i] = rotatedBy(b.orientation[i], b.angularVelocity[i], dt);
            return;
        case Motion::Free:
            break;
        }
        // Translation: gravity is added after damping, so it is not damped.
        const Real m = b.mass[i];
        Vec3 force = b.contactForce[i] + b.appliedForce[i];
        dampComponents(force, b.velocity[i], force / m + g, alpha, dt);
        b.velocity[i] += (force / m + g) * dt;
        b.position[i] += b.velocity[i] * dt;

        Vec3 torque = b.contactTorque[i] + b.appliedTorque[i];
        const Vec3& inertia = b.principalInertia[i];
        if (lone) {
            // Isotropic inertia: ω̇ = T/I; the orientation of a centred sphere is not needed.
            dampComponents(torque, b.angularVelocity[i], torque / inertia[0], alpha, dt);
            b.angularVelocity[i] += torque * (dt / inertia[0]);
            return;
        }
        Quat& q = b.orientation[i];
        const Vec3 angularAcceleration = q * Vec3((q.conjugate() * torque).cwiseQuotient(inertia));
        dampComponents(torque, b.angularVelocity[i], angularAcceleration, alpha, dt);
        // Kick the world angular momentum by the full step, then drift the free rotor.
        b.angularMomentum[i] += torque * dt;
        const Vec3 bodyMomentum = freeRotation(q, b.angularMomentum[i], inertia, dt);
        b.angularVelocity[i] = q * Vec3(bodyMomentum.cwiseQuotient(inertia));
    });
    for (PlaneWall& p : m_planes) {
        p.point += p.velocity * dt;
        p.travelSinceBuild += p.velocity.norm() * dt;
    }
}

void Simulation::updateMemberSpheres() {
    const BodyStore& b = m_bodies;
    const std::int64_t n = std::int64_t(b.size());
    parallelFor(m_settings.threads, n, [&](std::int64_t i) {
        const SphereId first = b.firstSphere[i];
        const Vec3& x = b.position[i];
        const Vec3& v = b.velocity[i];
        const Vec3& w = b.angularVelocity[i];
        if (b.isLoneSphere[i]) {
            m_spheres.geometry[first].position = x;
            m_spheres.motion[first] = SphereMotion{v, w};
            return;
        }
        const Mat3 rotation = b.orientation[i].toRotationMatrix();
        for (SphereId s = first; s < first + b.sphereCount[i]; ++s) {
            const Vec3 offset = rotation * m_spheres.localPosition[s];
            m_spheres.geometry[s].position = x + offset;
            m_spheres.motion[s] = SphereMotion{v + w.cross(offset), w};
        }
    });
}

} // namespace abrade
