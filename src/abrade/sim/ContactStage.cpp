/// The contact stages of a step: narrow phase + law for every candidate pair, scattered
/// into per-partition buffers, then the deterministic reduction onto spheres, bodies and
/// walls (see contact/ForcePartitions.hpp).

#include "abrade/sim/ParallelFor.hpp"
#include "abrade/sim/Simulation.hpp"

#include <cmath>

namespace abrade {

namespace {

using Accumulator = ForcePartitions::Accumulator;

// One law code path for every pair: geometry in, force on B out (DESIGN.md example 4).
// n points from A to B; relativeVelocity is that of B's material point w.r.t. A's.
inline Vec3 applyLaw(const Vec3& n, Real overlap, Real effRadius, const Vec3& relativeVelocity,
                     Real meanSpin, const PairParams& pair, Real dt, ShearHistory& history,
                     ContactOutput& out) {
    const Vec3 tangential = relativeVelocity - n * n.dot(relativeVelocity);
    rotateShearForce(history.shearForce, n, meanSpin * dt);
    const ContactResponse r = hertzMindlin(n, overlap, effRadius, tangential * dt, pair, history);
    out = ContactOutput{r.normalForce, r.sliding, overlap};
    return r.force;
}

// A candidate pair that is not touching: no force, and the shear spring is cut.
inline void separate(ShearHistory& history, ContactOutput& out) {
    if (out.overlap != 0) out = ContactOutput{};
    if (history.shearForce.squaredNorm() != 0) history.shearForce.setZero();
}

} // namespace

void Simulation::computeContactForces() {
    const Real dt = m_dt;
    const SphereGeometry* geometry = m_spheres.geometry.data();
    const SphereMotion* motion = m_spheres.motion.data();
    const MaterialId* material = m_spheres.material.data();
    const std::uint64_t* keys = m_sphereContacts.keys.data();
    ShearHistory* history = m_sphereContacts.history.data();
    ContactOutput* output = m_sphereContacts.output.data();
    const std::int32_t partitions = m_partitions.count();

    parallelFor(m_settings.threads, partitions, [&](std::int64_t p) {
        Accumulator* buffer = m_partitions.clearedBuffer(std::int32_t(p));
        for (std::int64_t k = m_partitions.firstPair(p); k < m_partitions.endPair(p); ++k) {
            const std::int32_t a = keyFirst(keys[k]), b = keySecond(keys[k]);
            const SphereGeometry& ga = geometry[a];
            const SphereGeometry& gb = geometry[b];
            const Vec3 d = gb.position - ga.position;
            const Real reach = ga.radius + gb.radius;
            const Real dist2 = d.squaredNorm();
            if (dist2 >= reach * reach) {
                separate(history[k], output[k]);
                continue;
            }
            const Real dist = std::sqrt(dist2);
            const Vec3 n = d * (1 / dist);
            const Real overlap = reach - dist;
            const Real armA = ga.radius - 0.5 * overlap, armB = gb.radius - 0.5 * overlap;
            // Material-point velocities at p = x_a + armA·n = x_b − armB·n:
            // v_b − armB ω_b × n − (v_a + armA ω_a × n), one cross product.
            const Vec3 relative =
                motion[b].velocity - motion[a].velocity -
                (armB * motion[b].angularVelocity + armA * motion[a].angularVelocity).cross(n);
            const Real meanSpin =
                0.5 * n.dot(motion[a].angularVelocity + motion[b].angularVelocity);
            const Vec3 f = applyLaw(n, overlap, ga.radius * gb.radius / reach, relative, meanSpin,
                                    pairParams(material[a], material[b]), dt, history[k],
                                    output[k]);
            // Both contact arms lie along n, so each torque is −arm · (n × F).
            const Vec3 nf = n.cross(f);
            Accumulator& accA = buffer[m_partitions.pairSlots(k)[0]];
            Accumulator& accB = buffer[m_partitions.pairSlots(k)[1]];
            accA.force -= f;
            accA.torque -= armA * nf;
            accB.force += f;
            accB.torque -= armB * nf;
        }
    });

    // Sphere–plane contacts: A is the wall, B the sphere; the load is on the sphere.
    const std::int64_t wallPairs = std::int64_t(m_wallContacts.size());
    const PlaneWall* planes = m_planes.data();
    const std::uint64_t* wallKeys = m_wallContacts.keys.data();
    ShearHistory* wallHistory = m_wallContacts.history.data();
    ContactOutput* wallOutput = m_wallContacts.output.data();
    Accumulator* wallLoads = m_wallLoads.data();
    parallelFor(m_settings.threads, wallPairs, [&](std::int64_t k) {
        const std::int32_t s = keyFirst(wallKeys[k]);
        const PlaneWall& w = planes[keySecond(wallKeys[k])];
        const SphereGeometry& g = geometry[s];
        const Real overlap = g.radius - w.normal.dot(g.position - w.point);
        if (overlap <= 0) {
            separate(wallHistory[k], wallOutput[k]);
            wallLoads[k] = Accumulator{};
            return;
        }
        const Real arm = g.radius - 0.5 * overlap;
        // The sphere's material point at p = x − arm·n moves at v − arm ω × n.
        const Vec3 relative =
            motion[s].velocity - arm * motion[s].angularVelocity.cross(w.normal) - w.velocity;
        const Real meanSpin = 0.5 * w.normal.dot(motion[s].angularVelocity);
        const Vec3 f = applyLaw(w.normal, overlap, g.radius, relative, meanSpin,
                                pairParams(w.material, material[s]), dt, wallHistory[k],
                                wallOutput[k]);
        wallLoads[k] = Accumulator{f, -arm * w.normal.cross(f)};
    });
}

void Simulation::reduceForces() {
    const std::int64_t nBodies = std::int64_t(m_bodies.size());
    const Accumulator* wallLoads = m_wallLoads.data();
    parallelFor(m_settings.threads, nBodies, [&](std::int64_t b) {
        const SphereId first = m_bodies.firstSphere[b];
        const Vec3& centre = m_bodies.position[b];
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        for (SphereId s = first; s < first + m_bodies.sphereCount[b]; ++s) {
            Accumulator acc = m_partitions.gather(s);
            // A sphere's wall contacts are contiguous: wall keys are sorted by sphere.
            for (std::int32_t k = m_wallStart[s]; k < m_wallStart[s + 1]; ++k) {
                acc.force += wallLoads[k].force;
                acc.torque += wallLoads[k].torque;
            }
            m_spheres.force[s] = acc.force;
            m_spheres.torque[s] = acc.torque;
            force += acc.force;
            torque += acc.torque + (m_spheres.geometry[s].position - centre).cross(acc.force);
        }
        m_bodies.contactForce[b] = force;
        m_bodies.contactTorque[b] = torque;
    });

    // Walls: few of them, summed serially in key order.
    for (PlaneWall& w : m_planes) w.force.setZero();
    for (std::size_t k = 0; k < m_wallContacts.size(); ++k)
        m_planes[keySecond(m_wallContacts.keys[k])].force -= wallLoads[k].force;
}

} // namespace abrade
