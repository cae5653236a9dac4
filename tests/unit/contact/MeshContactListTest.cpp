// The (sphere, mesh) contact groups: the history rule (closest normal, one to one, within
// 30°), the layout built from sorted candidates, and history carried across rebuilds.

#include "abrade/contact/MeshContactList.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

namespace abrade {
namespace mesh_contact_list_test {

MeshWallContact oldContact(const Vec3& normal, Real spring) {
    MeshWallContact c;
    c.normal = normal.normalized();
    c.barycentric = Vec3(1, 0, 0);
    c.force = Vec3::Zero();
    c.history.shearForce = Vec3(spring, 0, 0);
    return c;
}

MeshContact newContact(const Vec3& normal) {
    MeshContact c{};
    c.normal = normal.normalized();
    c.overlap = 1e-6;
    return c;
}

// A unit vector at `degrees` from +z, tilted towards +x.
Vec3 tilted(Real degrees) {
    const Real a = degrees * std::numbers::pi / 180;
    return Vec3(std::sin(a), 0, std::cos(a));
}

std::vector<std::int32_t> match(const std::vector<MeshWallContact>& previous,
                                const std::vector<MeshContact>& current) {
    std::vector<std::int32_t> source{7, 7, 7, 7, 7}; // stale content must not survive
    matchContactHistory(previous, current, source);
    return source;
}

TEST(MeshContactHistory, OneContactKeepsItsHistoryAsItsNormalTurns) {
    EXPECT_EQ(match({oldContact(tilted(0), 1)}, {newContact(tilted(1e-3))}),
              std::vector<std::int32_t>{0});
    EXPECT_EQ(match({oldContact(tilted(0), 1)}, {newContact(tilted(29.9))}),
              std::vector<std::int32_t>{0});
}

TEST(MeshContactHistory, ANormalTurnedBeyondThirtyDegreesIsANewContact) {
    EXPECT_EQ(match({oldContact(tilted(0), 1)}, {newContact(tilted(30.1))}),
              std::vector<std::int32_t>{-1});
    EXPECT_EQ(match({oldContact(Vec3::UnitZ(), 1)}, {newContact(Vec3::UnitX())}),
              std::vector<std::int32_t>{-1});
}

TEST(MeshContactHistory, NoPreviousContactsMeansFreshHistory) {
    EXPECT_EQ(match({}, {newContact(Vec3::UnitZ()), newContact(Vec3::UnitX())}),
              (std::vector<std::int32_t>{-1, -1}));
    EXPECT_TRUE(match({oldContact(Vec3::UnitZ(), 1)}, {}).empty());
}

TEST(MeshContactHistory, EachContactOfACornerFindsItsOwnFace) {
    // Three faces of a box corner, listed in a different order at the two steps.
    const std::vector<MeshWallContact> previous{
        oldContact(Vec3::UnitX(), 1), oldContact(Vec3::UnitY(), 2), oldContact(Vec3::UnitZ(), 3)};
    const std::vector<MeshContact> current{
        newContact(Vec3(0, 0.01, 1)), newContact(Vec3(1, 0, 0.01)), newContact(Vec3(0.01, 1, 0))};
    EXPECT_EQ(match(previous, current), (std::vector<std::int32_t>{2, 0, 1}));
}

TEST(MeshContactHistory, ASplitContactPassesItsHistoryToTheCloserNormalOnly) {
    // A sphere entering a concave crease: one contact becomes two; the spring must not be
    // counted twice.
    EXPECT_EQ(match({oldContact(tilted(0), 1)}, {newContact(tilted(8)), newContact(tilted(-2))}),
              (std::vector<std::int32_t>{-1, 0}));
    // Two contacts merging into one: the closer one's history survives.
    EXPECT_EQ(match({oldContact(tilted(-6), 1), oldContact(tilted(3), 2)}, {newContact(tilted(1))}),
              std::vector<std::int32_t>{1});
}

TEST(MeshContactHistory, GreedyOrderTakesTheBestPairFirst) {
    // New 0 is closest to old 0 (2°) but old 0 is even closer to new 1 (1°): new 1 takes
    // old 0, and new 0 falls back to old 1 (10°).
    EXPECT_EQ(match({oldContact(tilted(0), 1), oldContact(tilted(12), 2)},
                    {newContact(tilted(2)), newContact(tilted(-1))}),
              (std::vector<std::int32_t>{1, 0}));
}

TEST(MeshContactHistory, TiesGoToTheFirstNewContact) {
    EXPECT_EQ(match({oldContact(tilted(0), 1)}, {newContact(tilted(5)), newContact(tilted(5))}),
              (std::vector<std::int32_t>{0, -1}));
}

// Candidates of three groups: sphere 0 with meshes 0 and 1, sphere 2 with mesh 0.
// The bodies of spheres 0-3: spheres 0 and 1 are one clump, 2 and 3 another.
const std::vector<BodyId> kSomeBodies{0, 0, 1, 1};

std::vector<MeshCandidate> someCandidates() {
    return {{pairKey(0, 0), 3}, {pairKey(0, 0), 5}, {pairKey(0, 1), 1}, {pairKey(2, 0), 0}};
}

TEST(MeshContactList, RebuildGroupsCandidatesBySphereAndMesh) {
    MeshContactList list;
    list.rebuild(someCandidates(), kSomeBodies);
    ASSERT_EQ(list.groupCount(), 3);
    EXPECT_EQ(list.sphere(0), 0);
    EXPECT_EQ(list.mesh(0), 0);
    EXPECT_EQ(list.mesh(1), 1);
    EXPECT_EQ(list.sphere(2), 2);
    EXPECT_EQ(list.body(0), 0);
    EXPECT_EQ(list.body(1), 0);
    EXPECT_EQ(list.body(2), 1);
    EXPECT_EQ(std::vector<std::int32_t>(list.candidates(0).begin(), list.candidates(0).end()),
              (std::vector<std::int32_t>{3, 5}));
    EXPECT_EQ(list.candidates(1).size(), 1u);
    EXPECT_EQ(list.candidates(2)[0], 0);
    EXPECT_EQ(list.firstGroup(0), 0);
    EXPECT_EQ(list.endGroup(0), 2);
    EXPECT_EQ(list.firstGroup(1), list.endGroup(1)); // sphere 1 has no group
    EXPECT_EQ(list.firstGroup(2), 2);
    EXPECT_EQ(list.endGroup(3), 3);
    EXPECT_EQ(list.chunkCount(), 1);
    EXPECT_EQ(list.contactCount(), 0u);
}

// Writes one step in which group g gets g % 3 + 1 contacts, with springs 10 g + i.
void writeStep(MeshContactList& list) {
    list.beginStep();
    for (std::int32_t c = 0; c < list.chunkCount(); ++c)
        for (std::int32_t g = list.chunkBegin(c); g < list.chunkEnd(c); ++g) {
            MeshContactList::Accumulator load;
            for (int i = 0; i <= g % 3; ++i) {
                MeshWallContact contact = oldContact(Vec3::UnitZ(), 10.0 * g + i);
                contact.force = Vec3(0, 0, 1);
                load.force += contact.force;
                list.appendContact(g, contact);
            }
            list.closeGroup(g, load);
        }
}

TEST(MeshContactList, ContactsOfAStepBecomeThePreviousOfTheNext) {
    MeshContactList list;
    list.rebuild(someCandidates(), kSomeBodies);
    writeStep(list);
    ASSERT_EQ(list.contacts(1).size(), 2u);
    EXPECT_EQ(list.contacts(1)[1].history.shearForce.x(), 11);
    EXPECT_EQ(list.contactCount(), 6u);
    MeshContactList::Accumulator acc;
    list.addSphereLoads(0, acc);
    EXPECT_EQ(acc.force, Vec3(0, 0, 3)); // groups 0 and 1 of sphere 0
    list.beginStep();
    EXPECT_EQ(list.previousContacts(2).size(), 3u);
    EXPECT_EQ(list.previousContacts(2)[2].history.shearForce.x(), 22);
}

TEST(MeshContactList, HistorySurvivesARebuildByKey) {
    // Enough groups for several chunks, so that groups move between chunks.
    std::vector<MeshCandidate> before, after;
    for (std::int32_t s = 0; s < 200; ++s)
        before.push_back({pairKey(s, 0), s});
    // Drop every third group and add new ones in between.
    for (std::int32_t s = 0; s < 200; ++s) {
        if (s % 3 != 0) after.push_back({pairKey(s, 0), s});
        if (s % 5 == 0) after.push_back({pairKey(s, 1), 0});
    }
    std::vector<BodyId> bodies(200);
    std::iota(bodies.begin(), bodies.end(), 0);
    MeshContactList list;
    list.rebuild(before, bodies);
    ASSERT_GT(list.chunkCount(), 2);
    writeStep(list);
    list.rebuild(after, bodies);
    for (std::int32_t g = 0; g < list.groupCount(); ++g) {
        const SphereId s = list.sphere(g);
        const std::span<const MeshWallContact> carried = list.contacts(g);
        if (list.mesh(g) == 1) {
            EXPECT_TRUE(carried.empty()) << "new group " << g;
            continue;
        }
        // Sphere s was group s before the rebuild: s % 3 + 1 contacts, springs 10 s + i.
        ASSERT_EQ(carried.size(), std::size_t(s % 3 + 1)) << "sphere " << s;
        for (std::size_t i = 0; i < carried.size(); ++i)
            EXPECT_EQ(carried[i].history.shearForce.x(), 10.0 * s + Real(i));
    }
    // The next step sees them as its previous contacts.
    list.beginStep();
    for (std::int32_t g = 0; g < list.groupCount(); ++g) {
        const std::size_t expected = list.mesh(g) == 0 ? std::size_t(list.sphere(g) % 3 + 1) : 0;
        EXPECT_EQ(list.previousContacts(g).size(), expected);
    }
}

} // namespace mesh_contact_list_test
} // namespace abrade
