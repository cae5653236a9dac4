/// The motion stages of a step: local damping, leapfrog kick and drift of every body,
/// then member spheres follow rigidly (x = X + q·r_local, v = V + ω × (x − X)).

#include "abrade/core/ParallelFor.hpp"
#include "abrade/integrate/FreeRotation.hpp"
#include "abrade/sim/Simulation.hpp"
#include "abrade/sim/StateCheck.hpp"

#include <atomic>
#include <cmath>

namespace abrade {

namespace {

// Local (non-viscous) damping of one degree of freedom (physics.md §2): the load
// −α |F| sgn(v), with the on-step velocity estimate v + ½ a Δt. (copysign differs from sgn
// only when the estimate is exactly ±0, where YADE's sgn gives no damping; that needs
// v + ½ a Δt to cancel exactly, which has measure zero.)
inline Real dampingOf(Real load, Real velocity, Real acceleration, Real alpha, Real dt) {
    return -std::copysign(alpha * std::abs(load), velocity + 0.5 * dt * acceleration);
}

// Damps each component of `load`; returns the damping load added.
inline Vec3 dampComponents(Vec3& load, const Vec3& velocity, const Vec3& acceleration, Real alpha,
                           Real dt) {
    Vec3 damping;
    for (int i = 0; i < 3; ++i)
        damping[i] = dampingOf(load[i], velocity[i], acceleration[i], alpha, dt);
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

// What a step of free motion needs besides the body.
struct StepConstants {
    Real dt, alpha, maxTravel;
    Vec3 freeGravity;   ///< added after damping (the default: a free fall is exact)
    Vec3 dampedGravity; ///< part of the damped unbalanced force (dampGravity)
};

// A free body's translation over the step, as kickAndDrift computed it.
struct Translation {
    Vec3 velocityBefore, velocity, position, dampingForce;
    Real dampingWork(Real dt) const {
        return dampingWorkOf(dampingForce, velocityBefore, velocity, dt);
    }
};

// Kicks and drifts free body i: by default gravity is added after damping, so it is not
// damped and a free fall is exact; with dampGravity it is part of the damped unbalanced
// force, so a body resting under gravity has no damping force left to chatter
// (docs/engine.md). The new state is computed in locals and stored once: a Vec3 is stored as
// two lanes and one, and a load of it right after stalls on the stores (perf of B1d put a
// fifth of the integration on one such load).
inline Translation kickAndDrift(BodyStore& b, std::int64_t i, const StepConstants& k) {
    const Real invMass = b.inverseMass[i];
    Vec3 force = b.contactForce[i] + b.appliedForce[i] + b.mass[i] * k.dampedGravity;
    const Vec3 before = b.velocity[i];
    const Vec3 damping =
        dampComponents(force, before, force * invMass + k.freeGravity, k.alpha, k.dt);
    const Vec3 velocity = before + (force * invMass + k.freeGravity) * k.dt;
    const Vec3 position = b.position[i] + velocity * k.dt;
    b.velocity[i] = velocity;
    b.position[i] = position;
    return {before, velocity, position, damping};
}

// A step of free lone sphere i, which is its own member and is placed at once: the body
// step above with isotropic inertia (ω̇ = T/I; the orientation of a centred sphere is not
// needed), written out per component and stored once. The same arithmetic, but GCC keeps
// Eigen's temporaries of the general path on the stack, and B1d (lone spheres only) spent a
// fifth of its step here. Returns the fault screen (mayHaveFault).
inline bool stepFreeLoneSphere(BodyStore& b, SphereStore& spheres, std::int64_t i,
                               const StepConstants& k, Real* dampingWork) {
    const Real mass = b.mass[i], invMass = b.inverseMass[i], invInertia = b.inverseInertia[i][0];
    const Real dt = k.dt;
    Vec3 position, velocity, angularVelocity;
    Real work = 0;
    for (int c = 0; c < 3; ++c) {
        Real force = b.contactForce[i][c] + b.appliedForce[i][c] + mass * k.dampedGravity[c];
        const Real v0 = b.velocity[i][c];
        const Real dampingForce =
            dampingOf(force, v0, force * invMass + k.freeGravity[c], k.alpha, dt);
        force += dampingForce;
        velocity[c] = v0 + (force * invMass + k.freeGravity[c]) * dt;
        position[c] = b.position[i][c] + velocity[c] * dt;
        Real torque = b.contactTorque[i][c] + b.appliedTorque[i][c];
        const Real w0 = b.angularVelocity[i][c];
        const Real dampingTorque = dampingOf(torque, w0, torque * invInertia, k.alpha, dt);
        torque += dampingTorque;
        angularVelocity[c] = w0 + torque * (dt * invInertia);
        work += dampingForce * (v0 + velocity[c]) + dampingTorque * (w0 + angularVelocity[c]);
    }
    if (dampingWork) dampingWork[i] = -0.5 * dt * work;
    b.position[i] = position;
    b.velocity[i] = velocity;
    b.angularVelocity[i] = angularVelocity;
    const SphereId s = b.firstSphere[i];
    spheres.geometry[s].position = position;
    spheres.motion[s] = SphereMotion{velocity, angularVelocity};
    return mayHaveFault(b, std::size_t(i), velocity, angularVelocity, dt, k.maxTravel);
}

} // namespace

Simulation::MotionOutcome Simulation::moveBodies() {
    const Real dt = m_dt, alpha = m_settings.damping;
    const Real maxTravel = m_settings.maxStepTravel;
    const StepConstants constants{dt, alpha, maxTravel,
                                  m_settings.dampGravity ? Vec3::Zero() : m_settings.gravity,
                                  m_settings.dampGravity ? m_settings.gravity : Vec3::Zero()};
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
        if (lone && b.motion[i] == Motion::Free) {
            if (stepFreeLoneSphere(b, m_spheres, i, constants, dampingWork))
                failed.store(true, std::memory_order_relaxed);
            return;
        }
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
            const Translation moved = kickAndDrift(b, i, constants);
            Vec3 dampingTorque = Vec3::Zero();
            const Vec3 angularVelocityBefore = b.angularVelocity[i];
            Vec3 torque = b.contactTorque[i] + b.appliedTorque[i];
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
            if (dampingWork)
                dampingWork[i] =
                    moved.dampingWork(dt) +
                    dampingWorkOf(dampingTorque, angularVelocityBefore, b.angularVelocity[i], dt);
            break;
        }
        }
        if (mayHaveFault(b, std::size_t(i), dt, maxTravel))
            failed.store(true, std::memory_order_relaxed);
    };
    // Lone spheres were placed as they were integrated. Of a clump, only the members in some
    // candidate contact are needed every step (in a dense sample of 200-sphere clumps, a
    // small part of them); the others are placed when the contact list is rebuilt or when
    // someone reads the spheres.
    const std::int64_t nActive = std::int64_t(m_activeBodies.size());
    const auto place = [&](std::int64_t k) {
        if (!b.isLoneSphere[m_activeBodies[k]]) placeContactMembers(k);
    };
    m_squaredTravel.resize(std::size_t(n));
    const auto travel = [&](std::int64_t i) { return recordSquaredTravel(i); };
    std::int64_t meshVertices = 0;
    for (const MeshWall& wall : m_meshes)
        meshVertices = std::max(meshVertices, std::int64_t(wall.mesh.vertices.size()));
    // One team: the bodies and the mesh vertices move, then the members are placed and the
    // bodies' travels measured, which need the new positions. The mesh's static halves of its
    // vertices are about the ranges whose loads each thread sums (sumMeshVertexForces).
    // Each vertex is measured and screened as it moves (like the bodies, and for the same
    // reason): its mesh's largest travel, and a vertex that is not finite for checkState.
    LargestTwo largestTravel;
    m_meshTravel.assign(m_meshes.size(), LargestTwo{});
    std::atomic<bool> meshesFailed = false;
    inTeam(m_settings.threads,
           n >= kSerialBelow || nActive >= kSerialBelow || meshVertices >= kSerialBelow, [&] {
               shareOf(n, integrate);
               for (std::size_t m = 0; m < m_meshes.size(); ++m) {
                   MeshWall& wall = m_meshes[m];
                   const auto move = [&](std::int64_t v) {
                       const Real travel2 = moveMeshVertex(wall, std::size_t(v));
                       if (!std::isfinite(travel2))
                           meshesFailed.store(true, std::memory_order_relaxed);
                       return travel2;
                   };
                   largestTwoOfShare(std::int64_t(wall.mesh.vertices.size()), move,
                                     m_meshTravel[m]);
               }
               teamBarrier();
               rangeShareOf(m_activeCuts, place);
               largestTwoOfShare(n, travel, largestTravel);
           });
    m_spheresStale = m_hasIdleMembers;
    for (PlaneWall& p : m_planes) {
        p.point += p.velocity * dt;
        p.travelSinceBuild += p.velocity.norm() * dt;
    }
    for (std::size_t m = 0; m < m_meshes.size(); ++m)
        m_meshes[m].displacementSinceBuild = std::sqrt(m_meshTravel[m].first);
    return {failed.load(std::memory_order_relaxed), meshesFailed.load(std::memory_order_relaxed),
            std::sqrt(largestTravel.first), std::sqrt(largestTravel.second)};
}

namespace {

// Places member s of a clump, whose centre in the body frame is `local`, at (x, v, ω) whose
// body→world rotation matrix is `rotation`.
inline void placeMember(SphereStore& spheres, SphereId s, const Vec3& local, const Vec3& x,
                        const Vec3& v, const Vec3& w, const Mat3& rotation) {
    const Vec3 offset = rotation * local;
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
        placeMember(m_spheres, s, m_spheres.localPosition[s], x, v, w, rotation);
}

void Simulation::placeContactMembers(std::int64_t k) {
    const BodyId i = m_activeBodies[k];
    const BodyStore& b = m_bodies;
    const Mat3 rotation = b.orientation[i].toRotationMatrix();
    for (std::int32_t m = m_memberStart[k]; m < m_memberStart[k + 1]; ++m)
        placeMember(m_spheres, m_contactMembers[m], m_contactMemberLocal[m], b.position[i],
                    b.velocity[i], b.angularVelocity[i], rotation);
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
