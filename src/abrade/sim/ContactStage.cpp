/// The contact stages of a step: narrow phase + law for every candidate pair, then the
/// deterministic reduction of contact forces onto spheres, bodies and walls.

#include "abrade/sim/Simulation.hpp"

#include <cmath>

namespace abrade {

namespace {

// Velocity of the material point at p of a sphere's body.
inline Vec3 pointVelocity(const SphereMotion& m, const Vec3& centre, const Vec3& p) {
    return m.velocity + m.angularVelocity.cross(p - centre);
}

// One law code path for every pair: geometry in, force out (DESIGN.md example 4).
// n points from A to B; relativeVelocity is that of B's material point w.r.t. A's.
inline void applyLaw(const Vec3& n, Real overlap, Real effRadius, const Vec3& point,
                     const Vec3& relativeVelocity, Real meanSpin, const PairParams& pair,
                     Real dt, ShearHistory& history, ContactOutput& out) {
    const Vec3 tangential = relativeVelocity - n * n.dot(relativeVelocity);
    rotateShearForce(history.shearForce, n, meanSpin * dt);
    const ContactResponse r = hertzMindlin(n, overlap, effRadius, tangential * dt, pair, history);
    out.force = r.force;
    out.point = point;
    out.normalForce = r.normalForce;
    out.sliding = r.sliding;
    out.stiffness = r.normalStiffness + r.shearStiffness;
    out.overlap = overlap;
}

// A pair that is a candidate but not touching: no force, and the shear spring is cut.
inline void separate(ShearHistory& history, ContactOutput& out) {
    history.shearForce.setZero();
    out = ContactOutput{};
}

} // namespace

void Simulation::computeContactForces() {
    const Real dt = m_dt;
    const std::int64_t pairs = std::int64_t(m_sphereContacts.size());
    const SphereGeometry* geometry = m_spheres.geometry.data();
    const SphereMotion* motion = m_spheres.motion.data();
    const MaterialId* material = m_spheres.material.data();
    const std::uint64_t* keys = m_sphereContacts.keys.data();
    ShearHistory* history = m_sphereContacts.history.data();
    ContactOutput* output = m_sphereContacts.output.data();

#pragma omp parallel for schedule(static) num_threads(m_settings.threads)
    for (std::int64_t k = 0; k < pairs; ++k) {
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
        const Vec3 n = d / dist;
        const Real overlap = reach - dist;
        const Vec3 point = ga.position + n * (ga.radius - 0.5 * overlap);
        const Vec3 relative = pointVelocity(motion[b], gb.position, point) -
                              pointVelocity(motion[a], ga.position, point);
        const Real meanSpin = 0.5 * n.dot(motion[a].angularVelocity + motion[b].angularVelocity);
        const Real effRadius = ga.radius * gb.radius / reach;
        applyLaw(n, overlap, effRadius, point, relative, meanSpin,
                 pairParams(material[a], material[b]), dt, history[k], output[k]);
    }

    // Sphere–plane contacts: A is the wall, B the sphere; the force is on the sphere.
    const std::int64_t wallPairs = std::int64_t(m_wallContacts.size());
    const PlaneWall* planes = m_planes.data();
    const std::uint64_t* wallKeys = m_wallContacts.keys.data();
    ShearHistory* wallHistory = m_wallContacts.history.data();
    ContactOutput* wallOutput = m_wallContacts.output.data();
#pragma omp parallel for schedule(static) num_threads(m_settings.threads)
    for (std::int64_t k = 0; k < wallPairs; ++k) {
        const std::int32_t s = keyFirst(wallKeys[k]);
        const PlaneWall& w = planes[keySecond(wallKeys[k])];
        const SphereGeometry& g = geometry[s];
        const Real overlap = g.radius - w.normal.dot(g.position - w.point);
        if (overlap <= 0) {
            separate(wallHistory[k], wallOutput[k]);
            continue;
        }
        const Vec3 point = g.position - w.normal * (g.radius - 0.5 * overlap);
        const Vec3 relative = pointVelocity(motion[s], g.position, point) - w.velocity;
        const Real meanSpin = 0.5 * w.normal.dot(motion[s].angularVelocity);
        applyLaw(w.normal, overlap, g.radius, point, relative, meanSpin,
                 pairParams(w.material, material[s]), dt, wallHistory[k], wallOutput[k]);
    }
}

void Simulation::reduceForces() {
    // Each sphere sums its own contacts in the fixed CSR order, so the result is the same
    // bits whatever the number of threads (DESIGN.md example 7).
    const std::int64_t nSpheres = std::int64_t(m_spheres.size());
    const ContactOutput* output = m_sphereContacts.output.data();
    const ContactOutput* wallOutput = m_wallContacts.output.data();
#pragma omp parallel for schedule(static) num_threads(m_settings.threads)
    for (std::int64_t s = 0; s < nSpheres; ++s) {
        const Vec3& x = m_spheres.geometry[s].position;
        Vec3 f = Vec3::Zero(), t = Vec3::Zero();
        for (std::int32_t e = m_sphereStart[s]; e < m_sphereStart[s + 1]; ++e) {
            const std::int32_t entry = m_sphereEntries[e];
            const ContactOutput& o = output[entry >> 1];
            const Vec3 fs = (entry & 1) ? o.force : Vec3(-o.force);
            f += fs;
            t += (o.point - x).cross(fs);
        }
        for (std::int32_t e = m_wallStart[s]; e < m_wallStart[s + 1]; ++e) {
            const ContactOutput& o = wallOutput[m_wallEntries[e]];
            f += o.force;
            t += (o.point - x).cross(o.force);
        }
        m_spheres.force[s] = f;
        m_spheres.torque[s] = t;
    }

    const std::int64_t nBodies = std::int64_t(m_bodies.size());
#pragma omp parallel for schedule(static) num_threads(m_settings.threads)
    for (std::int64_t b = 0; b < nBodies; ++b) {
        const SphereId first = m_bodies.firstSphere[b];
        if (m_bodies.isLoneSphere[b]) {
            m_bodies.contactForce[b] = m_spheres.force[first];
            m_bodies.contactTorque[b] = m_spheres.torque[first];
            continue;
        }
        const Vec3& centre = m_bodies.position[b];
        Vec3 f = Vec3::Zero(), t = Vec3::Zero();
        for (SphereId s = first; s < first + m_bodies.sphereCount[b]; ++s) {
            f += m_spheres.force[s];
            t += (m_spheres.geometry[s].position - centre).cross(m_spheres.force[s]) +
                 m_spheres.torque[s];
        }
        m_bodies.contactForce[b] = f;
        m_bodies.contactTorque[b] = t;
    }

    // Walls: few of them, summed serially in key order.
    for (PlaneWall& w : m_planes) w.force.setZero();
    for (std::size_t k = 0; k < m_wallContacts.size(); ++k)
        m_planes[keySecond(m_wallContacts.keys[k])].force -= wallOutput[k].force;
}

} // namespace abrade
