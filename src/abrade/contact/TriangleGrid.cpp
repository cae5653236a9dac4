#include "abrade/contact/TriangleGrid.hpp"

#include "abrade/contact/GridCellSize.hpp"

#include <algorithm>
#include <cmath>

namespace abrade {

std::int32_t TriangleGrid::cellOf(Real x, int axis) const {
    const Real u = (x - m_lo[axis]) * m_inverseCell;
    // NaN and far-away coordinates land in the border cells (see the class comment).
    if (!(u > 0)) return 0;
    return std::min(std::int32_t(u), m_dims[axis] - 1);
}

void TriangleGrid::build(const TriangleMesh& mesh) {
    const std::size_t n = mesh.triangles.size();
    m_centres.resize(n);
    m_radii.resize(n);
    m_normals.resize(n);
    m_sides.resize(n);
    m_maxRadius = 0;
    for (std::size_t t = 0; t < n; ++t) {
        const auto& tri = mesh.triangles[t];
        const Vec3& a = mesh.vertices[std::size_t(tri[0])];
        const Vec3& b = mesh.vertices[std::size_t(tri[1])];
        const Vec3& c = mesh.vertices[std::size_t(tri[2])];
        const Vec3 centre = (a + b + c) / 3;
        const Real radius = std::sqrt(std::max(
            {(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()}));
        const Vec3 cross = triangleCross(a, b, c);
        const Real area2 = cross.norm();
        const Vec3 normal = area2 > 0 ? Vec3(cross / area2) : Vec3::Zero();
        m_normals[t] = normal;
        const std::array<const Vec3*, 3> corner{&a, &b, &c};
        for (std::size_t k = 0; k < 3; ++k) {
            // The edge turned a quarter about the right-hand normal points away from the
            // triangle; its length is the edge's.
            const Vec3& start = *corner[k];
            const Vec3 edge = *corner[(k + 1) % 3] - start;
            const Real length = edge.norm();
            const Vec3 side = length > 0 ? Vec3(edge.cross(normal) / length) : Vec3::Zero();
            m_sides[t].normal[k] = side;
            // The triangle's extent along the side normal: the largest over its corners,
            // so the bound holds even where roundoff tilts the normal of a sliver.
            m_sides[t].distance[k] =
                std::max({side.dot(a - centre), side.dot(b - centre), side.dot(c - centre)});
        }
        m_centres[t] = centre;
        m_radii[t] = radius;
        m_maxRadius = std::max(m_maxRadius, radius);
    }
    m_lo = m_hi = n > 0 ? m_centres[0] : Vec3::Zero();
    for (const Vec3& c : m_centres) {
        m_lo = m_lo.cwiseMin(c);
        m_hi = m_hi.cwiseMax(c);
    }
    // Cells about one triangle wide; a mesh of few, spread-out triangles (or a sheet much
    // wider than its triangles in all three directions) gets wider cells, at most a few per
    // triangle.
    const Vec3 extent = m_hi - m_lo;
    const Real cell = boundedCellSize(extent, 2 * m_maxRadius, n);
    m_inverseCell = 1 / cell;
    for (int a = 0; a < 3; ++a)
        m_dims[a] = std::int32_t(std::floor(extent[a] / cell)) + 1;

    const std::size_t cells = std::size_t(m_dims[0]) * m_dims[1] * m_dims[2];
    m_cellStart.assign(cells + 1, 0);
    std::vector<std::int32_t> cellOfTriangle(n);
    for (std::size_t t = 0; t < n; ++t) {
        const Vec3& x = m_centres[t];
        const std::int32_t c =
            (cellOf(x.z(), 2) * m_dims[1] + cellOf(x.y(), 1)) * m_dims[0] + cellOf(x.x(), 0);
        cellOfTriangle[t] = c;
        ++m_cellStart[std::size_t(c) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
        m_cellStart[c + 1] += m_cellStart[c];
    m_cellTriangles.resize(n);
    std::vector<std::int32_t> fill(m_cellStart.begin(), m_cellStart.end() - 1);
    for (std::size_t t = 0; t < n; ++t)
        m_cellTriangles[std::size_t(fill[std::size_t(cellOfTriangle[t])]++)] = std::int32_t(t);
}

void TriangleGrid::query(const Vec3& centre, Real reach, std::vector<std::int32_t>& out) const {
    if (m_centres.empty()) return;
    // A bounding-sphere centre within reach + ρ_t ≤ reach + ρ_max of `centre` lies in this box.
    const Real margin = reach + m_maxRadius;
    const Vec3 lo = centre - Vec3::Constant(margin), hi = centre + Vec3::Constant(margin);
    if ((lo.array() > m_hi.array()).any() || (hi.array() < m_lo.array()).any()) return;
    const std::int32_t x0 = cellOf(lo.x(), 0), x1 = cellOf(hi.x(), 0);
    const std::int32_t y0 = cellOf(lo.y(), 1), y1 = cellOf(hi.y(), 1);
    const std::int32_t z0 = cellOf(lo.z(), 2), z1 = cellOf(hi.z(), 2);
    for (std::int32_t z = z0; z <= z1; ++z)
        for (std::int32_t y = y0; y <= y1; ++y)
            for (std::int32_t x = x0; x <= x1; ++x) {
                const std::size_t c = std::size_t((z * m_dims[1] + y) * m_dims[0] + x);
                for (std::int32_t k = m_cellStart[c]; k < m_cellStart[c + 1]; ++k) {
                    const std::int32_t t = m_cellTriangles[std::size_t(k)];
                    const Real r = reach + m_radii[std::size_t(t)];
                    if ((m_centres[std::size_t(t)] - centre).squaredNorm() < r * r)
                        out.push_back(t);
                }
            }
}

} // namespace abrade
