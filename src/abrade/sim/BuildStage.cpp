/// Contact-list build: Verlet-skin test, body-level grid, member-level filtering, history
/// carried by sorted keys, and the per-sphere CSR index used by the force reduction.

#include "abrade/core/ParallelFor.hpp"
#include "abrade/sim/Simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace abrade {

namespace {

// Bodies per turn of the build's parallel pair search: 19 turns for the paper's 600 clumps,
// 250 for B1d's 8000 spheres; few enough that taking one costs nothing beside its work.
constexpr std::int32_t kBodiesPerBuildChunk = 32;

// Where a body's members all lie: within its bounding sphere, and within the box of half
// extents `half` about its centroid in its own frame, which `toFrame` turns world offsets into.
struct MemberBounds {
    Vec3 centre;
    Real radius;
    Mat3 toFrame;
    Vec3 half;
};

// Roundoff allowed for in a member's offset turned into another body's frame, m: its
// coordinates (≲ 1 m) carry about 1e-16 of themselves.
constexpr Real kBoxRoundoff = 1e-12;

// Member spheres [first, first + count) that can come within `margin` of a member of the body
// that `other` bounds: within radius + margin of its bounding sphere and of its box. The box is
// the tighter bound for an elongated stone, whose bounding sphere holds much empty space.
void membersNear(const SphereStore& spheres, SphereId first, std::int32_t count,
                 const MemberBounds& other, Real margin, std::vector<std::int64_t>& flags,
                 std::vector<SphereId>& out) {
    out.clear();
    flags.resize(std::size_t(count));
    std::int64_t* near = flags.data();
    const SphereGeometry* g = spheres.geometry.data() + first;
    const Real reach = other.radius + margin;
    const Real cx = other.centre.x(), cy = other.centre.y(), cz = other.centre.z();
    const Mat3& m = other.toFrame;
    const Real hx = other.half.x() + margin + kBoxRoundoff,
               hy = other.half.y() + margin + kBoxRoundoff,
               hz = other.half.z() + margin + kBoxRoundoff;
    // Every test in full for every member (& rather than &&), over the members' geometry in
    // place, so that the loop has no branch and vectorises; then the members that passed.
#pragma omp simd
    for (std::int32_t k = 0; k < count; ++k) {
        const Real radius = g[k].radius;
        const Real dx = g[k].position.x() - cx, dy = g[k].position.y() - cy,
                   dz = g[k].position.z() - cz;
        const Real r = radius + reach;
        const Real fx = std::abs(m(0, 0) * dx + m(0, 1) * dy + m(0, 2) * dz);
        const Real fy = std::abs(m(1, 0) * dx + m(1, 1) * dy + m(1, 2) * dz);
        const Real fz = std::abs(m(2, 0) * dx + m(2, 1) * dy + m(2, 2) * dz);
        // A member of radius 0 (merged into its parent by wear) takes part in no contact.
        near[k] = (radius > 0) & (dx * dx + dy * dy + dz * dz < r * r) & (fx < hx + radius) &
                  (fy < hy + radius) & (fz < hz + radius);
    }
    for (std::int32_t k = 0; k < count; ++k)
        if (near[k]) out.push_back(first + k);
}

// Keeps the members of `kept` that can come within `margin` of a member of `others`: those
// within their radius + margin of the world box that holds the spheres of `others`. Applied
// both ways after membersNear, it leaves mostly the members where the two stones meet.
void keepNearMembersOf(const SphereStore& spheres, const std::vector<SphereId>& others, Real margin,
                       std::vector<SphereId>& kept) {
    Vec3 low = Vec3::Constant(std::numeric_limits<Real>::infinity()), high = -low;
    for (const SphereId s : others) {
        const SphereGeometry& g = spheres.geometry[s];
        low = low.cwiseMin((g.position.array() - g.radius).matrix());
        high = high.cwiseMax((g.position.array() + g.radius).matrix());
    }
    std::erase_if(kept, [&](SphereId s) {
        const SphereGeometry& g = spheres.geometry[s];
        const Real grow = g.radius + margin + kBoxRoundoff;
        return !((g.position.array() > low.array() - grow).all() &&
                 (g.position.array() < high.array() + grow).all());
    });
}

} // namespace

Real Simulation::squaredDisplacementSinceBuild(std::int64_t i) const {
    const BodyStore& b = m_bodies;
    // A member at distance ρ from the centroid moves by at most |ΔX| + 2ρ sin(θ/2), and
    // sin(θ/2) is the norm of the vector part of the relative rotation: no trigonometry.
    // The square is returned, so a lone sphere needs no square root.
    // A member reshaped by wear adds its own move (BodyStore::reshapeSinceBuild).
    const Vec3 moved = b.position[i] - b.positionAtBuild[i];
    if (b.isLoneSphere[i] && b.reshapeSinceBuild[i] == 0) return moved.squaredNorm();
    const Real d = moved.norm() + b.reshapeSinceBuild[i] +
                   2 * b.memberReach[i] *
                       (b.orientationAtBuild[i].conjugate() * b.orientation[i]).vec().norm();
    return d * d;
}

Real Simulation::recordSquaredTravel(std::int64_t i) {
    return m_squaredTravel[std::size_t(i)] = squaredDisplacementSinceBuild(i);
}

std::pair<Real, Real> Simulation::measureTravelSinceSearch() {
    m_squaredTravel.resize(m_bodies.size());
    const LargestTwo largest2 =
        parallelLargestTwo(m_settings.threads, std::int64_t(m_bodies.size()),
                           [&](std::int64_t i) { return recordSquaredTravel(i); });
    return {std::sqrt(largest2.first), std::sqrt(largest2.second)};
}

Real Simulation::wallTravelSinceBuild() const {
    Real walls = 0;
    for (const PlaneWall& p : m_planes)
        walls = std::max(walls, p.travelSinceBuild);
    return std::max(walls, maxMeshDisplacementSinceBuild());
}

void Simulation::rebuildContactsIfNeeded() {
    const auto [largest, second] = measureTravelSinceSearch();
    rebuildIfSkinUsed(largest, second);
}

void Simulation::rebuildIfSkinUsed(Real largest, Real second) {
    const Real walls = wallTravelSinceBuild();
    // Two spheres of different bodies close their gap by at most the sum of the two largest
    // body displacements (not twice the largest: a loose stone rattling at the platens'
    // corner would otherwise force a build twice as often); a sphere and a wall by the
    // largest + travel. (NaN positions compare false here; the fault check reports them.)
    if (!(largest + second > m_settings.skin || largest + walls > m_settings.skin)) return;
    // A few bodies far ahead of the rest (a stone shot out of the packing) get new lists
    // of their own, and the walls new lists if they moved; the others keep theirs
    // (sim/PartialRebuild.cpp).
    if (!rebuildPartly(walls)) buildContacts();
}

void Simulation::appendMemberPairs(std::int32_t i, std::int32_t j, Real margin,
                                   MemberScratch& scratch, std::vector<std::uint64_t>& out) const {
    if (m_bodies.isLoneSphere[i] && m_bodies.isLoneSphere[j]) {
        out.push_back(pairKey(m_bodies.firstSphere[i], m_bodies.firstSphere[j]));
        return;
    }
    std::vector<SphereId>& nearA = scratch.nearA;
    std::vector<SphereId>& nearB = scratch.nearB;
    auto boundsOf = [&](std::int32_t b) {
        return MemberBounds{m_bodies.position[b], m_bodies.boundingRadius[b],
                            m_bodies.orientation[b].toRotationMatrix().transpose(),
                            m_memberBoxes[std::size_t(b)]};
    };
    membersNear(m_spheres, m_bodies.firstSphere[i], m_bodies.sphereCount[i], boundsOf(j), margin,
                scratch.flags, nearA);
    membersNear(m_spheres, m_bodies.firstSphere[j], m_bodies.sphereCount[j], boundsOf(i), margin,
                scratch.flags, nearB);
    keepNearMembersOf(m_spheres, nearA, margin, nearB);
    keepNearMembersOf(m_spheres, nearB, margin, nearA);
    // Every member of one near every member of the other: most of a build's time. The test
    // runs over plain arrays of the second body's members, vectorised, and only the pairs
    // that pass it are appended.
    const std::size_t nb = nearB.size();
    scratch.bx.resize(nb);
    scratch.by.resize(nb);
    scratch.bz.resize(nb);
    scratch.br.resize(nb);
    scratch.touches.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) {
        const SphereGeometry& gb = m_spheres.geometry[nearB[k]];
        scratch.bx[k] = gb.position.x();
        scratch.by[k] = gb.position.y();
        scratch.bz[k] = gb.position.z();
        scratch.br[k] = gb.radius + margin;
    }
    const Real *bx = scratch.bx.data(), *by = scratch.by.data(), *bz = scratch.bz.data(),
               *br = scratch.br.data();
    std::uint8_t* touches = scratch.touches.data();
    for (SphereId a : nearA) {
        const SphereGeometry& ga = m_spheres.geometry[a];
        const Real ax = ga.position.x(), ay = ga.position.y(), az = ga.position.z();
        bool any = false;
#pragma omp simd reduction(|| : any)
        for (std::size_t k = 0; k < nb; ++k) {
            const Real dx = ax - bx[k], dy = ay - by[k], dz = az - bz[k];
            const Real reach = ga.radius + br[k];
            const bool close = dx * dx + dy * dy + dz * dz < reach * reach;
            touches[k] = close;
            any = any || close;
        }
        if (!any) continue;
        for (std::size_t k = 0; k < nb; ++k)
            if (touches[k]) out.push_back(pairKey(a, nearB[k])); // a < b: bodies i < j in order
    }
}

void Simulation::appendPlaneCandidates(std::size_t i, Real margin,
                                       std::vector<std::uint64_t>& out) const {
    for (std::size_t p = 0; p < m_planes.size(); ++p) {
        const PlaneWall& w = m_planes[p];
        const Real gap = w.normal.dot(m_bodies.position[i] - w.point);
        if (gap >= m_bodies.boundingRadius[i] + margin) continue;
        const SphereId first = m_bodies.firstSphere[i];
        for (SphereId s = first; s < first + m_bodies.sphereCount[i]; ++s) {
            const SphereGeometry& g = m_spheres.geometry[s];
            if (g.radius > 0 && w.normal.dot(g.position - w.point) < g.radius + margin)
                out.push_back(pairKey(s, std::int32_t(p)));
        }
    }
}

void Simulation::rebuildWallContacts(std::span<const Real> moved) {
    auto margin = [&](std::size_t i) { return m_settings.skin + (moved.empty() ? 0 : moved[i]); };
    std::vector<std::uint64_t> wallKeys;
    for (std::size_t i = 0; i < m_bodies.size(); ++i)
        appendPlaneCandidates(i, margin(i), wallKeys);
    std::sort(wallKeys.begin(), wallKeys.end());
    m_wallContacts.rebuild(std::move(wallKeys));
    for (PlaneWall& p : m_planes)
        p.travelSinceBuild = 0;
    buildMeshContacts(moved);
}

void Simulation::keepFrictionalWork(std::uint64_t key, const ShearHistory& history) {
    // The frictional work a dropped pair has not yet given to the wear model is kept.
    if (history.frictionalWork == 0) return;
    m_droppedWork[std::size_t(keyFirst(key))] += 0.5 * history.frictionalWork;
    m_droppedWork[std::size_t(keySecond(key))] += 0.5 * history.frictionalWork;
}

void Simulation::measureMemberBoxes() {
    m_memberBoxes.resize(m_bodies.size());
    parallelFor(m_settings.threads, std::int64_t(m_bodies.size()), [&](std::int64_t b) {
        const SphereId first = m_bodies.firstSphere[b];
        Vec3 box = Vec3::Zero();
        for (SphereId s = first; s < first + m_bodies.sphereCount[b]; ++s) {
            const Real r = m_spheres.geometry[std::size_t(s)].radius;
            if (r == 0) continue; // merged by wear
            box = box.cwiseMax(
                (m_spheres.localPosition[std::size_t(s)].cwiseAbs().array() + r).matrix());
        }
        m_memberBoxes[std::size_t(b)] = box;
    });
}

void Simulation::buildContacts() {
    placeAllMembers();
    measureMemberBoxes();
    const Real skin = m_settings.skin;
    const std::size_t nBodies = m_bodies.size();
    m_boundCentres = m_bodies.position;
    m_boundRadii = m_bodies.boundingRadius;
    m_grid.build(m_boundCentres, m_boundRadii, skin);

    // Sphere pairs, found in parallel, then sorted: the order never depends on threads.
    const int threads = m_settings.threads;
    std::vector<std::vector<std::uint64_t>> found(threads);
#pragma omp parallel num_threads(threads)
    {
        std::vector<std::uint64_t>& mine = found[omp_get_thread_num()];
        MemberScratch scratch;
        const std::int32_t nb = std::int32_t(nBodies);
        // One turn of kBodiesPerBuildChunk bodies at a time (the schedule's chunk counts loop
        // turns, not bodies): body i owns its pairs with every j > i, so the work falls with i,
        // and the turns must be small for the threads to share it evenly.
#pragma omp for schedule(dynamic, 1)
        for (std::int32_t chunk = 0; chunk < nb; chunk += kBodiesPerBuildChunk) {
            m_grid.forEachPair(chunk, std::min(chunk + kBodiesPerBuildChunk, nb),
                               [&](std::int32_t i, std::int32_t j) {
                                   appendMemberPairs(i, j, skin, scratch, mine);
                               });
        }
    }
    std::vector<std::uint64_t> keys;
    std::size_t total = 0;
    for (const auto& f : found)
        total += f.size();
    keys.reserve(total);
    for (const auto& f : found)
        keys.insert(keys.end(), f.begin(), f.end());
    std::sort(keys.begin(), keys.end());
    m_droppedWork.resize(m_spheres.size(), 0);
    m_sphereContacts.rebuild(std::move(keys), [this](std::uint64_t key, const ShearHistory& h) {
        keepFrictionalWork(key, h);
    });

    rebuildWallContacts({});

    indexContacts();

    m_bodies.positionAtBuild = m_bodies.position;
    m_bodies.orientationAtBuild = m_bodies.orientation;
    std::fill(m_bodies.reshapeSinceBuild.begin(), m_bodies.reshapeSinceBuild.end(), Real(0));
    m_squaredTravel.assign(m_bodies.size(), 0);
    ++m_buildCount;
}

void Simulation::indexContacts() {
    // A function of the keys (and of which body owns each sphere) alone: restore() calls it
    // too, so a restored run reduces its forces in the same order. Idle bodies' loads are
    // zeroed; restore() finds them zero already (nothing writes them between builds).
    const std::size_t nBodies = m_bodies.size();
    m_partitions.build(m_sphereContacts.keys, m_spheres.size(), m_settings.threads);
    m_wallLoads.assign(m_wallContacts.size(), ForcePartitions::Accumulator{});
    m_wallStart.assign(m_spheres.size() + 1, 0);
    for (std::uint64_t key : m_wallContacts.keys)
        ++m_wallStart[keyFirst(key) + 1];
    for (std::size_t s = 0; s < m_spheres.size(); ++s)
        m_wallStart[s + 1] += m_wallStart[s];

    // Every sphere in some candidate contact, in id order, hence grouped by body in body order.
    std::vector<std::uint8_t> inContact(m_spheres.size(), 0);
    for (std::uint64_t key : m_sphereContacts.keys) {
        inContact[std::size_t(keyFirst(key))] = 1;
        inContact[std::size_t(keySecond(key))] = 1;
    }
    for (std::uint64_t key : m_wallContacts.keys)
        inContact[std::size_t(keyFirst(key))] = 1;
    for (std::uint64_t key : m_meshContacts.groupKeys())
        inContact[std::size_t(keyFirst(key))] = 1;
    m_activeBodies.clear();
    m_contactMembers.clear();
    m_memberStart.assign(1, 0);
    m_hasIdleMembers = false;
    for (std::size_t i = 0; i < nBodies; ++i) {
        const SphereId first = m_bodies.firstSphere[i];
        const std::int32_t count = m_bodies.sphereCount[i];
        for (SphereId s = first; s < first + count; ++s)
            if (inContact[std::size_t(s)]) m_contactMembers.push_back(s);
        const std::int32_t members = std::int32_t(m_contactMembers.size()) - m_memberStart.back();
        if (!m_bodies.isLoneSphere[i]) m_hasIdleMembers = m_hasIdleMembers || members < count;
        if (members > 0) {
            m_activeBodies.push_back(BodyId(i));
            m_memberStart.push_back(std::int32_t(m_contactMembers.size()));
        } else {
            m_bodies.contactForce[i].setZero();
            m_bodies.contactTorque[i].setZero();
        }
    }
    weightedCuts(
        std::int64_t(m_activeBodies.size()), m_settings.threads,
        [&](std::int64_t k) { return m_memberStart[std::size_t(k)] + 2 * k; }, m_activeCuts);
    m_contactMemberLocal.resize(m_contactMembers.size());
    for (std::size_t m = 0; m < m_contactMembers.size(); ++m)
        m_contactMemberLocal[m] = m_spheres.localPosition[std::size_t(m_contactMembers[m])];
}

} // namespace abrade
