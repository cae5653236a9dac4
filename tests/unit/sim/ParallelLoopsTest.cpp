/// parallelLoops (core/ParallelFor.hpp): independent loops in one team, each item of each loop
/// run exactly once, on its static share, whatever the thread count; and weightedCuts with
/// rangeShareOf: parts of equal weight, each item once, whatever the team's size.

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

TEST(WeightedCuts, PartsOfAboutEqualWeight) {
    // Items 0-9 weigh 1 each, items 10-19 weigh 9 each: 100 in all. A part begins at the
    // first item with at least its share of the total before it: half, 50, first reached
    // before item 15 (55; before item 14, 46). The cuts' old contents are replaced.
    const auto weightBefore = [](std::int64_t k) { return k <= 10 ? k : 10 + 9 * (k - 10); };
    std::vector<std::int64_t> cuts{7, 7, 7, 7, 7};
    weightedCuts(20, 2, weightBefore, cuts);
    EXPECT_EQ(cuts, (std::vector<std::int64_t>{0, 15, 20}));
    // Four parts: 25, 50 and 75 are first reached before items 12 (28), 15 (55) and 18 (82).
    weightedCuts(20, 4, weightBefore, cuts);
    EXPECT_EQ(cuts, (std::vector<std::int64_t>{0, 12, 15, 18, 20}));
    // No weight at all: every part but the first is empty, and nothing is lost.
    weightedCuts(
        5, 3, [](std::int64_t) { return 0; }, cuts);
    EXPECT_EQ(cuts, (std::vector<std::int64_t>{0, 0, 0, 5}));
}

TEST(RangeShareOf, EachItemOnceOnTheThreadOfItsPartWhateverTheTeamSize) {
    const std::vector<std::int64_t> cuts{0, 3, 10, 11};
    for (int threads = 1; threads <= 4; ++threads) {
        std::vector<std::atomic<int>> ran(11);
        std::vector<int> thread(11, -1);
        inTeam(threads, true, [&] {
            rangeShareOf(cuts, [&](std::int64_t i) {
                ++ran[i];
                thread[i] = omp_get_thread_num();
            });
        });
        EXPECT_TRUE(eachRanOnce(ran)) << threads << " threads";
        // Three parts: on three threads or more, part p on thread p; on fewer, in turns.
        for (std::size_t i = 0; i < 11; ++i) {
            const int part = i < 3 ? 0 : (i < 10 ? 1 : 2);
            EXPECT_EQ(thread[i], part % threads) << "item " << i << ", " << threads << " threads";
        }
    }
}

} // namespace parallel_loops_test
} // namespace abrade
