/// Mesh walls in the step (docs/engine.md, "Mesh walls"): candidate (sphere, triangle)
/// pairs at contact-list builds, the sphere–mesh narrow phase and the Hertz–Mindlin law at
/// every step, the loads on spheres and mesh vertices, and the vertex motion.

#include "abrade/contact/ClosestPointOnTriangle.hpp"
#include "abrade/contact/TriangleGrid.hpp"
#include "abrade/core/ParallelFor.hpp"
#include "abrade/sim/Simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace abrade {

namespace {

// Relative roundoff allowed for in a candidate's clearance, times the coordinates' magnitude:
// the distances and displacements it is compared with carry about 1e-16 of it.
constexpr Real kClearanceRoundoff = 1e-10;

// Relative allowance for roundoff in the slab and side-plane filters of the mesh candidates:
// their dot products carry about 1e-16 of their offsets, and a filter may let through more,
// never less.
constexpr Real kFilterRoundoff = 1e-9;

// The lanes of the widest vectors the mesh candidates' filters may run in (8 doubles in
// AVX-512), to which their arrays are padded.
constexpr std::size_t kFilterLanes = 8;

// How many groups ahead the contact loop asks the cache for what a group reads
// (prefetchGroup): about the groups it works through while a load from memory arrives.
constexpr std::int32_t kPrefetchGroupsAhead = 6;

} // namespace

MeshId Simulation::addMesh(TriangleMesh mesh, MaterialId material) {
    if (material < 0 || std::size_t(material) >= m_materials.size())
        throw std::invalid_argument("unknown material id");
    if (mesh.triangles.empty()) throw std::invalid_argument("a mesh wall needs triangles");
    for (const Vec3& x : mesh.vertices)
        if (!x.allFinite()) throw std::invalid_argument("mesh vertices must be finite");
    MeshWall wall;
    wall.topology = MeshTopology(mesh); // validates the triangles (InputError)
    wall.material = material;
    const std::size_t n = mesh.vertices.size();
    wall.vertexVelocities.assign(n, Vec3::Zero());
    wall.vertexForces.assign(n, Vec3::Zero());
    wall.verticesAtBuild = mesh.vertices;
    wall.squaredTravelSinceBuild.assign(n, 0);
    wall.mesh = std::move(mesh);
    m_meshes.push_back(std::move(wall));
    m_prepared = false;
    return MeshId(m_meshes.size() - 1);
}

void Simulation::setMeshVertexVelocities(MeshId mesh, std::span<const Vec3> velocities) {
    MeshWall& wall = m_meshes.at(std::size_t(mesh));
    if (velocities.size() != wall.vertexVelocities.size())
        throw std::invalid_argument("setMeshVertexVelocities: one velocity per vertex expected");
    std::copy(velocities.begin(), velocities.end(), wall.vertexVelocities.begin());
}

std::span<Vec3> Simulation::meshVertexVelocitiesToSet(MeshId mesh) {
    return m_meshes.at(std::size_t(mesh)).vertexVelocities;
}

std::span<const Vec3> Simulation::meshVertices(MeshId mesh) const {
    return m_meshes.at(std::size_t(mesh)).mesh.vertices;
}

std::span<const Vec3> Simulation::meshVertexForces(MeshId mesh) const {
    return m_meshes.at(std::size_t(mesh)).vertexForces;
}

void Simulation::appendMeshCandidates(std::size_t mesh, const TriangleGrid& grid, std::int64_t body,
                                      Real margin, MeshScratch& scratch,
                                      std::vector<MeshCandidate>& out) const {
    // Every sphere whose surface comes within the margin of a triangle: first the triangles
    // near the body's bounding sphere; then the members within reach of the slab that holds
    // them; for each of those, the triangles near it by bounding sphere, by distance to their
    // plane and to their side planes; then the exact distance.
    const TriangleMesh& wall = m_meshes[mesh].mesh;
    std::vector<std::int32_t>& triangles = scratch.triangles;
    triangles.clear();
    grid.query(m_bodies.position[body], m_bodies.boundingRadius[body] + margin, triangles);
    if (triangles.empty()) return;
    // The filters are most of the cost (a clump near the membrane has 200 members and about
    // 40 triangles near it): they run over plain arrays, vectorised, and only the triangles
    // that pass them all get the exact distance.
    const std::size_t nt = triangles.size();
    // Padded to whole vectors with triangles infinitely far (lanes that pass no test): with
    // 40 triangles the scalar tail of the loop took most of the filters' time (perf).
    const std::size_t lanes = (nt + kFilterLanes - 1) / kFilterLanes * kFilterLanes;
    scratch.resize(lanes);
    for (std::size_t k = nt; k < lanes; ++k) {
        scratch.cx[k] = scratch.cy[k] = scratch.cz[k] = std::numeric_limits<Real>::max();
        scratch.radius[k] = scratch.nx[k] = scratch.ny[k] = scratch.nz[k] = 0;
        for (std::size_t e = 0; e < 3; ++e)
            scratch.sx[e][k] = scratch.sy[e][k] = scratch.sz[e][k] = scratch.sh[e][k] = 0;
    }
    for (std::size_t k = 0; k < nt; ++k) {
        const std::int32_t t = triangles[k];
        const Vec3& c = grid.boundCentre(t);
        const Vec3& n = grid.planeNormal(t);
        const TriangleGrid::SidePlanes& sides = grid.sidePlanes(t);
        scratch.cx[k] = c.x();
        scratch.cy[k] = c.y();
        scratch.cz[k] = c.z();
        scratch.radius[k] = grid.boundRadius(t);
        scratch.nx[k] = n.x();
        scratch.ny[k] = n.y();
        scratch.nz[k] = n.z();
        for (std::size_t e = 0; e < 3; ++e) {
            scratch.sx[e][k] = sides.normal[e].x();
            scratch.sy[e][k] = sides.normal[e].y();
            scratch.sz[e][k] = sides.normal[e].z();
            scratch.sh[e][k] = sides.distance[e];
        }
    }
    // A slab across the triangles near the body: along their mean normal N, every point of
    // them lies in [low, high] (offsets from the body's centre), so a member can come within
    // reach of one only if its own offset along N is within reach of that range. For a
    // body at a smooth wall this leaves the members on the wall's side, and spares the
    // others the loop over the triangles. Valid for any unit N; with no mean normal (a
    // thin closed shape), a slab that keeps every member.
    const Vec3& centre = m_bodies.position[body];
    Vec3 slabNormal = Vec3::Zero();
    for (std::size_t k = 0; k < nt; ++k)
        slabNormal += grid.planeNormal(triangles[k]);
    const Real slabNorm = slabNormal.norm();
    constexpr Real kInfinity = std::numeric_limits<Real>::infinity();
    Real low = -kInfinity, high = kInfinity;
    if (slabNorm > 0.5) {
        slabNormal /= slabNorm;
        low = kInfinity, high = -kInfinity;
        for (std::size_t k = 0; k < nt; ++k)
            for (const std::int32_t v : wall.triangles[std::size_t(triangles[k])]) {
                const Real offset = slabNormal.dot(wall.vertices[std::size_t(v)] - centre);
                low = std::min(low, offset);
                high = std::max(high, offset);
            }
    }
    const Real *cx = scratch.cx.data(), *cy = scratch.cy.data(), *cz = scratch.cz.data();
    const Real *rt = scratch.radius.data(), *nx = scratch.nx.data(), *ny = scratch.ny.data(),
               *nz = scratch.nz.data();
    const Real *sx0 = scratch.sx[0].data(), *sy0 = scratch.sy[0].data(),
               *sz0 = scratch.sz[0].data(), *sh0 = scratch.sh[0].data();
    const Real *sx1 = scratch.sx[1].data(), *sy1 = scratch.sy[1].data(),
               *sz1 = scratch.sz[1].data(), *sh1 = scratch.sh[1].data();
    const Real *sx2 = scratch.sx[2].data(), *sy2 = scratch.sy[2].data(),
               *sz2 = scratch.sz[2].data(), *sh2 = scratch.sh[2].data();
    std::int64_t* near = scratch.near.data();
    // The margin beyond the skin is the travel that is not reset by this search (the body's
    // since its own search, or the walls' since theirs), so it comes off the clearance.
    const Real notReset = margin - m_settings.skin;
    const SphereId first = m_bodies.firstSphere[body];
    for (SphereId s = first; s < first + m_bodies.sphereCount[body]; ++s) {
        const SphereGeometry& g = m_spheres.geometry[std::size_t(s)];
        if (g.radius == 0) continue; // merged into its parent by wear
        const Real reach = g.radius + margin;
        const Real across = slabNormal.dot(g.position - centre);
        const Real slabReach = reach + kFilterRoundoff * (std::abs(low) + std::abs(high) + reach);
        if (!(across > low - slabReach && across < high + slabReach)) continue;
        const Real px = g.position.x(), py = g.position.y(), pz = g.position.z();
        // Every test in full for every triangle (& rather than &&), so that the loop has no
        // branch and vectorises: with && GCC made it a scalar loop with a jump per triangle,
        // 60% of the search's time (perf, session 24). The side planes reject the members
        // beside a triangle, near its plane and its bounding sphere: without them 24 of 25
        // exact distances found nothing (the 0.3% shear test, session 30).
        // One vector's lanes at a time, a loop of a fixed count, with a count per lane kept
        // across the vectors: in the loop over all the lanes at once perf found a tenth of
        // the search's samples in the horizontal sum of its count and as many in scalar code
        // about the loop; reduced at every vector, the sum went through the stack.
        std::array<std::int64_t, kFilterLanes> closeByLane{};
        for (std::size_t block = 0; block < lanes; block += kFilterLanes) {
#pragma omp simd
            for (std::size_t k = block; k < block + kFilterLanes; ++k) {
                const Real dx = px - cx[k], dy = py - cy[k], dz = pz - cz[k];
                const Real bound = reach + rt[k];
                // The side planes' reach, with an allowance for the roundoff of their dot
                // products (offsets of at most `bound`): they only filter.
                const Real side = reach + kFilterRoundoff * bound;
                const bool close = (dx * dx + dy * dy + dz * dz < bound * bound) &
                                   (std::abs(nx[k] * dx + ny[k] * dy + nz[k] * dz) < reach) &
                                   (sx0[k] * dx + sy0[k] * dy + sz0[k] * dz < sh0[k] + side) &
                                   (sx1[k] * dx + sy1[k] * dy + sz1[k] * dz < sh1[k] + side) &
                                   (sx2[k] * dx + sy2[k] * dy + sz2[k] * dz < sh2[k] + side);
                near[k] = close;
                closeByLane[k - block] += close;
            }
        }
        if (std::all_of(closeByLane.begin(), closeByLane.end(),
                        [](std::int64_t count) { return count == 0; }))
            continue;
        for (std::size_t k = 0; k < nt; ++k) {
            if (!near[k]) continue;
            const std::int32_t t = triangles[k];
            const auto& tri = wall.triangles[std::size_t(t)];
            const TriangleClosestPoint closest = closestPointOnTriangle(
                g.position, wall.vertices[std::size_t(tri[0])], wall.vertices[std::size_t(tri[1])],
                wall.vertices[std::size_t(tri[2])]);
            const Real dist2 = (g.position - closest.point).squaredNorm();
            if (!(dist2 < reach * reach)) continue;
            const Real roundoff = kClearanceRoundoff * (g.position.cwiseAbs().sum() + g.radius);
            out.push_back({pairKey(s, std::int32_t(mesh)), t,
                           std::sqrt(dist2) - g.radius - notReset - roundoff});
        }
    }
}

void Simulation::buildMeshContacts(std::span<const Real> moved) {
    const Real skin = m_settings.skin;
    const int threads = m_settings.threads;
    std::vector<std::vector<MeshCandidate>> found(static_cast<std::size_t>(threads));
    std::vector<MeshScratch> scratch(static_cast<std::size_t>(threads));
    TriangleGrid grid;
    const std::int64_t nBodies = std::int64_t(m_bodies.size());
    for (std::size_t m = 0; m < m_meshes.size(); ++m) {
        grid.build(m_meshes[m].mesh);
        // Dynamic: only the bodies near the mesh have work (at a static half each, one thread
        // waited for the other a fifth of the time; perf, session 24), and the candidates are
        // sorted below, so who found them does not matter.
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads) if (threads > 1)
        for (std::int64_t i = 0; i < nBodies; ++i) {
            const std::size_t thread = std::size_t(omp_get_thread_num());
            const Real margin = skin + (moved.empty() ? 0 : moved[std::size_t(i)]);
            appendMeshCandidates(m, grid, i, margin, scratch[thread], found[thread]);
        }
    }
    std::vector<MeshCandidate> candidates;
    std::size_t total = 0;
    for (const auto& f : found)
        total += f.size();
    candidates.reserve(total);
    for (const auto& f : found)
        candidates.insert(candidates.end(), f.begin(), f.end());
    // Sorted, so the groups and their lists never depend on how the threads found them.
    std::sort(candidates.begin(), candidates.end());
    m_meshContacts.rebuild(candidates, m_spheres.body);
    for (MeshWall& wall : m_meshes) {
        wall.verticesAtBuild = wall.mesh.vertices;
        wall.displacementSinceBuild = 0;
        std::fill(wall.squaredTravelSinceBuild.begin(), wall.squaredTravelSinceBuild.end(), 0);
    }
}

void Simulation::beginMeshContacts() {
    m_meshContacts.beginStep();
    m_meshChunkForces.assign(std::size_t(m_meshContacts.chunkCount()) * m_meshes.size(),
                             Vec3::Zero());
}

void Simulation::prefetchGroup(std::int32_t group) const {
    const SphereId s = m_meshContacts.sphere(group);
    const char* motion = reinterpret_cast<const char*>(&m_spheres.motion[std::size_t(s)]);
    __builtin_prefetch(&m_spheres.geometry[std::size_t(s)]);
    __builtin_prefetch(motion);
    __builtin_prefetch(motion + sizeof(SphereMotion) - 1);
    const MeshWall& wall = m_meshes[std::size_t(m_meshContacts.mesh(group))];
    const std::int32_t t = m_meshContacts.candidates(group).front();
    for (const std::int32_t v : wall.mesh.triangles[std::size_t(t)]) {
        __builtin_prefetch(&wall.vertexVelocities[std::size_t(v)]);
        __builtin_prefetch(&wall.mesh.vertices[std::size_t(v)]);
    }
}

void Simulation::computeMeshChunk(std::int32_t chunk) {
    using Accumulator = MeshContactList::Accumulator;
    const Real dt = m_dt;
    const std::size_t nMeshes = m_meshes.size();
    std::vector<MeshContact>& geometry = m_meshContacts.geometryScratch(chunk);
    std::vector<std::int32_t>& source = m_meshContacts.sourceScratch(chunk);
    Vec3* meshForces = m_meshChunkForces.data() + std::size_t(chunk) * nMeshes;
    std::int32_t lowestVertex = std::numeric_limits<std::int32_t>::max(), highestVertex = -1;
    BodyId body = -1;
    Real bodyTravel = 0; // of `body` since its last search; groups are sorted by sphere
    const std::int32_t end = m_meshContacts.chunkEnd(chunk);
    const std::int32_t groups = m_meshContacts.groupCount();
    for (std::int32_t group = m_meshContacts.chunkBegin(chunk); group < end; ++group) {
        const SphereId s = m_meshContacts.sphere(group);
        if (group + kPrefetchGroupsAhead < groups) prefetchGroup(group + kPrefetchGroupsAhead);
        const MeshWall& wall = m_meshes[std::size_t(m_meshContacts.mesh(group))];
        if (m_meshContacts.body(group) != body) {
            body = m_meshContacts.body(group);
            bodyTravel = std::sqrt(m_squaredTravel[std::size_t(body)]);
        }
        // Out of reach of every candidate since the search: no contact, and the narrow
        // phase would find none (docs/engine.md, "Mesh walls"). A point of a triangle
        // has moved at most as far as the farthest of its corners.
        const std::span<const std::int32_t> candidates = m_meshContacts.candidates(group);
        Real meshTravel2 = 0;
        for (const std::int32_t t : candidates)
            for (const std::int32_t v : wall.mesh.triangles[std::size_t(t)])
                meshTravel2 = std::max(meshTravel2, wall.squaredTravelSinceBuild[std::size_t(v)]);
        if (m_meshContacts.clearance(group) > bodyTravel + std::sqrt(meshTravel2)) {
            m_meshContacts.closeGroup(group, Accumulator{});
            continue;
        }
        const SphereGeometry& g = m_spheres.geometry[std::size_t(s)];
        const SphereMotion& motion = m_spheres.motion[std::size_t(s)];
        // A material looked up by sphere would miss the cache like the body did.
        const PairParams& pair = pairParams(
            wall.material, m_uniformSphereMaterial >= 0 ? m_uniformSphereMaterial
                                                        : m_spheres.material[std::size_t(s)]);
        geometry.clear();
        sphereMeshContacts(wall.mesh, wall.topology, g.position, g.radius, candidates, geometry);
        const std::span<const MeshWallContact> previous = m_meshContacts.previousContacts(group);
        matchContactHistory(previous, geometry, source);
        Accumulator load;
        for (std::size_t j = 0; j < geometry.size(); ++j) {
            const MeshContact& contact = geometry[j];
            const Vec3& n = contact.normal;
            const Real overlap = contact.overlap;
            // The wall's material point moves with the barycentric interpolation of its
            // triangle's vertex velocities.
            const auto& tri = wall.mesh.triangles[std::size_t(contact.triangle)];
            lowestVertex = std::min({lowestVertex, tri[0], tri[1], tri[2]});
            highestVertex = std::max({highestVertex, tri[0], tri[1], tri[2]});
            const Vec3 wallVelocity =
                contact.barycentric[0] * wall.vertexVelocities[std::size_t(tri[0])] +
                contact.barycentric[1] * wall.vertexVelocities[std::size_t(tri[1])] +
                contact.barycentric[2] * wall.vertexVelocities[std::size_t(tri[2])];
            // As for a plane (ContactStage.cpp): A is the wall, B the sphere.
            ShearHistory history =
                source[j] >= 0 ? previous[std::size_t(source[j])].history : ShearHistory{};
            const SphereWallResponse r =
                sphereWallStep(n, overlap, g.radius, motion.velocity, motion.angularVelocity,
                               wallVelocity, dt, pair, history);
            m_meshContacts.appendContact(
                group, MeshWallContact{n, contact.barycentric, r.force, history,
                                       ContactOutput{r.normalForce, r.sliding, overlap},
                                       contact.triangle});
            load.force += r.force;
            load.torque += r.torque;
        }
        m_meshContacts.closeGroup(group, load);
        meshForces[std::size_t(m_meshContacts.mesh(group))] -= load.force;
    }
    m_meshContacts.setChunkVertices(chunk, lowestVertex, highestVertex);
}

void Simulation::sumMeshForces() {
    // The totals from the chunks' sums, in chunk order.
    const std::size_t nMeshes = m_meshes.size();
    for (MeshWall& wall : m_meshes)
        wall.force.setZero();
    for (std::size_t k = 0; k < m_meshChunkForces.size(); ++k)
        m_meshes[k % nMeshes].force += m_meshChunkForces[k];
}

void Simulation::sumMeshVertexForces(std::int64_t part, std::int64_t parts) {
    // Each part sums one range of every mesh's vertices, from the chunks whose contacts reach
    // into it, so that every vertex gets its contacts' shares in group order for any number of
    // parts. Groups follow the bodies and the membrane's vertices its rows, both bottom to top,
    // so a thread mostly reads the contacts it wrote itself.
    const auto rangeOf = [&](const MeshWall& wall) {
        return partRange(std::int64_t(wall.vertexForces.size()), part, parts);
    };
    std::int32_t low = std::numeric_limits<std::int32_t>::max(), high = 0;
    for (MeshWall& wall : m_meshes) {
        const auto [lo, hi] = rangeOf(wall);
        std::fill(wall.vertexForces.begin() + lo, wall.vertexForces.begin() + hi, Vec3::Zero());
        low = std::min(low, lo);
        high = std::max(high, hi);
    }
    const std::int32_t chunks = m_meshContacts.chunkCount();
    for (std::int32_t c = 0; c < chunks; ++c) {
        const auto [lowest, highest] = m_meshContacts.chunkVertices(c);
        if (highest < low || lowest >= high) continue;
        const std::int32_t end = m_meshContacts.chunkEnd(c);
        for (std::int32_t group = m_meshContacts.chunkBegin(c); group < end; ++group) {
            MeshWall& wall = m_meshes[std::size_t(m_meshContacts.mesh(group))];
            const auto [lo, hi] = rangeOf(wall);
            for (const MeshWallContact& contact : m_meshContacts.contacts(group)) {
                const auto& tri = wall.mesh.triangles[std::size_t(contact.triangle)];
                for (int k = 0; k < 3; ++k)
                    if (tri[k] >= lo && tri[k] < hi)
                        wall.vertexForces[std::size_t(tri[k])] -=
                            contact.barycentric[k] * contact.force;
            }
        }
    }
}

Real Simulation::moveMeshVertex(MeshWall& wall, std::size_t v) {
    std::vector<Vec3>& x = wall.mesh.vertices;
    x[v] += wall.vertexVelocities[v] * m_dt;
    return wall.squaredTravelSinceBuild[v] = (x[v] - wall.verticesAtBuild[v]).squaredNorm();
}

Real Simulation::maxMeshDisplacementSinceBuild() const {
    // Every point of a triangle is a barycentric combination of its corners, so it has moved
    // by at most the largest corner displacement: a sphere and a mesh close their gap by at
    // most (sphere displacement) + this.
    Real largest = 0;
    for (const MeshWall& wall : m_meshes)
        largest = std::max(largest, wall.displacementSinceBuild);
    return largest;
}

void Simulation::addMeshContactStiffness(std::vector<Real>& stiffness,
                                         std::vector<Real>& rotational) const {
    // As for a plane contact in criticalTimeStep(), on the sphere's body only (the mesh
    // has no mass).
    for (std::int32_t group = 0; group < m_meshContacts.groupCount(); ++group) {
        const SphereId s = m_meshContacts.sphere(group);
        const MeshWall& wall = m_meshes[std::size_t(m_meshContacts.mesh(group))];
        const SphereGeometry& g = m_spheres.geometry[std::size_t(s)];
        const PairParams& pair = pairParams(wall.material, m_spheres.material[std::size_t(s)]);
        for (const MeshWallContact& c : m_meshContacts.contacts(group)) {
            const Real overlap = c.output.overlap;
            addContactStiffness(stiffness, rotational, s, std::sqrt(g.radius * overlap), pair,
                                g.position - c.normal * (g.radius - 0.5 * overlap), c.normal);
        }
    }
}

} // namespace abrade
