// The bisection numbering: a permutation, cut at the median along the longest side at every
// level, fixed by the points alone.

#include "abrade/core/SpatialOrder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace abrade {
namespace spatial_order_test {

/// The points of an nx × ny × nz lattice of spacing 1, numbered z-layer by z-layer, each
/// nudged by less than 1e-3 (97 different nudges in turn), so that sides of equal length in the
/// lattice differ a little, as in a real packing.
std::vector<Vec3> lattice(int nx, int ny, int nz) {
    std::vector<Vec3> points;
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x) {
                const Real nudge = 1e-3 * Real(points.size() % 97) / 97;
                points.emplace_back(x + nudge, y + 0.5 * nudge, z + 0.25 * nudge);
            }
    return points;
}

/// The bounding box of points[order[k]] for k in [first, last).
std::pair<Vec3, Vec3> boxOf(const std::vector<Vec3>& points, const std::vector<std::int32_t>& order,
                            std::size_t first, std::size_t last) {
    Vec3 low = points[std::size_t(order[first])], high = low;
    for (std::size_t k = first; k < last; ++k) {
        low = low.cwiseMin(points[std::size_t(order[k])]);
        high = high.cwiseMax(points[std::size_t(order[k])]);
    }
    return {low, high};
}

TEST(SpatialOrder, IsAPermutation) {
    const std::vector<Vec3> points = lattice(7, 5, 3);
    std::vector<std::int32_t> order = bisectionOrder(points);
    ASSERT_EQ(order.size(), points.size());
    std::sort(order.begin(), order.end());
    std::vector<std::int32_t> ids(points.size());
    std::iota(ids.begin(), ids.end(), 0);
    EXPECT_EQ(order, ids);
    EXPECT_TRUE(bisectionOrder({}).empty());
    EXPECT_EQ(bisectionOrder(std::vector<Vec3>{Vec3(1, 2, 3)}), std::vector<std::int32_t>{0});
}

TEST(SpatialOrder, CutsEachRangeAcrossItsLongestSide) {
    // 16 × 8 × 4 points numbered in z-layers, like a settled packing: the first cut is across
    // x (the halves x < 8 and x ≥ 8, whose boundary is 8 × 4 points, not the 16 × 8 of a cut
    // across z), then across x or y (8 × 8 × 4, whichever the nudges make longer), and so on:
    // at every level each range of ids lies wholly on one side of its sibling.
    const std::vector<Vec3> points = lattice(16, 8, 4);
    const std::vector<std::int32_t> order = bisectionOrder(points);
    const auto [lowA, highA] = boxOf(points, order, 0, 256);
    const auto [lowB, highB] = boxOf(points, order, 256, 512);
    EXPECT_LT(highA.x(), 8.0);
    EXPECT_GE(lowB.x(), 8.0);
    EXPECT_LT(highA.x() - lowA.x(), 8.0);
    for (std::size_t size = 256; size >= 2; size /= 2)
        for (std::size_t first = 0; first < points.size(); first += size) {
            const auto [low, high] = boxOf(points, order, first, first + size);
            Eigen::Index axis = 0;
            (high - low).maxCoeff(&axis);
            const auto lower = boxOf(points, order, first, first + size / 2);
            const auto upper = boxOf(points, order, first + size / 2, first + size);
            EXPECT_LT(lower.second[axis], upper.first[axis])
                << "ids [" << first << ", " << first + size << ") along axis " << axis;
        }
}

TEST(SpatialOrder, HalvesMeetOnTheSmallestSection) {
    // 16 × 8 × 4 points: the pairs of lattice neighbours with one point in each half of the
    // ids are the 8 × 4 of a cut across x; numbered in z-layers (the input's order), the
    // halves met on a whole 16 × 8 layer.
    const std::vector<Vec3> points = lattice(16, 8, 4);
    const std::vector<std::int32_t> order = bisectionOrder(points);
    const auto splitNeighbours = [&](const std::vector<std::int32_t>& numbering) {
        std::vector<std::size_t> half(points.size());
        for (std::size_t k = 0; k < numbering.size(); ++k)
            half[std::size_t(numbering[k])] = 2 * k / numbering.size();
        int split = 0;
        for (std::size_t a = 0; a < points.size(); ++a)
            for (std::size_t b = a + 1; b < points.size(); ++b)
                if ((points[a] - points[b]).norm() < 1.01 && half[a] != half[b]) ++split;
        return split;
    };
    std::vector<std::int32_t> layers(points.size());
    std::iota(layers.begin(), layers.end(), 0);
    EXPECT_EQ(splitNeighbours(layers), 16 * 8);
    EXPECT_EQ(splitNeighbours(order), 8 * 4);
}

TEST(SpatialOrder, EveryBlockOfEightIdsIsACellOfTheLattice) {
    // A 16^3 lattice: ids 8m to 8m + 7 are the corners of one unit cell, for every m.
    const std::vector<Vec3> points = lattice(16, 16, 16);
    const std::vector<std::int32_t> order = bisectionOrder(points);
    for (std::size_t first = 0; first < order.size(); first += 8) {
        const auto [low, high] = boxOf(points, order, first, first + 8);
        EXPECT_LT((high - low).maxCoeff(), 1.01) << "ids from " << first;
    }
}

TEST(SpatialOrder, EqualCoordinatesAreTakenInIndexOrder) {
    // Four points at one place and four at another: the order is fixed by the indices, so
    // it is the same whatever the standard library's selection does with ties.
    const std::vector<Vec3> points = {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0),
                                      Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0)};
    EXPECT_EQ(bisectionOrder(points), (std::vector<std::int32_t>{1, 3, 5, 7, 0, 2, 4, 6}));
}

} // namespace spatial_order_test
} // namespace abrade
