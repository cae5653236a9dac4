#pragma once
/// Reading STL surface meshes (ASCII and binary) into an indexed TriangleMesh.

#include "abrade/core/Types.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace abrade {

/// STL corners closer than this fraction of the bounding-box diagonal of all corners are
/// welded into one vertex (exactly equal corners always are). 1e-7 is about one float32
/// rounding step at coordinates of the particle's size, so it merges a corner that two facets
/// store with different rounding, and is four orders of magnitude below any scan resolution,
/// so it never merges two corners that the surface means to keep apart.
inline constexpr Real kStlWeldRelativeTolerance = 1e-7;

/// Reads the STL file `path` (coordinates in the file's unit, taken as m) into a mesh whose
/// triangles share welded vertices (kStlWeldRelativeTolerance). The format is detected from
/// the content: binary when the size is 84 + 50 n bytes for the count n at byte 80, otherwise
/// ASCII when the file is text that begins with "solid", otherwise a binary file with a
/// defect. Triangle corners keep the file's order; facet normals are read but not used (the
/// orientation is the corner order, counter-clockwise seen from outside by the STL
/// convention). A triangle whose corners weld together is kept, so that checkClosedSolid can
/// report it. Throws InputError naming the file and the defect: unreadable or empty file,
/// truncated binary, a header count that does not match the size, bad ASCII syntax (with the
/// line), a NaN or infinite coordinate (with the line or the triangle index), no triangles.
TriangleMesh readStl(const std::filesystem::path& path);

/// As readStl(), on the file contents `bytes`; `sourceName` is the file name used in error
/// messages.
TriangleMesh parseStl(std::string_view bytes, const std::string& sourceName);

} // namespace abrade
