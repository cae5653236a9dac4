#include "abrade/shape/CylinderMesh.hpp"

#include <cmath>
#include <numbers>

namespace abrade {

TriangleMesh cylinderMesh(Real radius, Real height, int around, int rows) {
    TriangleMesh mesh;
    for (int ring = 0; ring <= rows; ++ring) {
        for (int k = 0; k < around; ++k) {
            const Real angle = 2 * std::numbers::pi * k / around;
            mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle),
                                       height * ring / rows);
        }
    }
    auto id = [&](int ring, int k) { return std::int32_t(ring * around + (k % around)); };
    for (int ring = 0; ring < rows; ++ring) {
        for (int k = 0; k < around; ++k) {
            // (k, ring) → (k + 1, ring) → (k + 1, ring + 1) runs counter-clockwise seen from
            // outside: the right-hand normal points outward.
            mesh.triangles.push_back({id(ring, k), id(ring, k + 1), id(ring + 1, k + 1)});
            mesh.triangles.push_back({id(ring, k), id(ring + 1, k + 1), id(ring + 1, k)});
        }
    }
    return mesh;
}

} // namespace abrade
