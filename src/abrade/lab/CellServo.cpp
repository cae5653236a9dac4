#include "abrade/lab/CellServo.hpp"

#include "abrade/core/ParallelFor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace abrade {

namespace {

/// Tangent normal stiffness of a Hertz contact, k_n = 1.5 F_n / δ (physics.md §1).
Real normalStiffness(const ContactOutput& output) {
    return output.overlap > 0 ? 1.5 * output.normalForce / output.overlap : 0;
}

Real clamp(Real value, Real cap) {
    return std::clamp(value, -cap, cap);
}

} // namespace

MembraneServo::MembraneServo(const TriaxialCell& cell, const ServoSettings& settings)
    : m_cell(cell), m_settings(settings) {}

void MembraneServo::updateGeometry(const Simulation& sim, const DriveRequest* drive) {
    const auto x = sim.meshVertices(m_cell.membrane);
    const MeshWall& wall = sim.meshes()[std::size_t(m_cell.membrane)];
    const int threads = sim.settings().threads;
    const std::int64_t nVertices = std::int64_t(x.size());
    const std::int64_t nTriangles = std::int64_t(wall.mesh.triangles.size());
    const MeshContactList& contacts = sim.meshContacts();
    const std::int32_t groups = contacts.groupCount();
    const std::int32_t chunks = contacts.chunkCount();
    const BodyStore& bodies = sim.bodies();
    m_facetThirds.resize(std::size_t(nTriangles));
    m_areaVectors.resize(x.size());
    m_normals.resize(x.size());
    m_firstShare.resize(std::size_t(groups) + 1);
    m_chunkVertices.resize(std::size_t(chunks));
    m_stiffness.resize(x.size());
    m_followSpeed.resize(x.size());
    const auto forces = sim.meshVertexForces(m_cell.membrane);
    const Real dt = sim.currentTimeStep();
    // The vertices in parts of whole rings, at least two per part, so that a part that holds
    // an end ring also holds the ring it follows (drivePart).
    const std::int64_t rings = m_cell.rows + 1;
    const std::int64_t parts =
        std::max<std::int64_t>(1, std::min<std::int64_t>(threads, rings / 2));
    const auto partVertices = [&](std::int64_t part) {
        const auto [firstRing, endRing] = partRange(rings, part, parts);
        return std::array<std::int64_t, 2>{firstRing * m_cell.around, endRing * m_cell.around};
    };
    // The passes over facets, vertices, contacts and vertex ranges, each sum in an order that
    // does not depend on the number of threads, in one team (inTeam: a team start cost more
    // than some of the passes), each ending in the barrier of its static loop where the next
    // needs its results.
    const auto passes = [&]() {
    // Where each group's contact shares start, and the chunks cut into parts of about equal
    // shares (one thread, while the others measure facets).
#pragma omp single nowait
        {
            m_firstShare[0] = 0;
            for (std::int32_t g = 0; g < groups; ++g) {
                const bool membrane = contacts.mesh(g) == m_cell.membrane;
                m_firstShare[std::size_t(g) + 1] =
                    m_firstShare[std::size_t(g)] + (membrane ? contacts.contacts(g).size() : 0);
            }
            m_shares.resize(m_firstShare.back());
            weightedCuts(
                chunks, threads,
                [&](std::int64_t c) {
                    return m_firstShare[std::size_t(
                        c < chunks ? contacts.chunkBegin(std::int32_t(c)) : groups)];
                },
                m_chunkCuts);
        }
#pragma omp for schedule(static)
        for (std::int64_t t = 0; t < nTriangles; ++t) {
            // cylinderMesh orients its triangles with the right-hand normal outward.
            const auto& tri = wall.mesh.triangles[std::size_t(t)];
            m_facetThirds[std::size_t(t)] =
                (x[tri[1]] - x[tri[0]]).cross(x[tri[2]] - x[tri[0]]) / 6;
        }
#pragma omp for schedule(static)
        for (std::int64_t v = 0; v < nVertices; ++v) {
            // Gathered in ascending triangle order (MeshTopology::vertexTriangles).
            Vec3 area = Vec3::Zero();
            for (const std::int32_t t : wall.topology.vertexTriangles(std::int32_t(v)))
                area += m_facetThirds[std::size_t(t)];
            m_areaVectors[std::size_t(v)] = area;
            m_normals[std::size_t(v)] = area.normalized();
        }
        // Each vertex's stiffness k_v = Σ w² k_n and the normal speed u_v of the particle
        // surface at its contacts, weighted alike: each contact's shares (the costly part,
        // whose reads of the contacts and their bodies miss the cache), by chunk of groups,
        // noting the lowest and highest vertex each chunk's shares reach ...
        rangeShareOf(m_chunkCuts, [&](std::int64_t chunk) {
            std::int32_t lowest = std::numeric_limits<std::int32_t>::max(), highest = -1;
            const std::int32_t end = contacts.chunkEnd(std::int32_t(chunk));
            for (std::int32_t g = contacts.chunkBegin(std::int32_t(chunk)); g < end; ++g) {
                if (contacts.mesh(g) != m_cell.membrane) continue;
                const BodyId b = contacts.body(g);
                ContactShares* share = m_shares.data() + m_firstShare[std::size_t(g)];
                for (const MeshWallContact& c : contacts.contacts(g)) {
                    const auto& t = wall.mesh.triangles[std::size_t(c.triangle)];
                    const Real k = normalStiffness(c.output);
                    const Vec3 point = c.barycentric[0] * x[t[0]] + c.barycentric[1] * x[t[1]] +
                                       c.barycentric[2] * x[t[2]];
                    const Vec3 surface = bodies.velocity[b] + bodies.angularVelocity[b].cross(
                                                                  point - bodies.position[b]);
                    for (std::size_t corner = 0; corner < 3; ++corner) {
                        const Real weighted = c.barycentric[corner] * c.barycentric[corner] * k;
                        share->vertex[corner] = t[corner];
                        share->stiffness[corner] = weighted;
                        share->speed[corner] =
                            weighted * surface.dot(m_normals[std::size_t(t[corner])]);
                    }
                    lowest = std::min({lowest, t[0], t[1], t[2]});
                    highest = std::max({highest, t[0], t[1], t[2]});
                    ++share;
                }
            }
            m_chunkVertices[std::size_t(chunk)] = {lowest, highest};
        });
        teamBarrier();
        // ... then the sums in group order: one part of the vertices per thread, from the
        // chunks whose shares reach into it, so each vertex's sum is in share order whatever
        // the number of threads (and a thread mostly reads the shares it wrote: chunks follow
        // the bodies, vertices the rows); then, with `drive`, the part's velocities, which
        // need nothing from another part: no barrier between them.
#pragma omp for schedule(static) nowait
        for (std::int64_t part = 0; part < parts; ++part) {
            const auto [lo, hi] = partVertices(part);
            std::fill(m_stiffness.begin() + lo, m_stiffness.begin() + hi, 0);
            std::fill(m_followSpeed.begin() + lo, m_followSpeed.begin() + hi, 0);
            for (std::int32_t chunk = 0; chunk < chunks; ++chunk) {
                const auto [lowest, highest] = m_chunkVertices[std::size_t(chunk)];
                if (highest < lo || lowest >= hi) continue;
                const std::size_t first = m_firstShare[std::size_t(contacts.chunkBegin(chunk))];
                const std::size_t end = m_firstShare[std::size_t(contacts.chunkEnd(chunk))];
                for (std::size_t k = first; k < end; ++k)
                    for (std::size_t corner = 0; corner < 3; ++corner) {
                        const std::int32_t v = m_shares[k].vertex[corner];
                        if (v < lo || v >= hi) continue;
                        m_stiffness[std::size_t(v)] += m_shares[k].stiffness[corner];
                        m_followSpeed[std::size_t(v)] += m_shares[k].speed[corner];
                    }
            }
            for (std::int64_t v = lo; v < hi; ++v)
                if (m_stiffness[std::size_t(v)] > 0)
                    m_followSpeed[std::size_t(v)] /= m_stiffness[std::size_t(v)];
            if (drive) drivePart(*drive, forces, dt, std::size_t(lo), std::size_t(hi));
        }
    };
    inTeam(threads, /*worthATeam=*/true, passes);
}

std::pair<std::size_t, std::size_t> MembraneServo::servoedVertices() const {
    const std::size_t around = std::size_t(m_cell.around);
    return {around, std::size_t(m_cell.rows) * around};
}

void MembraneServo::drivePart(const DriveRequest& drive, std::span<const Vec3> forces, Real dt,
                              std::size_t lo, std::size_t hi) {
    const std::span<Vec3> velocities = drive.velocities;
    const auto [first, end] = servoedVertices();
    for (std::size_t v = std::max(lo, first); v < std::min(hi, end); ++v) {
        const Vec3& n = m_normals[v];
        const Real area = m_areaVectors[v].norm();
        // Particles push the membrane outward; the pressure pushes it in over the vertex's area.
        const Real excess = forces[v].dot(n) - drive.pressure * area;
        // With the particles, plus the correction of the force error; inward no faster than
        // the contact speed, outward as fast as the servo asks, so the membrane gives way to
        // a bulging sample at any strain rate. The correction needs no outward cap: with
        // k_n = 1.5 F_n/δ it moves a contact point by at most relaxation/1.5 of its overlap
        // per step (docs/triaxial-cell.md).
        const Real speed = m_stiffness[v] > 0
                               ? std::max(m_followSpeed[v] + m_settings.relaxation * excess /
                                                                 (m_stiffness[v] * dt),
                                          -m_settings.membraneContactSpeed)
                               : -m_settings.membraneWrapSpeed;
        velocities[v] = speed * n;
    }
    // Each end ring follows its neighbour ring radially, so the end rows stay upright: ring
    // 0 is [0, first), ring `rows` is [end, end + first); a part holding an end ring holds
    // its neighbour too.
    if (lo == 0)
        for (std::size_t k = 0; k < first; ++k) {
            velocities[k] = velocities[first + k];
            velocities[k].z() = 0;
        }
    if (hi == velocities.size())
        for (std::size_t k = 0; k < first; ++k) {
            velocities[end + k] = velocities[end - first + k];
            velocities[end + k].z() = 0;
        }
    for (std::size_t v = lo; v < hi; ++v)
        velocities[v] += ringAxialVelocity(m_cell, v, drive.topSpeed);
}

void MembraneServo::drive(Simulation& sim, Real pressure, Real topSpeed) {
    // The servo's loops write every vertex's velocity into the mesh wall (drivePasses).
    const DriveRequest request{pressure, topSpeed, sim.meshVertexVelocitiesToSet(m_cell.membrane)};
    updateGeometry(sim, &request);
    sim.setPlaneVelocity(m_cell.top, Vec3(0, 0, topSpeed));
}

MembraneStress MembraneServo::stress(const Simulation& sim) {
    updateGeometry(sim);
    const auto forces = sim.meshVertexForces(m_cell.membrane);
    MembraneStress s;
    Real force = 0, area = 0, sum = 0, sum2 = 0;
    s.least = std::numeric_limits<Real>::infinity();
    s.largest = -s.least;
    // The vertices the servo balances, over the normal and area it balances, so that a
    // converged servo reads p; the end rings follow their neighbours (velocities).
    const auto [first, end] = servoedVertices();
    for (std::size_t v = first; v < end; ++v) {
        const Real a = m_areaVectors[v].norm();
        const Real f = forces[v].dot(m_normals[v]);
        force += f;
        area += a;
        const Real local = f / a;
        s.least = std::min(s.least, local);
        s.largest = std::max(s.largest, local);
        sum += local;
        sum2 += local * local;
    }
    const Real n = Real(end - first);
    s.mean = force / area;
    s.deviation = std::sqrt(std::max(Real(0), sum2 / n - (sum / n) * (sum / n)));
    return s;
}

Real topPlatenServoSpeed(const Simulation& sim, const TriaxialCell& cell, Real stress,
                         const ServoSettings& settings) {
    const ContactSet& walls = sim.wallContacts();
    Real stiffness = 0;
    for (std::size_t k = 0; k < walls.size(); ++k)
        if (walls.second[k] == cell.top) stiffness += normalStiffness(walls.output[k]);
    const Real cap = settings.platenMaxSpeed;
    if (stiffness == 0) return -cap;
    const Real excess = (platenStresses(sim, cell).second - stress) * platenArea(cell);
    // Too much force: move up (+z); too little: down.
    return clamp(settings.relaxation * excess / (stiffness * sim.currentTimeStep()), cap);
}

} // namespace abrade
