#include "abrade/io/ClumpTemplateFile.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/AtomicFile.hpp"
#include "abrade/io/GzFile.hpp"
#include "abrade/io/LineReader.hpp"
#include "abrade/io/TextFields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace abrade {
namespace {

// The stored bounding radius must match the spheres to this fraction: it is derived data,
// kept in the file for readers that want it without the spheres, and a file edited by hand
// (spheres moved, radius not updated) must not pass. 1e-6 leaves room for values written
// with fewer digits than the 17 this writer uses.
constexpr Real kBoundingRadiusTolerance = 1e-6;
// I1 + I2 >= I3 holds for every body; allowed round-off.
constexpr Real kMomentTolerance = 1e-9;

constexpr std::string_view kVolume = "volume";
constexpr std::string_view kMoments = "principal_moments_per_density";
constexpr std::string_view kBoundingRadius = "bounding_radius";
constexpr std::string_view kSphereCount = "sphere_count";

std::string_view trimmed(std::string_view text) {
    constexpr std::string_view kSpace = " \t\r\v\f";
    const std::size_t first = text.find_first_not_of(kSpace);
    if (first == std::string_view::npos) return {};
    return text.substr(first, text.find_last_not_of(kSpace) - first + 1);
}

Real boundingRadiusOf(const std::vector<Sphere>& spheres) {
    Real reach = 0;
    for (const Sphere& s : spheres)
        reach = std::max(reach, s.centre.norm() + s.radius);
    return reach;
}

class TemplateParser {
public:
    TemplateParser(std::string_view text, const std::string& sourceName)
        : m_reader(text, sourceName) {}

    ClumpTemplate parse() {
        readHeader();
        std::string_view line;
        while (m_reader.nextLine(line)) {
            const std::string_view text = trimmed(line);
            if (text.empty() || text.front() == '#') continue;
            if (text.find('=') != std::string_view::npos) {
                if (!m_shape.spheres.empty()) {
                    fail("expected a sphere line 'x y z r': keys come before the spheres");
                }
                readKey(text);
            } else {
                readSphere(text);
            }
        }
        finish();
        return m_shape;
    }

private:
    [[noreturn]] void fail(std::string_view what, long line = 0) const {
        m_reader.fail(line > 0 ? line : m_reader.lineNumber(), what);
    }

    void readHeader() {
        std::string_view line;
        if (!m_reader.nextLine(line)) {
            fail(fmt::format("expected the header '{}', found an empty file", kClumpTemplateHeader),
                 1);
        }
        if (trimmed(line) != kClumpTemplateHeader) {
            fail(fmt::format("expected the header '{}', found '{}'", kClumpTemplateHeader, line));
        }
    }

    /// The numbers of `fields`, each finite, or a failure naming `form`.
    template <std::size_t K>
    std::array<Real, K> numbers(const std::vector<std::string_view>& fields,
                                std::string_view form) const {
        if (fields.size() != K) {
            fail(fmt::format("expected {} number{} '{}', found {} field{}", K, K == 1 ? "" : "s",
                             form, fields.size(), fields.size() == 1 ? "" : "s"));
        }
        std::array<Real, K> values{};
        for (std::size_t i = 0; i < K; ++i) {
            const std::optional<Real> value = parseFiniteReal(fields[i]);
            if (!value) {
                fail(fmt::format("expected a finite number for {} of '{}', found '{}'",
                                 K == 1 ? std::string("the value") : fmt::format("field {}", i + 1),
                                 form, fields[i]));
            }
            values[i] = *value;
        }
        return values;
    }

    void readKey(std::string_view text) {
        const std::size_t equals = text.find('=');
        const std::string_view key = trimmed(text.substr(0, equals));
        const std::vector<std::string_view> fields = splitFields(text.substr(equals + 1));
        if (key == kVolume) {
            once(m_volumeLine, key);
            const Real v = numbers<1>(fields, "volume = V (m^3)")[0];
            if (v <= 0) fail(fmt::format("expected volume > 0 (m^3), found {}", v));
            m_shape.volume = v;
        } else if (key == kMoments) {
            once(m_momentsLine, key);
            const auto m = numbers<3>(fields, "principal_moments_per_density = I1 I2 I3 (m^5)");
            if (!(m[0] > 0 && m[0] <= m[1] && m[1] <= m[2])) {
                fail(fmt::format("expected principal moments per density 0 < I1 <= I2 <= I3 "
                                 "(m^5), found {} {} {}",
                                 m[0], m[1], m[2]));
            }
            if (m[0] + m[1] < m[2] * (1 - kMomentTolerance)) {
                fail(fmt::format("expected principal moments with I1 + I2 >= I3 (true of every "
                                 "rigid body), found {} + {} < {}",
                                 m[0], m[1], m[2]));
            }
            m_shape.principalMomentsPerDensity = Vec3(m[0], m[1], m[2]);
        } else if (key == kBoundingRadius) {
            once(m_boundingLine, key);
            const Real r = numbers<1>(fields, "bounding_radius = R (m)")[0];
            if (r <= 0) fail(fmt::format("expected bounding_radius > 0 (m), found {}", r));
            m_shape.boundingRadius = r;
        } else if (key == kSphereCount) {
            once(m_countLine, key);
            const std::string_view value = fields.size() == 1 ? fields[0] : std::string_view();
            std::size_t count = 0;
            const auto [end, error] =
                std::from_chars(value.data(), value.data() + value.size(), count);
            if (value.empty() || error != std::errc() || end != value.data() + value.size() ||
                count == 0) {
                fail(fmt::format("expected 'sphere_count = N' with a whole number N >= 1, found "
                                 "'{}'",
                                 text));
            }
            m_count = count;
        } else {
            fail(fmt::format("expected one of the keys {}, {}, {}, {}; found '{}'", kVolume,
                             kMoments, kBoundingRadius, kSphereCount, key));
        }
    }

    void once(long& line, std::string_view key) const {
        if (line > 0)
            fail(fmt::format("expected key '{}' once, already given on line {}", key, line));
        line = m_reader.lineNumber();
    }

    void requireKeys() const {
        const std::array<std::pair<long, std::string_view>, 4> keys{
            {{m_volumeLine, kVolume},
             {m_momentsLine, kMoments},
             {m_boundingLine, kBoundingRadius},
             {m_countLine, kSphereCount}}};
        for (const auto& [line, key] : keys) {
            if (line == 0) fail(fmt::format("expected key '{}' before the sphere lines", key));
        }
    }

    void readSphere(std::string_view text) {
        if (m_shape.spheres.empty()) requireKeys();
        if (m_shape.spheres.size() == m_count) {
            fail(fmt::format("expected no more than sphere_count = {} sphere lines", m_count));
        }
        const auto v = numbers<4>(splitFields(text), "x y z r (m)");
        if (v[3] <= 0) fail(fmt::format("expected a sphere radius r > 0 (m), found {}", v[3]));
        m_shape.spheres.push_back({Vec3(v[0], v[1], v[2]), v[3]});
    }

    void finish() {
        if (m_shape.spheres.empty()) requireKeys();
        if (m_shape.spheres.size() < m_count) {
            fail(fmt::format("expected sphere_count = {} sphere lines 'x y z r', the file ends "
                             "after {}",
                             m_count, m_shape.spheres.size()));
        }
        const Real reach = boundingRadiusOf(m_shape.spheres);
        if (std::abs(m_shape.boundingRadius - reach) > kBoundingRadiusTolerance * reach) {
            fail(fmt::format("expected bounding_radius = max |centre| + r of the spheres = {}, "
                             "found {}",
                             reach, m_shape.boundingRadius),
                 m_boundingLine);
        }
        const auto [lo, hi] = std::minmax_element(
            m_shape.spheres.begin(), m_shape.spheres.end(),
            [](const Sphere& a, const Sphere& b) { return a.radius < b.radius; });
        m_shape.minRadius = lo->radius;
        m_shape.maxRadius = hi->radius;
    }

    LineReader m_reader;
    ClumpTemplate m_shape{};
    std::size_t m_count = 0;
    long m_volumeLine = 0, m_momentsLine = 0, m_boundingLine = 0, m_countLine = 0;
};

} // namespace

std::string formatClumpTemplate(const ClumpTemplate& shape) {
    if (shape.spheres.empty()) {
        throw InputError("cannot write a clump template without spheres");
    }
    const bool finite =
        std::isfinite(shape.volume) && shape.principalMomentsPerDensity.allFinite() &&
        std::isfinite(shape.boundingRadius) &&
        std::all_of(shape.spheres.begin(), shape.spheres.end(), [](const Sphere& s) {
            return s.centre.allFinite() && std::isfinite(s.radius);
        });
    if (!finite) throw InputError("cannot write a clump template with a non-finite value");

    // "{}" is fmt's shortest representation that reads back to the same double.
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "{}\n", kClumpTemplateHeader);
    fmt::format_to(std::back_inserter(out),
                   "# A rigid clump of spheres in its principal body frame: origin at the "
                   "centroid,\n# axes along the principal axes of inertia. SI units. Format: "
                   "docs/clump-template-format.md\n");
    fmt::format_to(std::back_inserter(out), "# m^3\n{} = {}\n", kVolume, shape.volume);
    const Vec3& m = shape.principalMomentsPerDensity;
    fmt::format_to(std::back_inserter(out), "# m^5, ascending\n{} = {} {} {}\n", kMoments, m[0],
                   m[1], m[2]);
    fmt::format_to(std::back_inserter(out), "# m: max |centre| + r\n{} = {}\n", kBoundingRadius,
                   shape.boundingRadius);
    fmt::format_to(std::back_inserter(out), "{} = {}\n# x y z r (m)\n", kSphereCount,
                   shape.spheres.size());
    for (const Sphere& s : shape.spheres) {
        fmt::format_to(std::back_inserter(out), "{} {} {} {}\n", s.centre.x(), s.centre.y(),
                       s.centre.z(), s.radius);
    }
    return fmt::to_string(out);
}

void saveClumpTemplate(const std::filesystem::path& path, const ClumpTemplate& shape) {
    writeFileAtomically(path, formatClumpTemplate(shape));
}

ClumpTemplate loadClumpTemplate(const std::filesystem::path& path) {
    return parseClumpTemplate(readPlainOrGzipFile(path), path.string());
}

ClumpTemplate parseClumpTemplate(std::string_view text, const std::string& sourceName) {
    return TemplateParser(text, sourceName).parse();
}

} // namespace abrade
