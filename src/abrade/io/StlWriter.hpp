#pragma once
/// Binary STL output of a triangle mesh (for viewing stones in ParaView, MeshLab, Blender).

#include "abrade/shape/TriangleMesh.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace abrade {

/// The binary STL image of `mesh`: an 80-byte header (`header`, truncated or zero-padded),
/// the triangle count as a little-endian uint32, then per triangle its unit normal and three
/// corners as little-endian IEEE float32 (coordinates in the mesh's units, m) and a zero
/// uint16. The normal follows the right-hand rule on the corner order (zero for a degenerate
/// triangle). Throws InputError if the mesh has more than 2^32 − 1 triangles.
std::string binaryStl(const TriangleMesh& mesh, std::string_view header);

/// Writes binaryStl(mesh, header) to `path` atomically (AtomicFileWriter): the file is the
/// old one or the complete new one. Throws InputError naming the file if it cannot be written.
void writeBinaryStl(const std::filesystem::path& path, const TriangleMesh& mesh,
                    std::string_view header);

} // namespace abrade
