/// The contact stages of a step: narrow phase + law for every candidate pair, scattered
/// into per-partition buffers, then the deterministic reduction onto spheres, bodies and
/// walls (see contact/ForcePartitions.hpp).

#include "abrade/sim/ParallelFor.hpp"
#include "abrade/sim/Simulation.hpp"

#include <cmath>

namespace abrade {

namespace {

using Accumulator = ForcePartitions::Accumulator;

// Pairs handled per vectorised block of the sphere–sphere loop.
constexpr int kBlock = 64;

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
    const PairParams* pairTable = m_pairParams.data();
    const std::int32_t nMaterials = std::int32_t(m_materials.size());
    const std::int32_t partitions = m_partitions.count();

    parallelFor(m_settings.threads, partitions, [&](std::int64_t p) {
        Accumulator* buffer = m_partitions.clearedBuffer(std::int32_t(p));
        const std::int64_t end = m_partitions.endPair(p);
        // Blocks of pairs: the law runs branch-free over a block (a loop the compiler
        // vectorises), then the forces of the touching pairs are scattered in order.
        for (std::int64_t start = m_partitions.firstPair(p); start < end; start += kBlock) {
            const int count = int(std::min<std::int64_t>(kBlock, end - start));
            alignas(64) Real fx[kBlock], fy[kBlock], fz[kBlock];
            alignas(64) Real tx[kBlock], ty[kBlock], tz[kBlock];
            alignas(64) Real armsA[kBlock], armsB[kBlock];
            alignas(64) std::int32_t touching[kBlock];
#pragma omp simd
            for (int i = 0; i < count; ++i) {
                const std::int64_t k = start + i;
                const std::int32_t a = keyFirst(keys[k]), b = keySecond(keys[k]);
                const SphereGeometry& ga = geometry[a];
                const SphereGeometry& gb = geometry[b];
                const Vec3 d = gb.position - ga.position;
                const Real reach = ga.radius + gb.radius;
                const Real dist = std::sqrt(d.squaredNorm());
                const bool touches = dist < reach;
                const Vec3 n = d * (1 / dist);
                const Real overlap = touches ? reach - dist : Real(0);
                const Real armA = ga.radius - 0.5 * overlap, armB = gb.radius - 0.5 * overlap;
                // Material-point velocities at p = x_a + armA·n = x_b − armB·n:
                // v_b − armB ω_b × n − (v_a + armA ω_a × n), one cross product.
                const Vec3 relative =
                    motion[b].velocity - motion[a].velocity -
                    (armB * motion[b].angularVelocity + armA * motion[a].angularVelocity)
                        .cross(n);
                const Vec3 tangential = relative - n * n.dot(relative);
                const Real meanSpin =
                    0.5 * n.dot(motion[a].angularVelocity + motion[b].angularVelocity);
                ShearHistory h = history[k];
                rotateShearForce(h.shearForce, n, meanSpin * dt);
                const ContactResponse r =
                    hertzMindlin(n, overlap, ga.radius * gb.radius / reach, tangential * dt,
                                 pairTable[material[a] * nMaterials + material[b]], h);
                // A candidate that does not touch: no force, and its shear spring is cut.
                history[k].shearForce = touches ? h.shearForce : Vec3::Zero();
                history[k].slidingDistance = touches ? h.slidingDistance
                                                     : history[k].slidingDistance;
                history[k].frictionalWork = touches ? h.frictionalWork
                                                    : history[k].frictionalWork;
                output[k] = touches ? ContactOutput{r.normalForce, r.sliding, overlap}
                                    : ContactOutput{};
                const Vec3 f = touches ? r.force : Vec3::Zero();
                // Both contact arms lie along n, so each torque is −arm · (n × F).
                const Vec3 nf = n.cross(f);
                fx[i] = f.x(), fy[i] = f.y(), fz[i] = f.z();
                tx[i] = nf.x(), ty[i] = nf.y(), tz[i] = nf.z();
                armsA[i] = armA, armsB[i] = armB;
                touching[i] = touches;
            }
            for (int i = 0; i < count; ++i) {
                if (!touching[i]) continue;
                const Vec3 f(fx[i], fy[i], fz[i]), nf(tx[i], ty[i], tz[i]);
                Accumulator& accA = buffer[m_partitions.pairSlots(start + i)[0]];
                Accumulator& accB = buffer[m_partitions.pairSlots(start + i)[1]];
                accA.force -= f;
                accA.torque -= armsA[i] * nf;
                accB.force += f;
                accB.torque -= armsB[i] * nf;
            }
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

    computeMeshContactForces();
}

void Simulation::reduceForces() {
    // Bodies without candidate contacts had their loads zeroed at the last build.
    const std::int64_t nActive = std::int64_t(m_activeBodies.size());
    const Accumulator* wallLoads = m_wallLoads.data();
    parallelFor(m_settings.threads, nActive, [&](std::int64_t k) {
        const BodyId b = m_activeBodies[k];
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
            m_meshContacts.addSphereLoads(s, acc);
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
    reduceMeshForces();
}

} // namespace abrade
