#pragma once
/// The parallel loops of a step: OpenMP static loops, run as plain loops with one thread.
/// libgomp (GCC 12) enters a team for every parallel region even with num_threads(1) or a
/// false if() clause, and ends it with a futex system call: about 1–3 µs per region, which
/// for a system of a few bodies is 40 times the cost of the step itself.

#include "abrade/core/LargestTwo.hpp"
#include "abrade/core/Types.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

namespace abrade {

/// Loops shorter than this run on the calling thread: a team costs more than they do.
inline constexpr std::int64_t kSerialBelow = 64;

/// Calls body(i) for every i in [0, n): in order on the calling thread when threads == 1
/// or n < serialBelow, otherwise split into static chunks over `threads` OpenMP threads.
/// Pass a smaller serialBelow for loops whose items are heavy (e.g. partitions of pairs).
template <class Body>
void parallelFor(int threads, std::int64_t n, Body&& body,
                 std::int64_t serialBelow = kSerialBelow) {
    if (threads == 1 || n < serialBelow) {
        for (std::int64_t i = 0; i < n; ++i)
            body(i);
        return;
    }
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i)
        body(i);
}

/// Part `part` of `parts` of the items [0, n): the range a loop over the parts gives each thread
/// when it sums into items in ranges (each item's sum then in an order of its own).
inline std::array<std::int32_t, 2> partRange(std::int64_t n, std::int64_t part,
                                             std::int64_t parts) {
    return {std::int32_t(n * part / parts), std::int32_t(n * (part + 1) / parts)};
}

/// Runs `phases` on a team of `threads` (on the calling thread alone when threads == 1 or
/// the work is not worth a team): the team's loops, written with the worksharing helpers
/// below, with teamBarrier() where a loop needs what the ones before it wrote. A team start
/// costs more than some of a step's loops (about 1.3 µs beyond a barrier on this machine:
/// docs/performance.md), so a stage's loops share one. On the calling thread alone the
/// helpers run their whole loops.
template <class Phases> void inTeam(int threads, bool worthATeam, Phases&& phases) {
    // Not from within a team: alone, the helpers' loops would bind to it and split.
    assert(!omp_in_parallel());
    if (threads == 1 || !worthATeam) {
        phases();
        return;
    }
#pragma omp parallel num_threads(threads)
    phases();
}

/// Within inTeam: this thread's static share of body(i), i in [0, n), as parallelFor splits
/// it; no barrier after it.
template <class Body> void shareOf(std::int64_t n, Body&& body) {
#pragma omp for schedule(static) nowait
    for (std::int64_t i = 0; i < n; ++i)
        body(i);
}

/// Cuts the items [0, n) into `parts` ranges of about equal total weight, item k weighing
/// weightBefore(k + 1) − weightBefore(k) (weightBefore: a non-decreasing prefix sum with
/// weightBefore(0) = 0): part p is [cuts[p], cuts[p + 1]), for rangeShareOf. `cuts` keeps its
/// storage, so a split made every step allocates nothing.
template <class WeightBefore>
void weightedCuts(std::int64_t n, int parts, WeightBefore&& weightBefore,
                  std::vector<std::int64_t>& cuts) {
    cuts.assign(std::size_t(parts) + 1, n);
    cuts[0] = 0;
    const double total = double(weightBefore(n));
    std::int64_t k = 0;
    for (int p = 1; p < parts; ++p) {
        const double target = total * p / parts;
        while (k < n && double(weightBefore(k)) < target)
            ++k;
        cuts[std::size_t(p)] = k;
    }
}

/// Within inTeam: body(i) for i in this thread's part [cuts[t], cuts[t + 1]) of a split made
/// for the team's size (weightedCuts), for loops whose items differ in cost, where parts of
/// equal count would leave one thread waiting; no barrier after it. A team of another size
/// (the runtime may give fewer threads than asked) takes the parts in turns; on the calling
/// thread alone, every part.
template <class Body> void rangeShareOf(std::span<const std::int64_t> cuts, Body&& body) {
    const std::size_t threads = std::size_t(omp_get_num_threads());
    for (std::size_t part = std::size_t(omp_get_thread_num()); part + 1 < cuts.size();
         part += threads)
        for (std::int64_t i = cuts[part]; i < cuts[part + 1]; ++i)
            body(i);
}

/// Within inTeam: waits for every thread of the team.
inline void teamBarrier() {
#pragma omp barrier
}

/// Within inTeam: adds the two largest value(i) of this thread's static share of [0, n) to
/// `shared` (one object for the team; no barrier after it). The union of every thread's two
/// holds the overall two, so `shared` does not depend on the number of threads.
template <class Value> void largestTwoOfShare(std::int64_t n, Value&& value, LargestTwo& shared) {
    LargestTwo mine;
#pragma omp for schedule(static) nowait
    for (std::int64_t i = 0; i < n; ++i)
        mine.add(value(i));
#pragma omp critical(abrade_largest_two)
    {
        shared.add(mine.first);
        shared.add(mine.second);
    }
}

/// One loop of parallelLoops: body(i) for every i in [0, n), worth a team of threads from
/// serialBelow items on (as for parallelFor).
template <class Body> struct Loop {
    std::int64_t n;
    Body body;
    std::int64_t serialBelow = kSerialBelow;
};
template <class Body> Loop(std::int64_t, Body) -> Loop<Body>;
template <class Body> Loop(std::int64_t, Body, std::int64_t) -> Loop<Body>;

/// Independent loops (none reads what another writes) in one team: each split into static
/// chunks as parallelFor splits it, and a thread goes on to its share of the next loop without
/// waiting for the others, so the loops cost one team start and one barrier, and one loop's
/// imbalance between the threads can make up for another's. In order on the calling thread
/// when threads == 1 or no loop is worth a team.
template <class... Bodies> void parallelLoops(int threads, Loop<Bodies>... loops) {
    inTeam(threads, ((loops.n >= loops.serialBelow) || ...),
           [&] { (shareOf(loops.n, loops.body), ...); });
}

/// The two largest value(i) over i in [0, n), like parallelFor; the result does not depend
/// on the number of threads (largestTwoOfShare).
template <class Value> LargestTwo parallelLargestTwo(int threads, std::int64_t n, Value&& value) {
    LargestTwo top;
    inTeam(threads, n >= kSerialBelow, [&] { largestTwoOfShare(n, value, top); });
    return top;
}

} // namespace abrade
