#pragma once
/// VTK XML UnstructuredGrid (.vtu) files for ParaView: the spheres of a frame and the
/// triangles of the walls (membrane, platens). Data are inline binary (base64, UInt64 size
/// headers, little-endian), Float64 and Int32 as in memory; each file is written atomically.

#include "abrade/core/Types.hpp"
#include "abrade/io/PvdSeries.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace abrade {

/// The spheres of one frame, viewed (not owned) from the stores. All spans have the same
/// length, one entry per sphere.
struct SphereFrame {
    /// Sphere centres (m).
    std::span<const Vec3> centres;
    /// Sphere radii (m).
    std::span<const Real> radii;
    /// The body (clump) each sphere belongs to.
    std::span<const std::int32_t> bodyIds;
    /// Sphere velocities (m/s).
    std::span<const Vec3> velocities;
    /// Further per-sphere arrays, by name (unique, not radius/body_id/velocity).
    std::vector<std::pair<std::string, std::span<const Real>>> extraScalars;
};

/// Writes `frame` as points with one VTK_VERTEX cell each and PointData arrays radius,
/// body_id, velocity and the extras (ParaView: Glyph filter, Sphere, scale by radius).
/// Throws std::invalid_argument for spans of different lengths or bad names, InputError if
/// the file cannot be written.
void writeSpheresVtu(const std::filesystem::path& path, const SphereFrame& frame);

/// A triangle surface, viewed (not owned) from the boundary objects.
struct TriangleSoup {
    /// Vertex positions (m).
    std::span<const Vec3> vertices;
    /// Vertex indices of each triangle, into `vertices`.
    std::span<const std::array<std::int32_t, 3>> triangles;
    /// The wall each triangle belongs to; one per triangle.
    std::span<const std::int32_t> wallIds;
};

/// Writes `soup` as VTK_TRIANGLE cells with CellData wall_id. Throws std::invalid_argument
/// for a vertex index out of range or a wallIds length different from the triangles',
/// InputError if the file cannot be written.
void writeTrianglesVtu(const std::filesystem::path& path, const TriangleSoup& soup);

} // namespace abrade
