#include "abrade/contact/ForcePartitions.hpp"
#include "abrade/contact/ContactSet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace abrade {
namespace force_partitions_test {

/// nPairs distinct keys over `spheres` spheres, ascending as a contact list's, each pair of
/// two distinct spheres.
std::vector<std::uint64_t> sortedKeys(std::int32_t nPairs, std::int32_t spheres,
                                      std::uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_int_distribution<std::int32_t> sphere(0, spheres - 1);
    std::set<std::uint64_t> keys;
    while (std::int32_t(keys.size()) < nPairs) {
        const std::int32_t a = sphere(random), b = sphere(random);
        if (a != b) keys.insert(pairKey(std::min(a, b), std::max(a, b)));
    }
    return {keys.begin(), keys.end()};
}

TEST(ForcePartitions, CutsEveryListIntoEvenPartitionsThatTwoThreadsShareEqually) {
    for (const std::int32_t n :
         {0, 1, 255, 256, 257, 600, 2047, 2048, 5200, 5300, 16384, 16385, 24000, 81000}) {
        SCOPED_TRACE(n);
        ForcePartitions partitions;
        partitions.build(sortedKeys(n, 4 * n + 2, 7), std::size_t(4 * n + 2));
        const std::int32_t count = partitions.count();
        EXPECT_EQ(count, ForcePartitions::partitionCount(n));
        if (n == 0) {
            EXPECT_EQ(count, 0);
            continue;
        }
        std::int32_t least = n, most = 0, next = 0;
        for (std::int32_t p = 0; p < count; ++p) {
            EXPECT_EQ(partitions.firstPair(p), next); // consecutive, covering every pair
            next = partitions.endPair(p);
            least = std::min(least, next - partitions.firstPair(p));
            most = std::max(most, next - partitions.firstPair(p));
        }
        EXPECT_EQ(next, n);
        EXPECT_LE(most - least, 1);
        EXPECT_LE(most, 2048);
        if (n >= 256) {
            EXPECT_GE(least, 256);
        }
        if (n >= 2048) {
            EXPECT_GE(count, 8);
            EXPECT_EQ(count % 4, 0);
        }
    }
    // The case that split 5 against 4 partitions on two threads with 662-pair partitions, and
    // B1d's 8000 spheres (23 882 candidate pairs): 12 of 1990, not 16 of 1493.
    EXPECT_EQ(ForcePartitions::partitionCount(5300), 8);
    EXPECT_EQ(ForcePartitions::partitionCount(23882), 12);
}

// Laid out on one thread or two (build's partitions in parallel), the same layout, and every
// sphere gathers exactly the forces of its pairs.
TEST(ForcePartitions, GathersEverySpheresPairForcesWhereverThePartitionsCut) {
    for (const auto& [n, threads] : {std::pair{300, 1}, std::pair{5300, 1}, std::pair{20000, 1},
                                     std::pair{5300, 2}, std::pair{20000, 2}}) {
        SCOPED_TRACE(::testing::Message() << n << " pairs, " << threads << " threads");
        const std::int32_t spheres = n / 3; // about six pairs a sphere, across partitions
        const std::vector<std::uint64_t> keys = sortedKeys(n, spheres, 11);
        ForcePartitions partitions;
        partitions.build(keys, std::size_t(spheres), threads);
        ForcePartitions alone;
        alone.build(keys, std::size_t(spheres), 1);
        ASSERT_EQ(partitions.count(), alone.count());
        for (std::int32_t k = 0; k < n; ++k)
            ASSERT_EQ(partitions.pairSlots()[std::size_t(k)], alone.pairSlots()[std::size_t(k)])
                << "pair " << k;
        // Pair k pushes its first sphere by −f_k and its second by +f_k (f_k = (k, 1, −k)),
        // with torques of 2 f_k on both; the expected sums are summed here directly.
        std::vector<Vec3> force(std::size_t(spheres), Vec3::Zero());
        for (std::int32_t p = 0; p < partitions.count(); ++p) {
            ForcePartitions::Accumulator* buffer = partitions.clearedBuffer(p);
            for (std::int32_t k = partitions.firstPair(p); k < partitions.endPair(p); ++k) {
                const Vec3 f(k, 1, -k);
                const auto& [first, second] = partitions.pairSlots()[std::size_t(k)];
                buffer[first].force -= f;
                buffer[first].torque += 2 * f;
                buffer[second].force += f;
                buffer[second].torque += 2 * f;
                force[std::size_t(keyFirst(keys[std::size_t(k)]))] -= f;
                force[std::size_t(keySecond(keys[std::size_t(k)]))] += f;
            }
        }
        std::vector<Vec3> torque(std::size_t(spheres), Vec3::Zero());
        for (std::int32_t k = 0; k < n; ++k) {
            torque[std::size_t(keyFirst(keys[std::size_t(k)]))] += 2 * Vec3(k, 1, -k);
            torque[std::size_t(keySecond(keys[std::size_t(k)]))] += 2 * Vec3(k, 1, -k);
        }
        for (std::int32_t s = 0; s < spheres; ++s) {
            const ForcePartitions::Accumulator sum = partitions.gather(s);
            // Integers well below 2^53: every sum is exact in any order.
            EXPECT_EQ(sum.force, force[std::size_t(s)]) << "sphere " << s;
            EXPECT_EQ(sum.torque, torque[std::size_t(s)]) << "sphere " << s;
        }
    }
}

} // namespace force_partitions_test
} // namespace abrade
