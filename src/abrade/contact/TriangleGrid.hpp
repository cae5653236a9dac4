#pragma once
/// Broad phase against a triangle mesh: a uniform cell grid over triangle bounding spheres.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace abrade {

/// The triangles of one mesh, sorted by the cell of their bounding-sphere centre (centroid
/// and largest corner distance). A query looks at the cells within reach plus the largest
/// bounding radius, so each triangle is in one cell and is met at most once. Coordinates
/// outside the grid are clamped into its border cells, as in BodyGrid. Built from the vertex
/// positions of the moment; rebuild it after the vertices move.
class TriangleGrid {
public:
    /// Sorts the triangles of `mesh` (current vertex positions) into cells.
    void build(const TriangleMesh& mesh);

    /// Appends to `out` every triangle whose bounding sphere comes closer than `reach` (m) to
    /// `centre`, i.e. |centre − c_t| < reach + ρ_t: a superset of the triangles within
    /// `reach`. The order (by cell, then triangle id) depends only on the mesh and the query.
    void query(const Vec3& centre, Real reach, std::vector<std::int32_t>& out) const;

    /// Centre of the bounding sphere of triangle t (its centroid), m.
    const Vec3& boundCentre(std::int32_t t) const { return m_centres[std::size_t(t)]; }
    /// Radius of the bounding sphere of triangle t, m.
    Real boundRadius(std::int32_t t) const { return m_radii[std::size_t(t)]; }
    /// Unit normal of triangle t (zero for a degenerate triangle). |n·(x − c_t)| is the
    /// distance from x to the triangle's plane: a lower bound of the distance to the
    /// triangle, cheaper than the closest point (0 for a degenerate triangle).
    const Vec3& planeNormal(std::int32_t t) const { return m_normals[std::size_t(t)]; }
    /// The side planes of triangle t: for each edge k (corners k to k + 1), the unit normal
    /// m_k of the edge in the triangle's plane, pointing away from the triangle, and the
    /// triangle's extent h_k = max over its corners v of m_k·(v − c_t) (the edge's distance
    /// from the centroid). The triangle lies where m_k·(x − c_t) ≤ h_k for every k, so a point
    /// with m_k·(x − c_t) ≥ h_k + d for some k is at least d from it: with the plane distance,
    /// a lower bound that rejects the points beside the triangle, which its bounding sphere
    /// and plane let through. A zero normal for a degenerate triangle or edge, which then
    /// rejects nothing.
    struct SidePlanes {
        std::array<Vec3, 3> normal;
        std::array<Real, 3> distance;
    };
    const SidePlanes& sidePlanes(std::int32_t t) const { return m_sides[std::size_t(t)]; }

private:
    std::int32_t cellOf(Real x, int axis) const;

    std::vector<Vec3> m_centres;
    std::vector<Real> m_radii;
    std::vector<Vec3> m_normals; ///< unit normals (zero for a degenerate triangle)
    std::vector<SidePlanes> m_sides;
    Real m_maxRadius = 0;
    Vec3 m_lo = Vec3::Zero(), m_hi = Vec3::Zero(); ///< box of the bounding-sphere centres
    Real m_inverseCell = 0;
    std::int32_t m_dims[3] = {1, 1, 1};
    /// CSR: triangles of cell c are m_cellTriangles[m_cellStart[c] .. m_cellStart[c + 1]).
    std::vector<std::int32_t> m_cellStart;
    std::vector<std::int32_t> m_cellTriangles;
};

} // namespace abrade
