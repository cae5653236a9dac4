#pragma once
/// A sorted set of candidate contacts (pairs within the Verlet skin) with their history
/// and this step's results. Sphere–sphere and sphere–wall contacts use the same type.

#include "abrade/core/Types.hpp"
#include "abrade/law/HertzMindlin.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace abrade {

/// What one contact produced this step (besides its force, which goes straight to the
/// reduction buffers); read by statistics, the time-step estimate and the wear model.
struct ContactOutput {
    Real normalForce = 0; ///< F_n, N (0 when not touching)
    Real sliding = 0;     ///< S of this step, m
    Real overlap = 0;     ///< δ, m (0 when not touching)
};
static_assert(sizeof(ContactOutput) == 3 * sizeof(Real), "outputs are written as 3 plain numbers");

/// Key of a pair: first id in the high word, second in the low word; sorting by key
/// gives a deterministic order independent of how the pairs were found.
inline std::uint64_t pairKey(std::int32_t first, std::int32_t second) {
    return (std::uint64_t(std::uint32_t(first)) << 32) | std::uint32_t(second);
}
inline std::int32_t keyFirst(std::uint64_t key) {
    return std::int32_t(key >> 32);
}
inline std::int32_t keySecond(std::uint64_t key) {
    return std::int32_t(key & 0xffffffffu);
}

/// The histories of a set's contacts (ShearHistory), a column per component, so that the
/// contact laws' vectorised loops read and write them as contiguous lanes instead of copying
/// them in and out of lanes (docs/performance.md, session 32).
struct HistoryColumns {
    std::vector<Real> shearX, shearY, shearZ; ///< ShearHistory::shearForce, N
    std::vector<Real> slidingDistance;        ///< ShearHistory::slidingDistance, m
    std::vector<Real> frictionalWork;         ///< ShearHistory::frictionalWork, J

    std::size_t size() const { return shearX.size(); }
    /// Contact k's history, a copy: const, so that assigning to it is an error, not a no-op.
    const ShearHistory operator[](std::size_t k) const {
        return ShearHistory{Vec3(shearX[k], shearY[k], shearZ[k]), slidingDistance[k],
                            frictionalWork[k]};
    }
    void set(std::size_t k, const ShearHistory& h) {
        shearX[k] = h.shearForce.x(), shearY[k] = h.shearForce.y(), shearZ[k] = h.shearForce.z();
        slidingDistance[k] = h.slidingDistance, frictionalWork[k] = h.frictionalWork;
    }
    /// n contacts with no history.
    void assignEmpty(std::size_t n) {
        for (std::vector<Real>* column :
             {&shearX, &shearY, &shearZ, &slidingDistance, &frictionalWork})
            column->assign(n, 0);
    }
};

/// The outputs of a set's contacts (ContactOutput), a column per component, like HistoryColumns.
struct OutputColumns {
    std::vector<Real> normalForce, sliding, overlap; ///< as in ContactOutput

    std::size_t size() const { return normalForce.size(); }
    /// Contact k's output, a copy (const, like HistoryColumns').
    const ContactOutput operator[](std::size_t k) const {
        return ContactOutput{normalForce[k], sliding[k], overlap[k]};
    }
    void set(std::size_t k, const ContactOutput& o) {
        normalForce[k] = o.normalForce, sliding[k] = o.sliding, overlap[k] = o.overlap;
    }
    /// n contacts with no output (not touching).
    void assignEmpty(std::size_t n) {
        for (std::vector<Real>* column : {&normalForce, &sliding, &overlap})
            column->assign(n, 0);
    }
};

/// Candidate pairs, their history and outputs, all indexed alike.
struct ContactSet {
    std::vector<std::uint64_t> keys;  ///< sorted ascending
    std::vector<std::int32_t> first;  ///< keyFirst of each key (plain indices for the kernels)
    std::vector<std::int32_t> second; ///< keySecond of each key
    HistoryColumns history;
    OutputColumns output;

    std::size_t size() const { return keys.size(); }

    /// Called by rebuild() with the key and history of every pair it drops.
    using DroppedPair = std::function<void(std::uint64_t key, const ShearHistory& history)>;

    /// Replaces the pairs by `sortedKeys`, carrying the history and last output of every
    /// pair that was already present (a sorted merge); new pairs start with neither. Each
    /// pair that is not carried is handed to `dropped` (if set) before it is forgotten, so
    /// that the frictional work it has not yet given to the wear model is not lost.
    void rebuild(std::vector<std::uint64_t>&& sortedKeys, const DroppedPair& dropped = {});
};

} // namespace abrade
