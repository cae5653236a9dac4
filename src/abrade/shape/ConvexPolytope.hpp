#pragma once
/// A convex polyhedron built as an intersection of half-spaces, for synthetic stone shapes.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <cstddef>
#include <vector>

namespace abrade {

/// A bounded convex polyhedron stored as its faces (planar polygons), each cut by further
/// half-spaces n·x ≤ d. A value type; the caller owns it and the meshes it makes.
class ConvexPolytope {
public:
    /// The axis-aligned box |x_k| ≤ halfExtents_k (m, all > 0; throws InputError otherwise).
    explicit ConvexPolytope(const Vec3& halfExtents);

    /// Keeps the part with normal·x ≤ offset (normal: any non-zero vector, offset in m along
    /// the unit normal). Returns false if the plane misses the polytope (nothing changes);
    /// throws InputError if the half-space holds no part of it, or if the normal is zero.
    bool cut(const Vec3& normal, Real offset);

    /// Number of faces.
    std::size_t faceCount() const { return m_faces.size(); }

    /// The surface as a closed, outward-oriented triangle mesh: each face is fanned from its
    /// centroid (one extra vertex per face), so no triangle joins three corners of a long
    /// thin face; shared corners are welded into one vertex.
    TriangleMesh triangulate() const;

private:
    // A face: unit outward normal and its corners, counter-clockwise seen from outside.
    struct Face {
        Vec3 normal;
        std::vector<Vec3> loop;
    };
    std::vector<Face> m_faces;
    // Points closer than this to a cutting plane count as on it, m.
    Real m_tolerance;
};

} // namespace abrade
