#include "abrade/io/StlReader.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <vector>

namespace abrade {
namespace {

// Binary STL layout: an 80-byte header, a little-endian uint32 triangle count, then per
// triangle 12 little-endian float32 (normal, three corners) and a uint16 attribute count.
constexpr std::size_t kBinaryHeaderBytes = 84;
constexpr std::size_t kBinaryCountOffset = 80;
constexpr std::size_t kBinaryTriangleBytes = 50;

[[noreturn]] void fail(std::string_view source, std::string_view what) {
    throw InputError(fmt::format("{}: {}", source, what));
}

std::string readAllBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        fail(path.string(), fmt::format("cannot open: {}", std::generic_category().message(errno)));
    }
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) fail(path.string(), "read error");
    return bytes;
}

std::uint32_t littleEndianU32(const char* p) {
    const auto* u = reinterpret_cast<const unsigned char*>(p);
    return std::uint32_t(u[0]) | std::uint32_t(u[1]) << 8 | std::uint32_t(u[2]) << 16 |
           std::uint32_t(u[3]) << 24;
}

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

/// True if the first word of `bytes` is "solid" and no byte is a control character other
/// than white space: float32 data (binary) almost surely contains such bytes.
bool looksLikeAsciiStl(std::string_view bytes) {
    const std::size_t first = std::find_if_not(bytes.begin(), bytes.end(), isSpace) - bytes.begin();
    const std::string_view word = bytes.substr(first, 5);
    if (!equalsIgnoringCase(word, "solid")) return false;
    if (first + 5 < bytes.size() && !isSpace(bytes[first + 5])) return false;
    return std::none_of(bytes.begin(), bytes.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return (u < 0x20 && !isSpace(c)) || u == 0x7f;
    });
}

/// Corners of all triangles, three per triangle, before welding.
using Corners = std::vector<Vec3>;

Corners readBinary(std::string_view source, std::string_view bytes) {
    if (bytes.size() < kBinaryHeaderBytes) {
        fail(source, fmt::format("truncated binary STL: {} bytes, shorter than the {}-byte "
                                 "header (and not an ASCII STL beginning with 'solid')",
                                 bytes.size(), kBinaryHeaderBytes));
    }
    const std::uint64_t count = littleEndianU32(bytes.data() + kBinaryCountOffset);
    const std::uint64_t expected = kBinaryHeaderBytes + kBinaryTriangleBytes * count;
    const std::uint64_t body = bytes.size() - kBinaryHeaderBytes;
    const std::uint64_t whole = body / kBinaryTriangleBytes;
    if (bytes.size() != expected) {
        if (body % kBinaryTriangleBytes != 0 && bytes.size() < expected) {
            fail(source, fmt::format("truncated binary STL: the header says {} triangles "
                                     "({} bytes), the file has {} bytes and ends inside "
                                     "triangle {}",
                                     count, expected, bytes.size(), whole));
        }
        if (body % kBinaryTriangleBytes != 0) {
            fail(source, fmt::format("binary STL of {} bytes: expected 84 + 50 n bytes; the "
                                     "header says n = {} ({} bytes)",
                                     bytes.size(), count, expected));
        }
        fail(source, fmt::format("wrong triangle count in the binary STL header: it says {} "
                                 "triangles, the file size ({} bytes = 84 + 50 x {}) holds {}{}",
                                 count, bytes.size(), whole, whole,
                                 whole < count ? " (or the file is truncated)" : ""));
    }
    if (count == 0) fail(source, "binary STL with no triangles: expected at least one");

    Corners corners;
    corners.reserve(3 * count);
    for (std::uint64_t t = 0; t < count; ++t) {
        // Skip the facet normal (12 bytes): the orientation is the corner order.
        const char* record = bytes.data() + kBinaryHeaderBytes + kBinaryTriangleBytes * t + 12;
        for (int k = 0; k < 3; ++k) {
            Vec3 p;
            for (int a = 0; a < 3; ++a) {
                const std::uint32_t raw = littleEndianU32(record + 12 * k + 4 * a);
                p[a] = static_cast<Real>(std::bit_cast<float>(raw));
            }
            if (!p.allFinite()) {
                fail(source, fmt::format("triangle {} (counting from 0), corner {}: coordinates "
                                         "({}, {}, {}) are not finite",
                                         t, k, p.x(), p.y(), p.z()));
            }
            corners.push_back(p);
        }
    }
    return corners;
}

/// Whitespace-separated tokens of an ASCII STL with their line numbers.
class Tokenizer {
public:
    Tokenizer(std::string_view source, std::string_view text) : m_source(source), m_text(text) {}

    /// The next token, or an empty view at the end of the text.
    std::string_view next() {
        skipSpace();
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && !isSpace(m_text[m_pos]))
            ++m_pos;
        // At the end of the text, errors name the line of the last token.
        if (m_pos > start) m_tokenLine = m_line;
        return m_text.substr(start, m_pos - start);
    }

    /// Skips the rest of the current line (the name after 'solid' / 'endsolid').
    void skipLine() {
        while (m_pos < m_text.size() && m_text[m_pos] != '\n')
            ++m_pos;
    }

    bool atEnd() {
        skipSpace();
        return m_pos >= m_text.size();
    }

    /// Line of the token last returned by next().
    long line() const { return m_tokenLine; }

    [[noreturn]] void fail(std::string_view what) const {
        throw InputError(fmt::format("{}:{}: {}", m_source, m_tokenLine, what));
    }

    void expect(std::string_view keyword, std::string_view context) {
        const std::string_view token = next();
        if (!equalsIgnoringCase(token, keyword)) {
            fail(fmt::format("expected '{}' {}, found {}", keyword, context, quoted(token)));
        }
    }

    /// The next token as a number (NaN and infinities included; the caller decides).
    Real number(std::string_view what) {
        std::string_view token = next();
        std::string_view digits = token;
        if (digits.size() > 1 && digits.front() == '+') digits.remove_prefix(1);
        Real value = 0;
        const auto [end, error] =
            std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (digits.empty() || error != std::errc() || end != digits.data() + digits.size()) {
            fail(fmt::format("expected a number ({}), found {}", what, quoted(token)));
        }
        return value;
    }

    static std::string quoted(std::string_view token) {
        return token.empty() ? std::string("the end of the file") : fmt::format("'{}'", token);
    }

private:
    void skipSpace() {
        while (m_pos < m_text.size() && isSpace(m_text[m_pos])) {
            if (m_text[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
    }

    std::string_view m_source;
    std::string_view m_text;
    std::size_t m_pos = 0;
    long m_line = 1;
    long m_tokenLine = 1;
};

/// Grammar: one or more of
///   solid [name] { facet normal n n n  outer loop  (vertex x y z){3}  endloop  endfacet }
///   endsolid [name]
/// Keywords are matched ignoring case (some exporters write upper case).
Corners readAscii(std::string_view source, std::string_view text) {
    Tokenizer tokens(source, text);
    Corners corners;
    while (!tokens.atEnd()) {
        tokens.expect("solid", "to begin a solid");
        const long solidLine = tokens.line();
        tokens.skipLine();
        while (true) {
            const std::string_view token = tokens.next();
            if (token.empty()) {
                tokens.fail(fmt::format("the file ends inside the solid begun on line {}: "
                                        "expected 'endsolid'",
                                        solidLine));
            }
            if (equalsIgnoringCase(token, "endsolid")) {
                tokens.skipLine();
                break;
            }
            if (!equalsIgnoringCase(token, "facet")) {
                tokens.fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", token));
            }
            const std::size_t facet = corners.size() / 3;
            tokens.expect("normal", "after 'facet'");
            for (const char* axis : {"normal x", "normal y", "normal z"})
                tokens.number(axis);
            tokens.expect("outer", "after the facet normal");
            tokens.expect("loop", "after 'outer'");
            for (int k = 0; k < 3; ++k) {
                tokens.expect("vertex", fmt::format("(corner {} of facet {})", k, facet));
                Vec3 p;
                p.x() = tokens.number("vertex x");
                p.y() = tokens.number("vertex y");
                p.z() = tokens.number("vertex z");
                if (!p.allFinite()) {
                    tokens.fail(fmt::format("vertex ({}, {}, {}) of facet {} (counting from 0) "
                                            "is not finite",
                                            p.x(), p.y(), p.z(), facet));
                }
                corners.push_back(p);
            }
            tokens.expect("endloop", "after three vertices (only triangles are allowed)");
            tokens.expect("endfacet", "after 'endloop'");
        }
    }
    if (corners.empty()) fail(source, "ASCII STL with no facets: expected at least one");
    return corners;
}

struct CellKey {
    std::int64_t i, j, k;
    bool operator==(const CellKey&) const = default;
};

struct CellHash {
    std::size_t operator()(const CellKey& c) const {
        // Large odd multipliers spread neighbouring cells over the table.
        const auto h = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ull ^
                       static_cast<std::uint64_t>(c.j) * 0xC2B2AE3D27D4EB4Full ^
                       static_cast<std::uint64_t>(c.k) * 0x165667B19E3779F9ull;
        return static_cast<std::size_t>(h ^ (h >> 29));
    }
};

/// Welds corners within kStlWeldRelativeTolerance x (bounding-box diagonal) into vertices:
/// each corner joins the nearest earlier vertex within the tolerance (searched in the 27
/// grid cells of edge = tolerance around it), or becomes a new vertex.
TriangleMesh weld(std::string_view source, const Corners& corners) {
    constexpr auto kMaxIndex = static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
    if (corners.size() > kMaxIndex) {
        fail(source, fmt::format("{} triangles: at most {} are supported", corners.size() / 3,
                                 kMaxIndex / 3));
    }
    Vec3 lo = corners.front(), hi = corners.front();
    for (const Vec3& p : corners) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Real tolerance = kStlWeldRelativeTolerance * (hi - lo).norm();
    // All corners at one point: a single cell; the checks downstream report the mesh.
    const Real cellsPerMetre = tolerance > 0 ? 1.0 / tolerance : 0.0;
    auto cellOf = [&](const Vec3& p) {
        const Vec3 c = ((p - lo) * cellsPerMetre).array().floor();
        return CellKey{static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()),
                       static_cast<std::int64_t>(c.z())};
    };

    TriangleMesh mesh;
    mesh.triangles.resize(corners.size() / 3);
    std::unordered_map<CellKey, std::vector<std::int32_t>, CellHash> cells;
    for (std::size_t c = 0; c < corners.size(); ++c) {
        const Vec3& p = corners[c];
        const CellKey home = cellOf(p);
        std::int32_t match = -1;
        Real best = tolerance;
        for (std::int64_t di = -1; di <= 1; ++di) {
            for (std::int64_t dj = -1; dj <= 1; ++dj) {
                for (std::int64_t dk = -1; dk <= 1; ++dk) {
                    const auto found = cells.find({home.i + di, home.j + dj, home.k + dk});
                    if (found == cells.end()) continue;
                    for (const std::int32_t v : found->second) {
                        const Real d = (mesh.vertices[static_cast<std::size_t>(v)] - p).norm();
                        if (d > tolerance) continue;
                        if (match < 0 || d < best || (d == best && v < match)) {
                            best = d;
                            match = v;
                        }
                    }
                }
            }
        }
        if (match < 0) {
            match = static_cast<std::int32_t>(mesh.vertices.size());
            mesh.vertices.push_back(p);
            cells[home].push_back(match);
        }
        mesh.triangles[c / 3][c % 3] = match;
    }
    return mesh;
}

} // namespace

TriangleMesh readStl(const std::filesystem::path& path) {
    return parseStl(readAllBytes(path), path.string());
}

TriangleMesh parseStl(std::string_view bytes, const std::string& sourceName) {
    if (bytes.empty()) fail(sourceName, "empty file: expected an ASCII or binary STL");
    const bool sizeSaysBinary =
        bytes.size() >= kBinaryHeaderBytes &&
        bytes.size() == kBinaryHeaderBytes +
                            kBinaryTriangleBytes *
                                std::uint64_t(littleEndianU32(bytes.data() + kBinaryCountOffset));
    // A binary header may itself begin with "solid", so the size rule decides first; an
    // ASCII file cannot meet it by accident (bytes 80-83 of text make a count of at least
    // 0x09090909, i.e. a file of over 7 GB).
    const Corners corners = !sizeSaysBinary && looksLikeAsciiStl(bytes)
                                ? readAscii(sourceName, bytes)
                                : readBinary(sourceName, bytes);
    return weld(sourceName, corners);
}

} // namespace abrade
