#pragma once
/// A numbering of bodies that follows space. The engine's threads take the bodies, and the
/// pairs sorted by their first sphere, in ranges of ids; the spheres near the boundary of two
/// ranges are read by both threads every step, and their cache lines cross between the cores
/// twice a step (docs/performance.md, "A numbering that follows space"). Numbered along
/// `bisectionOrder`, each half of the ids is one half of the sample, cut where its section is
/// smallest, and so is each quarter within its half.

#include "abrade/core/Types.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

namespace abrade {

namespace spatial_order_detail {

/// Orders ids[first, last) in place: the median cut along the longest side, then each half.
inline void bisect(std::span<const Vec3> points, std::vector<std::int32_t>& ids, std::size_t first,
                   std::size_t last) {
    if (last - first < 2) return;
    Vec3 low = points[std::size_t(ids[first])], high = low;
    for (std::size_t k = first + 1; k < last; ++k) {
        low = low.cwiseMin(points[std::size_t(ids[k])]);
        high = high.cwiseMax(points[std::size_t(ids[k])]);
    }
    Eigen::Index axis = 0;
    (high - low).maxCoeff(&axis);
    const auto below = [&](std::int32_t a, std::int32_t b) {
        const Real pa = points[std::size_t(a)][axis], pb = points[std::size_t(b)][axis];
        return pa < pb || (pa == pb && a < b);
    };
    const std::size_t middle = first + (last - first) / 2;
    const auto begin = ids.begin();
    std::nth_element(begin + std::ptrdiff_t(first), begin + std::ptrdiff_t(middle),
                     begin + std::ptrdiff_t(last), below);
    bisect(points, ids, first, middle);
    bisect(points, ids, middle, last);
}

} // namespace spatial_order_detail

/// The order in which to number `points`: order[k] is the index of the point to number k.
/// The points are cut at the median along the longest side of their bounding box, the lower
/// half first, and each half is ordered the same way down to single points. Points of equal
/// coordinate along a cut are taken in index order, so the order depends on the points alone.
/// O(n log n). Inline: a source file of its own would reshuffle the unity batches of the
/// engine (CMakeLists.txt), whose step is faster with some of its sources together.
inline std::vector<std::int32_t> bisectionOrder(std::span<const Vec3> points) {
    std::vector<std::int32_t> ids(points.size());
    std::iota(ids.begin(), ids.end(), 0);
    spatial_order_detail::bisect(points, ids, 0, ids.size());
    return ids;
}

} // namespace abrade
