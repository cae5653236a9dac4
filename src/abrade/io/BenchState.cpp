#include "abrade/io/BenchState.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/GzFile.hpp"
#include "abrade/io/LineReader.hpp"
#include "abrade/io/TextFields.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace abrade {
namespace {

/// Largest accepted | |q| - 1 | of a clump orientation: far above the 1e-10 left by the
/// file's 10 significant digits, far below any quaternion that was not meant to be unit.
constexpr Real kQuaternionNormTolerance = 1e-6;

/// The whole of `text` as a non-negative integer, or nothing.
std::optional<std::size_t> parseCount(std::string_view text) {
    std::size_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || text.empty()) {
        return std::nullopt;
    }
    return value;
}

/// The first line: '#', then words, some of them KEY=VALUE.
class Header {
public:
    Header(LineReader& reader, std::string_view expectedForm) : m_reader(reader) {
        std::string_view line;
        if (!reader.nextLine(line)) {
            m_reader.fail(
                1, fmt::format("expected a header line {}, found an empty file", expectedForm));
        }
        const std::size_t first = line.find_first_not_of(" \t");
        if (first == std::string_view::npos || line[first] != '#') {
            m_reader.fail(fmt::format("expected a header line {}", expectedForm));
        }
        for (const std::string_view word : splitFields(line.substr(first + 1))) {
            m_words.emplace_back(word);
            const std::size_t equals = word.find('=');
            if (equals == std::string_view::npos) continue;
            const std::string key(word.substr(0, equals));
            if (!m_values.emplace(key, std::string(word.substr(equals + 1))).second) {
                m_reader.fail(fmt::format("header key {} is given twice", key));
            }
        }
    }

    std::size_t count(const std::string& key) const {
        const std::string& text = valueOf(key, "<count>");
        const std::optional<std::size_t> value = parseCount(text);
        if (!value) {
            m_reader.fail(1, fmt::format("header key {}='{}': expected a count >= 0", key, text));
        }
        return *value;
    }

    Real length(const std::string& key) const {
        const std::string& text = valueOf(key, "<length>");
        const std::optional<Real> value = parseFiniteReal(text);
        if (!value || *value <= 0) {
            m_reader.fail(1,
                          fmt::format("header key {}='{}': expected a length > 0 (m)", key, text));
        }
        return *value;
    }

    /// The count k of the words "k template lines".
    std::size_t templateLineCount() const {
        for (std::size_t i = 0; i + 1 < m_words.size(); ++i) {
            if (m_words[i + 1] != "template") continue;
            const std::optional<std::size_t> value = parseCount(m_words[i]);
            if (value && *value > 0) return *value;
        }
        m_reader.fail(1, "expected '<k> template lines' with k >= 1 in the header");
    }

private:
    const std::string& valueOf(const std::string& key, std::string_view form) const {
        const auto found = m_values.find(key);
        if (found == m_values.end()) {
            m_reader.fail(1, fmt::format("expected header key {}={}", key, form));
        }
        return found->second;
    }

    const LineReader& m_reader;
    std::vector<std::string> m_words;
    std::map<std::string, std::string> m_values;
};

/// Next line that is not blank; false at the end of the file.
bool nextDataLine(LineReader& reader, std::string_view& line) {
    while (reader.nextLine(line)) {
        if (line.find_first_not_of(" \t\r\v\f") != std::string_view::npos) return true;
    }
    return false;
}

/// The K numbers of a data line of form `form` (e.g. "x y z r").
template <std::size_t K>
std::array<Real, K> parseNumbers(const LineReader& reader, std::string_view line,
                                 std::string_view form) {
    const std::vector<std::string_view> fields = splitFields(line);
    if (fields.size() != K) {
        reader.fail(
            fmt::format("expected {} numbers '{}', found {} fields", K, form, fields.size()));
    }
    std::array<Real, K> values{};
    for (std::size_t i = 0; i < K; ++i) {
        const std::optional<Real> value = parseFiniteReal(fields[i]);
        if (!value) {
            reader.fail(fmt::format("field {} '{}' of '{}': expected a finite number", i + 1,
                                    fields[i], form));
        }
        values[i] = *value;
    }
    return values;
}

void requirePositive(const LineReader& reader, Real value, std::string_view name) {
    if (value <= 0) reader.fail(fmt::format("expected {} > 0, found {}", name, value));
}

/// Fails at the end of the file if fewer than `expected` lines of `what` were read.
void requireComplete(const LineReader& reader, std::size_t found, std::size_t expected,
                     std::string_view what, std::string_view headerKey) {
    if (found < expected) {
        reader.fail(fmt::format("file ends after {} {} lines, expected {} ({})", found, what,
                                expected, headerKey));
    }
}

} // namespace

SphereState parseSphereState(std::string_view text, const std::string& sourceName) {
    LineReader reader(text, sourceName);
    const Header header(reader, "'# ... N=<n> L=<L> H=<H> ; x y z r [m]'");
    const std::size_t n = header.count("N");
    SphereState state;
    state.boxSide = header.length("L");
    state.boxHeight = header.length("H");

    // No reserve(n): a corrupt header (N=10^17) would ask for exabytes before a line is read;
    // the vectors grow with the lines that are there.
    std::string_view line;
    while (nextDataLine(reader, line)) {
        if (state.radii.size() == n) {
            reader.fail(fmt::format("expected no more than N={} sphere lines", n));
        }
        const auto v = parseNumbers<4>(reader, line, "x y z r");
        requirePositive(reader, v[3], "radius r");
        state.centres.emplace_back(v[0], v[1], v[2]);
        state.radii.push_back(v[3]);
    }
    requireComplete(reader, state.radii.size(), n, "sphere", fmt::format("N={}", n));
    return state;
}

ClumpState parseClumpState(std::string_view text, const std::string& sourceName) {
    LineReader reader(text, sourceName);
    const Header header(reader, "'# B2 NC=<nc> L=<L> H=<H> ; <k> template lines dx dy dz r, "
                                "then cx cy cz qw qx qy qz scale'");
    const std::size_t clumpCount = header.count("NC");
    const std::size_t templateCount = header.templateLineCount();
    ClumpState state;
    state.boxSide = header.length("L");
    state.boxHeight = header.length("H");

    std::string_view line;
    while (state.templateRadii.size() < templateCount && nextDataLine(reader, line)) {
        const auto v = parseNumbers<4>(reader, line, "dx dy dz r");
        requirePositive(reader, v[3], "template radius r");
        state.templateCentres.emplace_back(v[0], v[1], v[2]);
        state.templateRadii.push_back(v[3]);
    }
    requireComplete(reader, state.templateRadii.size(), templateCount, "template",
                    fmt::format("{} template lines in the header", templateCount));

    // No reserve(clumpCount), as in parseSphereState.
    while (nextDataLine(reader, line)) {
        if (state.scales.size() == clumpCount) {
            reader.fail(fmt::format("expected no more than NC={} clump lines", clumpCount));
        }
        const auto v = parseNumbers<8>(reader, line, "cx cy cz qw qx qy qz scale");
        const Quat q(v[3], v[4], v[5], v[6]);
        if (std::abs(q.norm() - 1) > kQuaternionNormTolerance) {
            reader.fail(
                fmt::format("expected a unit quaternion qw qx qy qz, found norm {}", q.norm()));
        }
        requirePositive(reader, v[7], "scale");
        state.positions.emplace_back(v[0], v[1], v[2]);
        state.orientations.push_back(q.normalized());
        state.scales.push_back(v[7]);
    }
    requireComplete(reader, state.scales.size(), clumpCount, "clump",
                    fmt::format("NC={}", clumpCount));
    return state;
}

SphereState readSphereState(const std::filesystem::path& path) {
    return parseSphereState(readPlainOrGzipFile(path), path.string());
}

ClumpState readClumpState(const std::filesystem::path& path) {
    return parseClumpState(readPlainOrGzipFile(path), path.string());
}

} // namespace abrade
