/// parallelLoops (core/ParallelFor.hpp): independent loops in one team, each item of each loop
/// run exactly once, on its static share, whatever the thread count.

#include "abrade/core/ParallelFor.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <atomic>
#include <vector>

namespace abrade {
namespace parallel_loops_test {

// Counts how often each item of three loops of different lengths ran, and on which thread.
struct ThreeLoops {
    std::vector<std::atomic<int>> a, b, c;
    std::vector<int> threadOfC;
    ThreeLoops(std::size_t na, std::size_t nb, std::size_t nc)
        : a(na), b(nb), c(nc), threadOfC(nc, -1) {}

    void run(int threads, std::int64_t serialBelowA) {
        parallelLoops(threads,
                      Loop{std::int64_t(a.size()), [&](std::int64_t i) { ++a[i]; }, serialBelowA},
                      Loop{std::int64_t(b.size()), [&](std::int64_t i) { ++b[i]; }},
                      Loop{std::int64_t(c.size()), [&](std::int64_t i) {
                               ++c[i];
                               threadOfC[i] = omp_get_thread_num();
                           }});
    }
};

bool eachRanOnce(const std::vector<std::atomic<int>>& counts) {
    for (const auto& n : counts)
        if (n != 1) return false;
    return true;
}

TEST(ParallelLoops, EveryItemOfEveryLoopRunsOnceOnAnyNumberOfThreads) {
    for (int threads = 1; threads <= 4; ++threads) {
        ThreeLoops loops(3, 1000, 257);
        loops.run(threads, 2);
        EXPECT_TRUE(eachRanOnce(loops.a)) << threads << " threads";
        EXPECT_TRUE(eachRanOnce(loops.b)) << threads << " threads";
        EXPECT_TRUE(eachRanOnce(loops.c)) << threads << " threads";
    }
}

TEST(ParallelLoops, EachLoopIsSplitStaticallyLikeParallelFor) {
    // The first half of the third loop on thread 0, the second half on thread 1, as a
    // static schedule cuts it.
    ThreeLoops loops(0, 10, 100);
    loops.run(2, kSerialBelow);
    for (std::size_t i = 0; i < 100; ++i)
        EXPECT_EQ(loops.threadOfC[i], i < 50 ? 0 : 1) << "item " << i;
}

TEST(ParallelLoops, RunsOnTheCallingThreadWhenNoLoopIsWorthATeam) {
    // Every loop shorter than its threshold: in order, on thread 0, not in a team.
    ThreeLoops loops(1, kSerialBelow - 1, 3);
    loops.run(2, 2);
    EXPECT_TRUE(eachRanOnce(loops.a));
    EXPECT_TRUE(eachRanOnce(loops.b));
    for (const int t : loops.threadOfC)
        EXPECT_EQ(t, 0);
}

} // namespace parallel_loops_test
} // namespace abrade
