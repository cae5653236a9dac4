#pragma once
/// Closed test solids (icosphere, ellipsoid, subdivided box, a rough stone) and STL writers
/// written independently of abrade's reader, for the mesh, STL and clump-fitting tests.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace abrade::test {

/// A sphere of `radius` about `centre` triangulated as an icosahedron whose triangles are
/// split into four `levels` times, new vertices pushed onto the sphere: 10 * 4^levels + 2
/// vertices, outward orientation.
TriangleMesh icosphere(Real radius, int levels, const Vec3& centre = Vec3::Zero());

/// icosphere(1, levels) with x, y, z scaled by the semi-axes, then rotated and shifted:
/// vertices on the ellipsoid rotation * diag(semiAxes) * unit + shift.
TriangleMesh ellipsoid(const Vec3& semiAxes, int levels, const Mat3& rotation = Mat3::Identity(),
                       const Vec3& shift = Vec3::Zero());

/// The box [lo, hi], each face a grid of cells x cells squares (two triangles each), vertices
/// shared between faces: 6 cells^2 + 2 vertices, outward orientation.
TriangleMesh subdividedBox(const Vec3& lo, const Vec3& hi, int cells);

/// A rough, elongated stone: icosphere(1, levels) scaled to semi-axes (a, b, c), each vertex
/// moved radially by a smooth random relief of relative amplitude `relief` from `seed`.
TriangleMesh roughStone(const Vec3& semiAxes, int levels, Real relief, std::uint64_t seed);

/// The mesh with every vertex mapped to rotation * x + shift.
TriangleMesh moved(const TriangleMesh& mesh, const Mat3& rotation, const Vec3& shift);

/// The mesh with every triangle's corner order reversed (inward orientation).
TriangleMesh reversed(const TriangleMesh& mesh);

/// A fixed rotation about an axis aligned with no coordinate axis.
Mat3 tiltedRotation();

/// Writes `mesh` as an ASCII STL (one facet per triangle, %.17g coordinates; the facet
/// normal is written as 0 0 0, which readers ignore).
void writeAsciiStl(const std::filesystem::path& path, const TriangleMesh& mesh);

/// The bytes of `mesh` as a binary STL: the 80-byte header (starting with `header`, padded
/// with spaces), the count, one 50-byte record per triangle (float32 coordinates).
std::string binaryStlBytes(const TriangleMesh& mesh, std::string_view header = "binary test");

/// Writes `bytes` to `path` as they are.
void writeBytes(const std::filesystem::path& path, std::string_view bytes);

/// An empty directory for one test, under the build tree.
std::filesystem::path scratchDirectory(std::string_view name);

} // namespace abrade::test
