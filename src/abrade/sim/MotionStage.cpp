/// The motion stages of a step: local damping, leapfrog kick and drift of every body,
/// then member spheres follow rigidly (x = X + q·r_local, v = V + ω × (x − X)).

#include "abrade/integrate/FreeRotation.hpp"
#include "abrade/sim/ParallelFor.hpp"
#include "abrade/sim/Simulation.hpp"
#include "abrade/sim/StateCheck.hpp"

#include <atomic>
#include <cmath>

namespace abrade {

namespace {

// Local (non-viscous) damping per degree of freedom (physics.md §2):
// F_i ← F_i − α |F_i| sgn(v_i), with the on-step velocity estimate v + ½ a Δt.
// (copysign differs from sgn only when the estimate is exactly ±0, where YADE's sgn gives
// no damping; that needs v_i + ½ a_i Δt to cancel exactly, which has measure zero.)
// Returns the damping load added.
inline Vec3 dampComponents(Vec3& load, const Vec3& velocity, const Vec3& acceleration, Real alpha,
                           Real dt) {
    Vec3 damping;
    for (int i = 0; i < 3; ++i)
        damping[i] =
            -std::copysign(alpha * std::abs(load[i]), velocity[i] + 0.5 * dt * acceleration[i]);
    load += damping;
    return damping;
}

// The work a damping load takes out over a step, J: the load against the mean of the
// velocities before and after the kick, the leapfrog's displacement around the step's
// position (so that it balances the energy to second order in Δt).
inline Real dampingWorkOf(const Vec3& damping, const Vec3& before, const Vec3& after, Real dt) {
    return -0.5 * dt * damping.dot(before + after);
}

// q ← exp(ω dt) q: a prescribed rotation at constant world angular velocity.
inline Quat rotatedBy(const Quat& q, const Vec3& omega, Real dt) {
    const Real angle = omega.norm() * dt;
    if (angle == 0) return q;
    return (Quat(Eigen::AngleAxis<Real>(angle, omega.normalized())) * q).normalized();
}

// Places the single member of lone sphere i at its body's x, v and ω.
inline void placeLoneSphere(SphereStore& spheres, const BodyStore& b, std::int64_t i) {
    const SphereId s = b.firstSphere[i];
    spheres.geometry[s].position = b.position[i];
    spheres.motion[s] = SphereMotion{b.velocity[i], b.angularVelocity[i]};
}

} // namespace

bool Simulation::integrateBodies() {
    const Real dt = m_dt, alpha = m_settings.damping;
    const Vec3 freeGravity = m_settings.dampGravity ? Vec3::Zero() : m_settings.gravity;
    const Vec3 dampedGravity = m_settings.dampGravity ? m_settings.gravity : Vec3::Zero();
    const Real maxTravel = m_settings.maxStepTravel;
    BodyStore& b = m_bodies;
    const std::int64_t n = std::int64_t(b.size());
    if (m_trackDampingWork) m_bodyDampingWork.assign(std::size_t(n), 0);
    Real* const dampingWork = m_trackDampingWork ? m_bodyDampingWork.data() : nullptr;
    // Each body is screened for the state check as soon as it is integrated, while its values
    // are at hand (a pass of its own over the bodies measured 5-7% of a step of 27,000
    // spheres, this about 3%: docs/reliability.md). Only ever set.
    std::atomic<bool> failed = false;
    // Inlined into the loop: called once per body (GCC's choice for so large a body), it
    // reloaded every array's address from its captures for each body.
    const auto integrate = [&](std::int64_t i) __attribute__((always_inline)) {
        const bool lone = b.isLoneSphere[i];
        switch (b.motion[i]) {
        case Motion::Fixed:
            break;
        case Motion::Prescribed:
            b.position[i] += b.velocity[i] * dt;
            if (lone)
                placeMembers(i);
            else
                b.orientation[i] = rotatedBy(b.orientation[i], b.angularVelocity[i], dt);
            break;
        case Motion::Free: {
            // Translation: by default gravity is added after damping, so it is not damped and
            // a free fall is exact; with dampGravity it is part of the damped unbalanced force,
            // so a body resting under gravity has no damping force left to chatter
            // (docs/engine.md).
            const Real invMass = b.inverseMass[i];
            Vec3 force = b.contactForce[i] + b.appliedForce[i] + b.mass[i] * dampedGravity;
            const Vec3 dampingForce =
                dampComponents(force, b.velocity[i], force * invMass + freeGravity, alpha, dt);
            const Vec3 velocityBefore = b.velocity[i], angularVelocityBefore = b.angularVelocity[i];
            b.velocity[i] += (force * invMass + freeGravity) * dt;
            b.position[i] += b.velocity[i] * dt;
            Vec3 dampingTorque = Vec3::Zero();
            // Only read where tracked (dampingWork), as the loads above.
            const auto work = [&] {
                return dampingWorkOf(dampingForce, velocityBefore, b.velocity[i], dt) +
                       dampingWorkOf(dampingTorque, angularVelocityBefore, b.angularVelocity[i],
                                     dt);
            };

            Vec3 torque = b.contactTorque[i] + b.appliedTorque[i];
            if (lone) {
                // Isotropic inertia: ω̇ = T/I; the orientation of a centred sphere is not needed.
                const Real invInertia = b.inverseInertia[i][0];
                dampingTorque =
                    dampComponents(torque, b.angularVelocity[i], torque * invInertia, alpha, dt);
                b.angularVelocity[i] += torque * (dt * invInertia);
                if (dampingWork) dampingWork[i] = work();
                // A lone sphere is its own member: placed while it is hot, and inline.
                placeLoneSphere(m_spheres, b, i);
                break;
            }
            Quat& q = b.orientation[i];
            const Vec3& inverseInertia = b.inverseInertia[i];
            if (torque.squaredNorm() != 0) {
                const Vec3 angularAcceleration =
                    q * Vec3((q.conjugate() * torque).cwiseProduct(inverseInertia));
                dampingTorque =
                    dampComponents(torque, b.angularVelocity[i], angularAcceleration, alpha, dt);
                // Kick the world angular momentum by the full step...
                b.angularMomentum[i] += torque * dt;
            }
            // ...then drift the free rotor (the identity for a body without angular momentum).
            if (b.angularMomentum[i].squaredNorm() != 0) {
                const Vec3 bodyMomentum = freeRotation(q, b.angularMomentum[i], inverseInertia, dt);
                b.angularVelocity[i] = q * Vec3(bodyMomentum.cwiseProduct(inverseInertia));
            }
            if (dampingWork) dampingWork[i] = work();
            break;
        }
        }
        if (mayHaveFault(b, std::size_t(i), dt, maxTravel))
            failed.store(true, std::memory_order_relaxed);
    };
    parallelFor(m_settings.threads, n, integrate);
    for (PlaneWall& p : m_planes) {
        p.point += p.velocity * dt;
        p.travelSinceBuild += p.velocity.norm() * dt;
    }
    return failed.load(std::memory_order_relaxed);
}

namespace {

// Places member s of a clump at (x, v, ω) whose body→world rotation matrix is `rotation`.
inline void placeMember(SphereStore& spheres, SphereId s, const Vec3& x, const Vec3& v,
                        const Vec3& w, const Mat3& rotation) {
    const Vec3 offset = rotation * spheres.localPosition[s];
    spheres.geometry[s].position = x + offset;
    spheres.motion[s] = SphereMotion{v + w.cross(offset), w};
}

} // namespace

void Simulation::placeMembers(std::int64_t i) {
    const BodyStore& b = m_bodies;
    const SphereId first = b.firstSphere[i];
    const Vec3& x = b.position[i];
    const Vec3& v = b.velocity[i];
    const Vec3& w = b.angularVelocity[i];
    if (b.isLoneSphere[i]) {
        placeLoneSphere(m_spheres, b, i);
        return;
    }
    const Mat3 rotation = b.orientation[i].toRotationMatrix();
    for (SphereId s = first; s < first + b.sphereCount[i]; ++s)
        placeMember(m_spheres, s, x, v, w, rotation);
}

void Simulation::placeContactMembers(std::int64_t k) {
    const BodyId i = m_activeBodies[k];
    const BodyStore& b = m_bodies;
    const Mat3 rotation = b.orientation[i].toRotationMatrix();
    for (std::int32_t m = m_memberStart[k]; m < m_memberStart[k + 1]; ++m)
        placeMember(m_spheres, m_contactMembers[m], b.position[i], b.velocity[i],
                    b.angularVelocity[i], rotation);
}

void Simulation::updateMemberSpheres() {
    // Lone spheres were placed as they were integrated. Of a clump, only the members in some
    // candidate contact are needed every step (in a dense sample of 200-sphere clumps, a
    // small part of them); the others are placed when the contact list is rebuilt or when
    // someone reads the spheres.
    const std::int64_t n = std::int64_t(m_activeBodies.size());
    parallelFor(m_settings.threads, n, [&](std::int64_t k) {
        if (!m_bodies.isLoneSphere[m_activeBodies[k]]) placeContactMembers(k);
    });
    m_spheresStale = m_hasIdleMembers;
}

void Simulation::placeAllMembers() {
    const std::int64_t n = std::int64_t(m_bodies.size());
    parallelFor(m_settings.threads, n, [&](std::int64_t i) { placeMembers(i); });
    m_spheresStale = false;
}

const SphereStore& Simulation::spheres() {
    if (m_spheresStale) placeAllMembers();
    return m_spheres;
}

} // namespace abrade
