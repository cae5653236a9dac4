#include "abrade/io/StlWriter.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/AtomicFile.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

namespace abrade {

namespace {

// STL is little-endian whatever the host is.
void appendLittleEndian(std::string& out, std::uint32_t value, int bytes) {
    for (int i = 0; i < bytes; ++i)
        out.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

void appendFloat(std::string& out, Real value) {
    appendLittleEndian(out, std::bit_cast<std::uint32_t>(static_cast<float>(value)), 4);
}

void appendVector(std::string& out, const Vec3& v) {
    for (int k = 0; k < 3; ++k)
        appendFloat(out, v[k]);
}

} // namespace

std::string binaryStl(const TriangleMesh& mesh, std::string_view header) {
    if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
        throw InputError(fmt::format("STL: {} triangles; the format holds at most {}",
                                     mesh.triangles.size(),
                                     std::numeric_limits<std::uint32_t>::max()));
    }
    std::string out(80, '\0');
    std::copy_n(header.begin(), std::min<std::size_t>(80, header.size()), out.begin());
    out.reserve(84 + 50 * mesh.triangles.size());
    appendLittleEndian(out, static_cast<std::uint32_t>(mesh.triangles.size()), 4);
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
        const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
        const Vec3 cross = triangleCross(a, b, c);
        const Real norm = cross.norm();
        appendVector(out, norm > 0 ? Vec3(cross / norm) : Vec3::Zero());
        appendVector(out, a);
        appendVector(out, b);
        appendVector(out, c);
        appendLittleEndian(out, 0, 2);
    }
    return out;
}

void writeBinaryStl(const std::filesystem::path& path, const TriangleMesh& mesh,
                    std::string_view header) {
    writeFileAtomically(path, binaryStl(mesh, header));
}

} // namespace abrade
