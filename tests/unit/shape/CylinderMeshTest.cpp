/// The triangulated cylinder of the triaxial membrane.

#include "abrade/shape/CylinderMesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace abrade {
namespace cylinder_mesh_test {

TEST(CylinderMesh, PaperMembraneHas4320OutwardFacetsOnTheCylinder) {
    const Real radius = 0.15, height = 0.45;
    const TriangleMesh m = cylinderMesh(radius, height, 48, 45);
    EXPECT_EQ(m.triangles.size(), 4320u);
    EXPECT_EQ(m.vertices.size(), 46u * 48u);
    for (const Vec3& v : m.vertices) {
        EXPECT_NEAR(std::hypot(v.x(), v.y()), radius, 1e-15);
        EXPECT_GE(v.z(), 0);
        EXPECT_LE(v.z(), height + 1e-15);
    }
    for (const auto& t : m.triangles) {
        const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
        const Vec3 normal = (b - a).cross(c - a);
        const Vec3 centre = (a + b + c) / 3;
        EXPECT_GT(normal.dot(Vec3(centre.x(), centre.y(), 0)), 0); // right-hand normal points out
    }
}

} // namespace cylinder_mesh_test
} // namespace abrade
