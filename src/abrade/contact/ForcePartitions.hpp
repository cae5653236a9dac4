#pragma once
/// Force buffers for the deterministic reduction of pair forces onto spheres.
///
/// The sorted pair list is cut into partitions of consecutive pairs (partitionCount),
/// a number that depends on the list only, never on the thread count. Each partition
/// scatters the forces of its pairs into its own compact buffer (one slot per distinct
/// sphere its pairs touch); threads take whole partitions. A sphere's force is then the
/// sum of its slots over the partitions that touch it, in partition order: the same
/// additions in the same order for 1, 2 or any number of threads, hence bit-identical
/// results (DESIGN.md example 7). Memory and work are O(pairs) whatever the sphere order.

#include "abrade/core/Types.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace abrade {

class ForcePartitions {
public:
    /// Force and torque (about the sphere centre) gathered by one sphere.
    struct Accumulator {
        Vec3 force = Vec3::Zero();
        Vec3 torque = Vec3::Zero();
    };
    // Cleared (clearedBuffer) and checkpointed as six plain numbers, with no padding.
    static_assert(sizeof(Accumulator) == 6 * sizeof(Real), "an Accumulator is six numbers");

    /// Number of partitions for a list of nPairs, which are then cut as evenly as the count
    /// allows (sizes differ by one pair at most). Partitions hold at most 2048 pairs, which
    /// keeps a buffer in the cache, and no fewer than 256 where the list allows it (a sphere
    /// with slots in more partitions costs its gather more). From 2048 pairs on there are at
    /// least 8 and their count is a multiple of 4, so that the static schedule gives 1, 2 or 4
    /// threads the same number of pairs: 8 partitions of 662 pairs, not 8 of 662 and a ninth
    /// of the rest, which split 5 against 4 on two threads had given one thread 62% of them.
    static std::int32_t partitionCount(std::int32_t nPairs) {
        constexpr std::int32_t kLargest = 2048, kSmallest = 256, kLeast = 8, kMultiple = 4;
        if (nPairs <= kSmallest) return nPairs > 0 ? 1 : 0;
        if (nPairs < kLeast * kSmallest) return nPairs / kSmallest;
        const std::int32_t count = std::max(kLeast, (nPairs + kLargest - 1) / kLargest);
        return kMultiple * ((count + kMultiple - 1) / kMultiple);
    }

    /// Lays out the partitions for `keys` (pairKey(a, b) with sphere ids) over nSpheres, the
    /// partitions on `threads` threads (the layout does not depend on them).
    void build(std::span<const std::uint64_t> keys, std::size_t nSpheres, int threads = 1);

    std::int32_t count() const { return std::int32_t(m_firstPair.size()) - 1; }
    std::int32_t firstPair(std::int32_t p) const { return m_firstPair[p]; }
    std::int32_t endPair(std::int32_t p) const { return m_firstPair[p + 1]; }

    /// The zeroed buffer of partition p; pair k writes to its slots pairSlots()[k].
    Accumulator* clearedBuffer(std::int32_t p);
    /// Slots of the two spheres of each pair in its partition's buffer, by pair index.
    std::span<const std::array<std::int32_t, 2>> pairSlots() const { return m_pairSlots; }

    /// Sum, in partition order, of what the partitions touching `sphere` gathered. Inline:
    /// the force reduction calls it for every contact member at every step.
    Accumulator gather(std::int32_t sphere) const {
        Accumulator sum;
        for (std::int32_t c = m_slotStart[sphere]; c < m_slotStart[sphere + 1]; ++c) {
            const Accumulator& a = m_storage[std::size_t(m_slots[c])];
            sum.force += a.force;
            sum.torque += a.torque;
        }
        return sum;
    }

private:
    std::vector<std::int32_t> m_firstPair;   ///< partition p holds pairs [first[p], first[p+1])
    std::vector<std::int64_t> m_bufferStart; ///< offset of p's buffer in m_storage
    std::vector<Accumulator> m_storage;
    std::vector<std::array<std::int32_t, 2>> m_pairSlots;
    // CSR: storage indices of the slots of sphere s, in partition order.
    std::vector<std::int32_t> m_slotStart;
    std::vector<std::int64_t> m_slots;
};

} // namespace abrade
