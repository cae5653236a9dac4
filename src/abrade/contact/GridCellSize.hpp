#pragma once
/// The cell size of a uniform grid over a box, kept to a few cells per item.

#include "abrade/core/Types.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace abrade {

/// The smallest cell edge ≥ `minimumCell` (grown by 25% steps) for which the grid over
/// `extent` has at most max(64, 4·items) cells: a sparse cloud gets wider cells instead
/// of an empty grid that fills memory.
inline Real boundedCellSize(const Vec3& extent, Real minimumCell, std::size_t items) {
    Real cell = std::max(minimumCell, Real(1e-12));
    const double maxCells = std::max<double>(64.0, 4.0 * double(items));
    auto cellsFor = [&](Real h) {
        double total = 1;
        for (int a = 0; a < 3; ++a)
            total *= std::floor(std::max<Real>(extent[a], 0) / h) + 1;
        return total;
    };
    while (cellsFor(cell) > maxCells)
        cell *= 1.25;
    return cell;
}

} // namespace abrade
