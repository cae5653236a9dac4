#pragma once
/// Broad phase at body level: a uniform cell grid over bounding spheres.

#include "abrade/core/Types.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace abrade {

/// Finds the pairs of bodies whose bounding spheres are closer than a margin (the Verlet
/// skin). Cells are at least as wide as the largest bounding diameter plus the margin, so
/// every such pair lies in neighbouring cells. Coordinates outside the grid are clamped
/// into its border cells, which keeps neighbours neighbours (clamping is non-expansive),
/// so a body that flies far away costs no memory.
class BodyGrid {
public:
    /// Sorts the bodies into cells. `centres` and `radii` must outlive the queries.
    void build(std::span<const Vec3> centres, std::span<const Real> radii, Real margin);

    /// Calls pair(i, j) with i < j for every pair within the margin (in no fixed order).
    /// Only bodies with i in [begin, end) are taken as the first member: threads split
    /// the work by ranges of i.
    template <class PairFn>
    void forEachPair(std::int32_t begin, std::int32_t end, PairFn&& pair) const;

private:
    std::int32_t cellOf(const Vec3& x, int axis) const;

    std::span<const Vec3> m_centres;
    std::span<const Real> m_radii;
    Real m_margin = 0;
    Vec3 m_origin = Vec3::Zero();
    Real m_inverseCell = 0;
    std::int32_t m_dims[3] = {1, 1, 1};
    std::vector<std::int32_t>
        m_cellStart; ///< CSR: bodies of cell c are m_cellBodies[start[c]..start[c+1])
    std::vector<std::int32_t> m_cellBodies;
    std::vector<std::int32_t> m_bodyCell;
};

template <class PairFn>
void BodyGrid::forEachPair(std::int32_t begin, std::int32_t end, PairFn&& pair) const {
    const std::int32_t nx = m_dims[0], ny = m_dims[1], nz = m_dims[2];
    for (std::int32_t i = begin; i < end; ++i) {
        const std::int32_t cell = m_bodyCell[i];
        const std::int32_t cx = cell % nx, cy = (cell / nx) % ny, cz = cell / (nx * ny);
        const Vec3& xi = m_centres[i];
        const Real ri = m_radii[i] + m_margin;
        for (std::int32_t z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
            for (std::int32_t y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y)
                for (std::int32_t x = std::max(cx - 1, 0); x <= std::min(cx + 1, nx - 1); ++x) {
                    const std::int32_t c = (z * ny + y) * nx + x;
                    for (std::int32_t k = m_cellStart[c]; k < m_cellStart[c + 1]; ++k) {
                        const std::int32_t j = m_cellBodies[k];
                        if (j <= i) continue;
                        const Real reach = ri + m_radii[j];
                        if ((m_centres[j] - xi).squaredNorm() < reach * reach) pair(i, j);
                    }
                }
    }
}

} // namespace abrade
