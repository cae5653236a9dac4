#include "abrade/contact/MeshContactList.hpp"

#include <algorithm>
#include <cmath>

namespace abrade {

void matchContactHistory(std::span<const MeshWallContact> previous,
                         std::span<const MeshContact> current, std::vector<std::int32_t>& source) {
    // The common case, one contact now and at most one before, to which the rounds below
    // reduce (callgrind: the rounds cost about 95 instructions a group, a tenth of its narrow
    // phase; with this path the match costs 46 on average over the membrane's groups).
    if (current.size() == 1 && previous.size() <= 1) {
        source.resize(1);
        source[0] =
            !previous.empty() && previous[0].normal.dot(current[0].normal) >= kMeshHistoryMinCosine
                ? 0
                : -1;
        return;
    }
    source.assign(current.size(), -1);
    if (previous.empty()) return;
    const std::size_t pairs = std::min(previous.size(), current.size());
    // Greedy by decreasing cosine; the counts are tiny (one or two, at most a few in a
    // concave corner), so the quadratic scans cost nothing.
    for (std::size_t round = 0; round < pairs; ++round) {
        Real best = -2;
        std::int32_t bestNew = -1, bestOld = -1;
        for (std::size_t j = 0; j < current.size(); ++j) {
            if (source[j] >= 0) continue;
            for (std::size_t i = 0; i < previous.size(); ++i) {
                const Real cosine = previous[i].normal.dot(current[j].normal);
                // Strict >: ties go to the smallest (j, i).
                if (!(cosine >= kMeshHistoryMinCosine && cosine > best)) continue;
                if (std::find(source.begin(), source.end(), std::int32_t(i)) != source.end())
                    continue; // that old contact already passed its history on
                best = cosine;
                bestNew = std::int32_t(j);
                bestOld = std::int32_t(i);
            }
        }
        if (bestNew < 0) return;
        source[std::size_t(bestNew)] = bestOld;
    }
}

void MeshContactList::rebuild(std::span<const MeshCandidate> sorted,
                              std::span<const BodyId> sphereBodies) {
    const std::size_t nSpheres = sphereBodies.size();
    std::vector<std::uint64_t> keys;
    std::vector<std::int32_t> candidateStart{0}, candidates;
    std::vector<Real> clearance;
    candidates.reserve(sorted.size());
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        if (i == 0 || sorted[i].key != sorted[i - 1].key) {
            if (i > 0) candidateStart.push_back(std::int32_t(candidates.size()));
            keys.push_back(sorted[i].key);
            clearance.push_back(sorted[i].clearance);
        }
        candidates.push_back(sorted[i].triangle);
        clearance.back() = std::min(clearance.back(), sorted[i].clearance);
    }
    if (!sorted.empty()) candidateStart.push_back(std::int32_t(candidates.size()));

    // Carry each surviving group's last contacts into the new layout (a sorted merge).
    const std::int32_t groups = std::int32_t(keys.size());
    const std::int32_t chunks = (groups + kGroupsPerChunk - 1) / kGroupsPerChunk;
    std::vector<Chunk> newChunks(static_cast<std::size_t>(chunks));
    std::vector<std::int32_t> end(std::size_t(groups), 0);
    std::size_t old = 0;
    for (std::int32_t g = 0; g < groups; ++g) {
        std::vector<MeshWallContact>& storage = newChunks[std::size_t(g / kGroupsPerChunk)].current;
        while (old < m_keys.size() && m_keys[old] < keys[std::size_t(g)])
            ++old;
        if (old < m_keys.size() && m_keys[old] == keys[std::size_t(g)]) {
            const std::span<const MeshWallContact> carried = contacts(std::int32_t(old));
            storage.insert(storage.end(), carried.begin(), carried.end());
        }
        end[std::size_t(g)] = std::int32_t(storage.size());
    }

    m_sphereStart.assign(nSpheres + 1, 0);
    for (std::uint64_t key : keys)
        ++m_sphereStart[std::size_t(keyFirst(key)) + 1];
    for (std::size_t s = 0; s < nSpheres; ++s)
        m_sphereStart[s + 1] += m_sphereStart[s];

    m_body.resize(keys.size());
    for (std::size_t g = 0; g < keys.size(); ++g)
        m_body[g] = sphereBodies[std::size_t(keyFirst(keys[g]))];

    m_keys = std::move(keys);
    m_candidateStart = std::move(candidateStart);
    m_candidates = std::move(candidates);
    m_clearance = std::move(clearance);
    m_chunks = std::move(newChunks);
    m_end = std::move(end);
    m_previousEnd.assign(m_end.size(), 0);
    m_loads.assign(m_keys.size(), Accumulator{});
}

std::span<const std::int32_t> MeshContactList::candidates(std::int32_t g) const {
    const std::size_t begin = std::size_t(m_candidateStart[std::size_t(g)]);
    const std::size_t end = std::size_t(m_candidateStart[std::size_t(g) + 1]);
    return {m_candidates.data() + begin, end - begin};
}

void MeshContactList::appendCandidates(std::int32_t g, std::vector<MeshCandidate>& out) const {
    for (const std::int32_t t : candidates(g))
        out.push_back({m_keys[std::size_t(g)], t, m_clearance[std::size_t(g)]});
}

std::int32_t MeshContactList::chunkEnd(std::int32_t c) const {
    return std::min((c + 1) * kGroupsPerChunk, groupCount());
}

void MeshContactList::beginStep() {
    for (Chunk& chunk : m_chunks) {
        std::swap(chunk.current, chunk.previous);
        chunk.current.clear();
        chunk.vertices = {0, -1};
    }
    std::swap(m_end, m_previousEnd);
}

std::size_t MeshContactList::contactCount() const {
    std::size_t n = 0;
    for (const Chunk& chunk : m_chunks)
        n += chunk.current.size();
    return n;
}

void MeshContactList::countTouching(std::size_t& n, Real& forceSum) const {
    for (const Chunk& chunk : m_chunks)
        for (const MeshWallContact& c : chunk.current) {
            ++n;
            forceSum += std::hypot(c.output.normalForce, c.history.shearForce.norm());
        }
}

} // namespace abrade
