#include "abrade/contact/ForcePartitions.hpp"

#include "abrade/contact/ContactSet.hpp"
#include "abrade/core/ParallelFor.hpp"

#include <algorithm>

namespace abrade {

namespace {

/// First pair of partition p of `parts` over nPairs: floor(p · nPairs / parts).
std::int32_t partitionStart(std::int32_t p, std::int32_t parts, std::int32_t nPairs) {
    return std::int32_t(std::int64_t(p) * nPairs / parts);
}

} // namespace

void ForcePartitions::build(std::span<const std::uint64_t> keys, std::size_t nSpheres,
                            int threads) {
    const std::int32_t nPairs = std::int32_t(keys.size());
    const std::int32_t parts = partitionCount(nPairs);
    m_firstPair.resize(parts + 1);
    m_bufferStart.assign(parts + 1, 0);
    m_pairSlots.resize(keys.size());
    // Each partition's spheres and its pairs' slots, partitions in parallel: none reads what
    // another writes.
    std::vector<std::vector<std::int32_t>> touched(parts);
    parallelFor(
        threads, parts,
        [&](std::int64_t p) {
            const std::int32_t first = partitionStart(std::int32_t(p), parts, nPairs);
            const std::int32_t end = partitionStart(std::int32_t(p) + 1, parts, nPairs);
            m_firstPair[p] = first;
            std::vector<std::int32_t>& spheres = touched[p];
            spheres.reserve(2 * std::size_t(end - first));
            for (std::int32_t k = first; k < end; ++k) {
                spheres.push_back(keyFirst(keys[k]));
                spheres.push_back(keySecond(keys[k]));
            }
            std::sort(spheres.begin(), spheres.end());
            spheres.erase(std::unique(spheres.begin(), spheres.end()), spheres.end());
            auto slotOf = [&](std::int32_t s) {
                return std::int32_t(std::lower_bound(spheres.begin(), spheres.end(), s) -
                                    spheres.begin());
            };
            for (std::int32_t k = first; k < end; ++k)
                m_pairSlots[k] = {slotOf(keyFirst(keys[k])), slotOf(keySecond(keys[k]))};
        },
        /*serialBelow=*/2);
    for (std::int32_t p = 0; p < parts; ++p)
        m_bufferStart[p + 1] = m_bufferStart[p] + std::int64_t(touched[p].size());
    m_firstPair[parts] = nPairs;
    m_storage.resize(std::size_t(m_bufferStart[parts]));

    m_slotStart.assign(nSpheres + 1, 0);
    for (const auto& spheres : touched)
        for (std::int32_t s : spheres)
            ++m_slotStart[s + 1];
    for (std::size_t s = 0; s < nSpheres; ++s)
        m_slotStart[s + 1] += m_slotStart[s];
    m_slots.resize(std::size_t(m_slotStart[nSpheres]));
    std::vector<std::int32_t> fill(m_slotStart.begin(), m_slotStart.end() - 1);
    for (std::int32_t p = 0; p < parts; ++p)
        for (std::size_t i = 0; i < touched[p].size(); ++i)
            m_slots[fill[touched[p][i]]++] = m_bufferStart[p] + std::int64_t(i);
}

ForcePartitions::Accumulator* ForcePartitions::clearedBuffer(std::int32_t p) {
    Accumulator* begin = m_storage.data() + m_bufferStart[p];
    // As plain numbers (an Accumulator is six, no padding): a store of each Vec3's two lanes and
    // one took 2% of B1d 1000; this is one memset.
    std::fill_n(reinterpret_cast<Real*>(begin),
                6 * std::size_t(m_bufferStart[p + 1] - m_bufferStart[p]), Real(0));
    return begin;
}

} // namespace abrade
