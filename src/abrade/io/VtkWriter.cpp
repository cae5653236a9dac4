#include "abrade/io/VtkWriter.hpp"

#include "abrade/io/AtomicFile.hpp"
#include "abrade/io/Base64.hpp"
#include "abrade/io/XmlEscape.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fmt/format.h>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string_view>

namespace abrade {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the .vtu files declare byte_order=\"LittleEndian\" and hold raw memory");
static_assert(sizeof(Vec3) == 3 * sizeof(Real), "a span of Vec3 must be 3 packed doubles");

// Cell type numbers of VTK's vtkCellType.h.
constexpr std::uint8_t kVtkVertex = 1;
constexpr std::uint8_t kVtkTriangle = 5;

constexpr std::string_view kArrayIndent = "        ";

/// One binary inline DataArray. VTK reads an uncompressed block as one base64 stream of the
/// UInt64 byte count followed by the bytes, so both are encoded together.
void writeDataArray(std::ostream& os, std::string_view type, std::string_view name, int components,
                    std::span<const std::byte> bytes) {
    std::vector<std::byte> payload(sizeof(std::uint64_t) + bytes.size());
    const std::uint64_t byteCount = bytes.size();
    std::memcpy(payload.data(), &byteCount, sizeof byteCount);
    if (!bytes.empty()) {
        std::memcpy(payload.data() + sizeof byteCount, bytes.data(), bytes.size());
    }
    os << kArrayIndent << "<DataArray type=\"" << type << '"';
    if (!name.empty()) os << " Name=\"" << escapeXmlAttribute(name) << '"';
    if (components > 1) os << " NumberOfComponents=\"" << components << '"';
    os << " format=\"binary\">\n" << kArrayIndent << "  " << encodeBase64(payload) << '\n';
    os << kArrayIndent << "</DataArray>\n";
}

template <class T>
void writeDataArray(std::ostream& os, std::string_view type, std::string_view name, int components,
                    std::span<const T> values) {
    writeDataArray(os, type, name, components, std::as_bytes(values));
}

void writeHead(std::ostream& os, std::size_t pointCount, std::size_t cellCount) {
    os << "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt64\">\n"
          "  <UnstructuredGrid>\n"
       << "    <Piece NumberOfPoints=\"" << pointCount << "\" NumberOfCells=\"" << cellCount
       << "\">\n";
}

void writeTail(std::ostream& os) {
    os << "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

void writePoints(std::ostream& os, std::span<const Vec3> points) {
    os << "      <Points>\n";
    writeDataArray(os, "Float64", "Points", 3, points);
    os << "      </Points>\n";
}

/// Cells of one type with `nodesPerCell` nodes each; `connectivity` lists their nodes.
/// VTK's XML offsets are the end of each cell in the connectivity array.
void writeCells(std::ostream& os, std::span<const std::int64_t> connectivity,
                std::size_t nodesPerCell, std::uint8_t cellType) {
    const std::size_t cellCount = connectivity.size() / nodesPerCell;
    std::vector<std::int64_t> offsets(cellCount);
    for (std::size_t c = 0; c < cellCount; ++c) {
        offsets[c] = static_cast<std::int64_t>((c + 1) * nodesPerCell);
    }
    const std::vector<std::uint8_t> types(cellCount, cellType);
    os << "      <Cells>\n";
    writeDataArray(os, "Int64", "connectivity", 1, connectivity);
    writeDataArray(os, "Int64", "offsets", 1, std::span<const std::int64_t>(offsets));
    writeDataArray(os, "UInt8", "types", 1, std::span<const std::uint8_t>(types));
    os << "      </Cells>\n";
}

void checkSphereFrame(const std::filesystem::path& path, const SphereFrame& frame) {
    const std::size_t n = frame.centres.size();
    auto require = [&](std::size_t size, std::string_view name) {
        if (size != n) {
            throw std::invalid_argument(fmt::format("'{}': {} has {} entries for {} spheres",
                                                    path.string(), name, size, n));
        }
    };
    require(frame.radii.size(), "radius");
    require(frame.bodyIds.size(), "body_id");
    require(frame.velocities.size(), "velocity");
    std::set<std::string_view> names = {"radius", "body_id", "velocity"};
    for (const auto& [name, values] : frame.extraScalars) {
        if (name.empty() || !names.insert(name).second) {
            throw std::invalid_argument(fmt::format(
                "'{}': per-sphere array name '{}' is empty or used twice", path.string(), name));
        }
        require(values.size(), name);
    }
}

} // namespace

void writeSpheresVtu(const std::filesystem::path& path, const SphereFrame& frame) {
    checkSphereFrame(path, frame);
    const std::size_t n = frame.centres.size();
    std::vector<std::int64_t> connectivity(n);
    for (std::size_t i = 0; i < n; ++i)
        connectivity[i] = static_cast<std::int64_t>(i);

    AtomicFileWriter writer(path);
    std::ostream& os = writer.stream();
    writeHead(os, n, n);
    os << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    writeDataArray(os, "Float64", "radius", 1, frame.radii);
    writeDataArray(os, "Int32", "body_id", 1, frame.bodyIds);
    writeDataArray(os, "Float64", "velocity", 3, frame.velocities);
    for (const auto& [name, values] : frame.extraScalars) {
        writeDataArray(os, "Float64", name, 1, values);
    }
    os << "      </PointData>\n";
    writePoints(os, frame.centres);
    writeCells(os, connectivity, 1, kVtkVertex);
    writeTail(os);
    writer.commit();
}

void writeTrianglesVtu(const std::filesystem::path& path, const TriangleSoup& soup) {
    if (soup.wallIds.size() != soup.triangles.size()) {
        throw std::invalid_argument(fmt::format("'{}': {} wall ids for {} triangles", path.string(),
                                                soup.wallIds.size(), soup.triangles.size()));
    }
    const auto vertexCount = static_cast<std::int64_t>(soup.vertices.size());
    std::vector<std::int64_t> connectivity;
    connectivity.reserve(3 * soup.triangles.size());
    for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
        for (const std::int32_t vertex : soup.triangles[t]) {
            if (vertex < 0 || vertex >= vertexCount) {
                throw std::invalid_argument(
                    fmt::format("'{}': triangle {} refers to vertex {} of {}", path.string(), t,
                                vertex, vertexCount));
            }
            connectivity.push_back(vertex);
        }
    }

    AtomicFileWriter writer(path);
    std::ostream& os = writer.stream();
    writeHead(os, soup.vertices.size(), soup.triangles.size());
    os << "      <CellData Scalars=\"wall_id\">\n";
    writeDataArray(os, "Int32", "wall_id", 1, soup.wallIds);
    os << "      </CellData>\n";
    writePoints(os, soup.vertices);
    writeCells(os, connectivity, 3, kVtkTriangle);
    writeTail(os);
    writer.commit();
}

} // namespace abrade
