#include "abrade/contact/BodyGrid.hpp"

#include "abrade/contact/GridCellSize.hpp"

#include <algorithm>
#include <cmath>

namespace abrade {

std::int32_t BodyGrid::cellOf(const Vec3& x, int axis) const {
    const Real u = (x[axis] - m_origin[axis]) * m_inverseCell;
    // NaN and far-away coordinates land in the border cells (see the class comment).
    if (!(u > 0)) return 0;
    return std::min(std::int32_t(u), m_dims[axis] - 1);
}

void BodyGrid::build(std::span<const Vec3> centres, std::span<const Real> radii, Real margin) {
    m_centres = centres;
    m_radii = radii;
    m_margin = margin;
    const std::size_t n = centres.size();
    Vec3 lo = Vec3::Constant(0), hi = Vec3::Constant(0);
    Real maxRadius = 0;
    if (n > 0) {
        lo = hi = centres[0];
        for (std::size_t i = 0; i < n; ++i) {
            lo = lo.cwiseMin(centres[i]);
            hi = hi.cwiseMax(centres[i]);
            maxRadius = std::max(maxRadius, radii[i]);
        }
    }
    const Vec3 extent = (hi - lo).cwiseMax(Vec3::Zero());
    const Real cell = boundedCellSize(extent, 2 * maxRadius + margin, n);
    m_origin = lo;
    m_inverseCell = 1 / cell;
    for (int a = 0; a < 3; ++a)
        m_dims[a] = std::int32_t(std::floor(extent[a] / cell)) + 1;

    const std::size_t cells = std::size_t(m_dims[0]) * m_dims[1] * m_dims[2];
    m_cellStart.assign(cells + 1, 0);
    m_bodyCell.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x = centres[i];
        const std::int32_t c = (cellOf(x, 2) * m_dims[1] + cellOf(x, 1)) * m_dims[0] + cellOf(x, 0);
        m_bodyCell[i] = c;
        ++m_cellStart[c + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
        m_cellStart[c + 1] += m_cellStart[c];
    m_cellBodies.resize(n);
    std::vector<std::int32_t> fill(m_cellStart.begin(), m_cellStart.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        m_cellBodies[fill[m_bodyCell[i]]++] = std::int32_t(i);
}

} // namespace abrade
