#pragma once
/// A triangulated cylinder like the paper's triaxial membrane (physics.md §7).

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

namespace abrade {

/// The open lateral surface of a cylinder of `radius` (m) about the z axis, z in
/// [0, height]: rows + 1 rings of `around` vertices (vertex ring·around + k at angle
/// 2πk/around), each quad split into two triangles, 2·around·rows triangles oriented with
/// the right-hand normal pointing outward. around = 48, rows = 45 gives the paper's 4320.
TriangleMesh cylinderMesh(Real radius, Real height, int around, int rows);

} // namespace abrade
