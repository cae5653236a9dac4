/// Partial rebuilds of the contact lists (docs/engine.md, "Partial rebuilds"): the lists of
/// the few bodies that moved far more than the rest since their last search, or the walls'
/// lists, or both. A stone squeezed out of the packing and flying through a void, or a
/// membrane whose vertices are servo-controlled, would otherwise set off a build of every
/// list every hundred steps.

#include "abrade/contact/TriangleGrid.hpp"
#include "abrade/sim/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace abrade {

namespace {

// At most this many bodies get lists of their own at once; more take a full build. Each
// costs a search against every body (bounding spheres), then member pairs with its
// neighbours: a small part of a full build, whose fixed part (indexing) stays.
constexpr std::size_t kMaxFastBodies = 16;

// What the bodies left alone may have used of the skin: beyond it the next trigger would come
// soon, and a full build is the better buy.
constexpr Real kUsedSkinAfterPartialRebuild = 0.5;

} // namespace

bool Simulation::rebuildPartly(Real walls) {
    const Real skin = m_settings.skin;
    const std::size_t n = m_bodies.size();
    if (n <= kMaxFastBodies + 1) return false; // a full build is as cheap
    // As the Verlet test has just measured them.
    std::vector<Real> moved(n);
    for (std::size_t i = 0; i < n; ++i)
        moved[i] = std::sqrt(m_squaredTravel[i]);
    // The bodies in order of decreasing displacement (ties by id: the choice is a function of
    // the state alone), as far as the choice goes.
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(kMaxFastBodies + 2),
                      order.end(), [&](std::int32_t a, std::int32_t b) {
                          return moved[a] != moved[b] ? moved[a] > moved[b] : a < b;
                      });
    // The fewest fast bodies whose new lists leave the two largest displacements of the
    // others within the allowance; the walls' lists are kept if the largest of the others
    // plus the walls' travel is within it too (with no more fast bodies than that takes),
    // else rebuilt.
    const Real allowed = kUsedSkinAfterPartialRebuild * skin;
    auto largestLeft = [&](std::size_t fast) { return moved[order[fast]]; };
    std::size_t fast = 0;
    while (largestLeft(fast) + largestLeft(fast + 1) > allowed)
        if (++fast > kMaxFastBodies) return false;
    std::size_t fastKeepingWalls = fast;
    while (fastKeepingWalls <= kMaxFastBodies && largestLeft(fastKeepingWalls) + walls > allowed)
        ++fastKeepingWalls;
    const bool keepWalls = fastKeepingWalls <= kMaxFastBodies;
    if (keepWalls) fast = fastKeepingWalls;
    if (keepWalls && fast == 0) return false; // not a state the build test lets through

    std::vector<std::int32_t> fastBodies(order.begin(), order.begin() + std::ptrdiff_t(fast));
    std::sort(fastBodies.begin(), fastBodies.end());
    std::vector<std::uint8_t> isFast(n, 0);
    for (std::int32_t i : fastBodies)
        isFast[std::size_t(i)] = 1;
    // The fast bodies start afresh now; each other body j has moved by moved[j] since its own
    // last search, and two spheres close their gap by at most the sum of their bodies' moves.
    // A pair searched now with margin skin + moved[j] therefore holds every pair that can
    // touch before moved(fast, since now) + moved[j](since its search) exceeds the skin: the
    // test of rebuildContactsIfNeeded stays valid for every pair (docs/engine.md). The same
    // holds for a wall searched now with margin skin + moved[i] for every body i.
    for (std::int32_t i : fastBodies)
        moved[std::size_t(i)] = 0;
    placeAllMembers();
    if (!fastBodies.empty()) {
        measureMemberBoxes();
        rebuildFastBodyPairs(fastBodies, isFast, moved);
    }
    if (!keepWalls)
        rebuildWallContacts(moved);
    else // with fast bodies: the choice above keeps the walls' lists only for them
        rebuildFastBodyWallCandidates(fastBodies, isFast, walls);

    indexContacts();
    for (std::int32_t i : fastBodies) {
        m_bodies.positionAtBuild[std::size_t(i)] = m_bodies.position[std::size_t(i)];
        m_bodies.orientationAtBuild[std::size_t(i)] = m_bodies.orientation[std::size_t(i)];
        m_bodies.reshapeSinceBuild[std::size_t(i)] = 0;
        m_squaredTravel[std::size_t(i)] = 0;
    }
    ++m_partialBuildCount;
    return true;
}

void Simulation::rebuildFastBodyPairs(std::span<const std::int32_t> fastBodies,
                                      std::span<const std::uint8_t> isFast,
                                      std::span<const Real> moved) {
    const Real skin = m_settings.skin;
    auto ofFastBody = [&](SphereId s) { return isFast[std::size_t(m_spheres.body[s])] != 0; };
    std::vector<std::uint64_t> keys;
    for (std::uint64_t key : m_sphereContacts.keys)
        if (!ofFastBody(keyFirst(key)) && !ofFastBody(keySecond(key))) keys.push_back(key);
    MemberScratch scratch;
    for (std::int32_t i : fastBodies)
        for (std::int32_t j = 0; j < std::int32_t(m_bodies.size()); ++j) {
            if (j == i || (isFast[std::size_t(j)] && j < i)) continue; // each pair once
            const Real margin = skin + moved[std::size_t(j)];
            const Real reach = m_bodies.boundingRadius[i] + m_bodies.boundingRadius[j] + margin;
            if ((m_bodies.position[j] - m_bodies.position[i]).squaredNorm() >= reach * reach)
                continue;
            appendMemberPairs(std::min(i, j), std::max(i, j), margin, scratch, keys);
        }
    std::sort(keys.begin(), keys.end());
    m_droppedWork.resize(m_spheres.size(), 0);
    m_sphereContacts.rebuild(std::move(keys), [this](std::uint64_t key, const ShearHistory& h) {
        keepFrictionalWork(key, h);
    });
}

void Simulation::rebuildFastBodyWallCandidates(std::span<const std::int32_t> fastBodies,
                                               std::span<const std::uint8_t> isFast, Real walls) {
    // The walls keep their lists and their travel since their last search; a fast body's
    // candidates are searched with that travel added, which covers it.
    const Real margin = m_settings.skin + walls;
    auto ofFastBody = [&](SphereId s) { return isFast[std::size_t(m_spheres.body[s])] != 0; };
    std::vector<std::uint64_t> planeKeys;
    for (std::uint64_t key : m_wallContacts.keys)
        if (!ofFastBody(keyFirst(key))) planeKeys.push_back(key);
    for (std::int32_t i : fastBodies)
        appendPlaneCandidates(std::size_t(i), margin, planeKeys);
    std::sort(planeKeys.begin(), planeKeys.end());
    m_wallContacts.rebuild(std::move(planeKeys));
    if (m_meshes.empty()) return;
    std::vector<MeshCandidate> candidates;
    for (std::int32_t g = 0; g < m_meshContacts.groupCount(); ++g)
        if (!ofFastBody(m_meshContacts.sphere(g))) m_meshContacts.appendCandidates(g, candidates);
    TriangleGrid grid;
    MeshScratch scratch;
    for (std::size_t m = 0; m < m_meshes.size(); ++m) {
        grid.build(m_meshes[m].mesh);
        for (std::int32_t i : fastBodies)
            appendMeshCandidates(m, grid, i, margin, scratch, candidates);
    }
    std::sort(candidates.begin(), candidates.end());
    m_meshContacts.rebuild(candidates, m_spheres.body);
}

} // namespace abrade
