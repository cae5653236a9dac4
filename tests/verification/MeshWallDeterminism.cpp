/// Results with mesh walls do not depend on the number of threads (DESIGN.md example 7):
/// spheres and clumps thrown onto a bumpy triangulated floor whose vertices each move with
/// their own velocity, against a triangulated side wall and four planes, run with 1 and 2
/// threads, must give the same bodies, mesh contacts, vertex forces and figures to the bit.

#include "abrade/sim/Simulation.hpp"
#include "support/SameState.hpp"

#include "TestScenes.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace abrade {
namespace mesh_wall_determinism_test {

using test::sameBits;

constexpr int kSteps = 2000;

struct RunRecord {
    std::vector<SimulationStats> series;
    std::size_t mostMeshContacts = 0, mostGroups = 0, mostSideWallContacts = 0;
    int mostContactsPerGroup = 0, mostChunksWithContacts = 0;
};

RunRecord run(Simulation& sim) {
    RunRecord r;
    for (int i = 0; i < kSteps; ++i) {
        sim.step();
        r.series.push_back(sim.stats());
        const MeshContactList& list = sim.meshContacts();
        r.mostMeshContacts = std::max(r.mostMeshContacts, list.contactCount());
        r.mostGroups = std::max(r.mostGroups, std::size_t(list.groupCount()));
        std::size_t side = 0;
        int chunks = 0;
        for (std::int32_t c = 0; c < list.chunkCount(); ++c) {
            bool any = false;
            for (std::int32_t g = list.chunkBegin(c); g < list.chunkEnd(c); ++g) {
                const int n = int(list.contacts(g).size());
                r.mostContactsPerGroup = std::max(r.mostContactsPerGroup, n);
                if (list.mesh(g) == 1) side += std::size_t(n);
                any |= n > 0;
            }
            chunks += any;
        }
        r.mostSideWallContacts = std::max(r.mostSideWallContacts, side);
        r.mostChunksWithContacts = std::max(r.mostChunksWithContacts, chunks);
    }
    return r;
}

TEST(MeshWallDeterminism, OneAndTwoThreadsGiveTheSameBits) {
    ASSERT_GE(omp_get_thread_limit(), 2);
    Simulation one(test::floorSceneSettings(1)), two(test::floorSceneSettings(2));
    test::addFloorScene(one, {});
    const RunRecord runOne = run(one);
    test::addFloorScene(two, {});
    const RunRecord runTwo = run(two);

    // The run must exercise what could differ: many mesh contacts in several chunks, spheres
    // with two contacts on one mesh, two meshes, and list rebuilds.
    EXPECT_GT(runOne.mostMeshContacts, 40u);
    EXPECT_GE(runOne.mostChunksWithContacts, 2);
    EXPECT_GE(runOne.mostContactsPerGroup, 2);
    EXPECT_GT(runOne.mostSideWallContacts, 0u);
    EXPECT_GT(one.buildCount(), 10);

    test::expectSameState(one, two, "1 and 2 threads");
    EXPECT_TRUE(sameBits(runOne.series, runTwo.series));
    std::printf("mesh determinism: %d steps, dt %.3g s, %lld builds, up to %zu mesh contacts "
                "(%zu on the side wall) in %zu groups, %d chunks, (%d in one group): identical "
                "bits with 1 and 2 threads\n",
                kSteps, one.timeStep(), static_cast<long long>(one.buildCount()),
                runOne.mostMeshContacts, runOne.mostSideWallContacts, runOne.mostGroups,
                runOne.mostChunksWithContacts, runOne.mostContactsPerGroup);
}

} // namespace mesh_wall_determinism_test
} // namespace abrade
