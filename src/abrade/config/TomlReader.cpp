#include "abrade/config/TomlReader.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

namespace abrade {

namespace {

/// A real as a user would write it: 300.0 (not the integer 300), 0.005, -2.8e+10 (not
/// -28000000000.0), with the fewest digits that read back to the same double.
std::string formatReal(Real value) {
    const Real magnitude = std::abs(value);
    if (std::isfinite(value) && value != 0 && (magnitude >= 1e6 || magnitude < 1e-4)) {
        for (int digits = 0; digits < std::numeric_limits<Real>::max_digits10; ++digits) {
            std::string text = fmt::format("{:.{}e}", value, digits);
            if (std::strtod(text.c_str(), nullptr) == value) {
                return text;
            }
        }
    }
    std::string text = fmt::format("{}", value);
    if (std::isfinite(value) && text.find_first_of(".e") == std::string::npos) {
        text += ".0";
    }
    return text;
}

/// Edit distance between two keys, to suggest the one a typo was meant to be.
std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> previous(b.size() + 1);
    std::vector<std::size_t> current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) {
        previous[j] = j;
    }
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
        }
        std::swap(previous, current);
    }
    return previous[b.size()];
}

/// The key of `keys` nearest to `name`, or "" when none is within max(2, |name| / 3) edits:
/// close enough to be a typo, not a different word.
std::string closestKey(std::string_view name, const std::vector<std::string>& keys) {
    std::string closest;
    std::size_t best = std::max<std::size_t>(2, name.size() / 3) + 1;
    for (const std::string& key : keys) {
        const std::size_t distance = editDistance(name, key);
        if (distance < best) {
            best = distance;
            closest = key;
        }
    }
    return closest;
}

/// "a, b, c": the allowed keys, in the order the loader declares them.
std::string joinKeys(const std::vector<std::string>& keys) {
    std::string joined;
    for (const std::string& key : keys) {
        joined += joined.empty() ? key : ", " + key;
    }
    return joined;
}

// The upper bound is left out: it is a limit of storage (a count must fit an int32), which a
// message only mentions when it is the bound that was crossed.
std::string describeInteger(std::int64_t minimum) {
    return fmt::format("an integer >= {}", minimum);
}

} // namespace

std::string sourceLocation(const std::string& sourceName, const toml::source_position& position) {
    if (!position) {
        return sourceName;
    }
    return fmt::format("{}:{}:{}", sourceName, position.line, position.column);
}

bool Interval::contains(Real value) const {
    const bool aboveLow = lowIncluded ? value >= low : value > low;
    const bool belowHigh = highIncluded ? value <= high : value < high;
    return aboveLow && belowHigh;
}

std::string Interval::describe() const {
    const bool hasLow = std::isfinite(low);
    const bool hasHigh = std::isfinite(high);
    if (hasLow && hasHigh) {
        return fmt::format("a number in {}{}, {}{}", lowIncluded ? '[' : '(', low, high,
                           highIncluded ? ']' : ')');
    }
    if (hasLow) {
        return fmt::format("a number {} {}", lowIncluded ? ">=" : ">", low);
    }
    if (hasHigh) {
        return fmt::format("a number {} {}", highIncluded ? "<=" : "<", high);
    }
    return "a number";
}

std::string describeNode(const toml::node& node) {
    switch (node.type()) {
    case toml::node_type::string: {
        constexpr std::size_t kShown = 40;
        const std::string& text = node.as_string()->get();
        return text.size() <= kShown ? fmt::format("the string \"{}\"", text)
                                     : fmt::format("the string \"{}...\"", text.substr(0, kShown));
    }
    case toml::node_type::integer:
        return fmt::format("the integer {}", node.as_integer()->get());
    case toml::node_type::floating_point:
        return fmt::format("the number {}", formatReal(node.as_floating_point()->get()));
    case toml::node_type::boolean:
        return fmt::format("the boolean {}", node.as_boolean()->get());
    case toml::node_type::array:
        return node.as_array()->size() == 1
                   ? std::string("an array of 1 element")
                   : fmt::format("an array of {} elements", node.as_array()->size());
    case toml::node_type::table:
        return "a table";
    case toml::node_type::date:
        return "a date";
    case toml::node_type::time:
        return "a time";
    case toml::node_type::date_time:
        return "a date-time";
    case toml::node_type::none:
        break;
    }
    return "nothing";
}

TomlReader::TomlReader(const toml::table& table, std::string path, std::string sourceName,
                       std::initializer_list<std::string_view> allowedKeys)
    : m_table(&table), m_path(std::move(path)), m_sourceName(std::move(sourceName)),
      m_allowedKeys(allowedKeys.begin(), allowedKeys.end()) {
    // toml::table iterates in key order; report the first unknown key in file order instead,
    // which is where a reader of the message looks first.
    const toml::key* firstUnknown = nullptr;
    for (auto&& [key, node] : table) {
        (void)node;
        const bool allowed =
            std::find(m_allowedKeys.begin(), m_allowedKeys.end(), key.str()) != m_allowedKeys.end();
        if (!allowed &&
            (firstUnknown == nullptr || key.source().begin < firstUnknown->source().begin)) {
            firstUnknown = &key;
        }
    }
    if (firstUnknown == nullptr) {
        return;
    }
    const std::string_view name = firstUnknown->str();
    const std::string closest = closestKey(name, m_allowedKeys);
    const std::string suggestion =
        closest.empty() ? std::string() : fmt::format("; did you mean '{}'?", closest);
    const char* what = m_path.empty() ? "unknown section or key" : "unknown key";
    throw InputError(fmt::format("{}: key '{}': {} (expected one of: {}){}",
                                 sourceLocation(m_sourceName, firstUnknown->source().begin),
                                 keyPath(name), what, joinKeys(m_allowedKeys), suggestion));
}

std::string TomlReader::keyPath(std::string_view key) const {
    return m_path.empty() ? std::string(key) : fmt::format("{}.{}", m_path, key);
}

bool TomlReader::has(std::string_view key) const {
    assertAllowed(key);
    return m_table->contains(key);
}

const toml::node* TomlReader::find(std::string_view key) const {
    assertAllowed(key);
    return m_table->get(key);
}

Real TomlReader::real(std::string_view key, const Interval& range) const {
    return realAt(require(key, range.describe()), keyPath(key), range);
}

std::optional<Real> TomlReader::optionalReal(std::string_view key, const Interval& range) const {
    const toml::node* node = find(key);
    if (node == nullptr) {
        return std::nullopt;
    }
    return realAt(*node, keyPath(key), range);
}

std::int64_t TomlReader::integer(std::string_view key, std::int64_t minimum,
                                 std::int64_t maximum) const {
    require(key, describeInteger(minimum));
    return *optionalInteger(key, minimum, maximum);
}

std::optional<std::int64_t> TomlReader::optionalInteger(std::string_view key, std::int64_t minimum,
                                                        std::int64_t maximum) const {
    const toml::node* node = find(key);
    if (node == nullptr) {
        return std::nullopt;
    }
    const auto* integer = node->as_integer();
    if (integer == nullptr) {
        fail(key,
             fmt::format("expected {}, found {}", describeInteger(minimum), describeNode(*node)));
    }
    const std::int64_t value = integer->get();
    if (value < minimum) {
        fail(key, fmt::format("expected {}, found {}", describeInteger(minimum), value));
    }
    if (value > maximum) {
        fail(key, fmt::format("expected an integer <= {}, found {}", maximum, value));
    }
    return value;
}

std::optional<bool> TomlReader::optionalBoolean(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) {
        return std::nullopt;
    }
    const auto* boolean = node->as_boolean();
    if (boolean == nullptr) {
        fail(key, fmt::format("expected true or false, found {}", describeNode(*node)));
    }
    return boolean->get();
}

std::string TomlReader::string(std::string_view key) const {
    const toml::node& node = require(key, "a non-empty string");
    const auto* text = node.as_string();
    if (text == nullptr || text->get().empty()) {
        fail(key, fmt::format("expected a non-empty string, found {}", describeNode(node)));
    }
    return text->get();
}

Vec3 TomlReader::vec3(std::string_view key, const Interval& range) const {
    const std::vector<Real> values = reals(key, 3, range);
    return Vec3(values[0], values[1], values[2]);
}

std::vector<Real> TomlReader::reals(std::string_view key, std::size_t count,
                                    const Interval& range) const {
    const std::string path = keyPath(key);
    const toml::node& node =
        require(key, fmt::format("an array of {} elements, each {}", count, range.describe()));
    const toml::array& elements = arrayAt(node, path, count);
    std::vector<Real> values;
    values.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        values.push_back(realAt(elements[i], fmt::format("{}[{}]", path, i), range));
    }
    return values;
}

const toml::array& TomlReader::array(std::string_view key) const {
    const toml::node& node = require(key, "a non-empty array");
    const toml::array* elements = node.as_array();
    if (elements == nullptr || elements->empty()) {
        fail(key, fmt::format("expected a non-empty array, found {}", describeNode(node)));
    }
    return *elements;
}

TomlReader TomlReader::table(std::string_view key,
                             std::initializer_list<std::string_view> allowedKeys) const {
    const std::string expected = m_path.empty() ? fmt::format("a section [{}]", key) : "a table";
    const toml::node& node = require(key, expected);
    const toml::table* sub = node.as_table();
    if (sub == nullptr) {
        fail(key, fmt::format("expected {}, found {}", expected, describeNode(node)));
    }
    return TomlReader(*sub, keyPath(key), m_sourceName, allowedKeys);
}

std::optional<TomlReader>
TomlReader::optionalTable(std::string_view key,
                          std::initializer_list<std::string_view> allowedKeys) const {
    if (!has(key)) {
        return std::nullopt;
    }
    return table(key, allowedKeys);
}

std::vector<TomlReader>
TomlReader::tables(std::string_view key,
                   std::initializer_list<std::string_view> allowedKeys) const {
    const std::string expected = fmt::format("one or more sections [[{}]]", key);
    const toml::node& node = require(key, expected);
    const toml::array* entries = node.as_array();
    if (entries == nullptr || entries->empty() || !entries->is_array_of_tables()) {
        fail(key, fmt::format("expected {}, found {}", expected, describeNode(node)));
    }
    std::vector<TomlReader> readers;
    readers.reserve(entries->size());
    for (std::size_t i = 0; i < entries->size(); ++i) {
        readers.emplace_back(*(*entries)[i].as_table(), fmt::format("{}[{}]", keyPath(key), i),
                             m_sourceName, allowedKeys);
    }
    return readers;
}

Real TomlReader::realAt(const toml::node& node, const std::string& path,
                        const Interval& range) const {
    Real value = 0;
    // Shown as written: "found 0" for an integer, "found 0.0" for a real.
    std::string written;
    if (const auto* integer = node.as_integer()) {
        value = static_cast<Real>(integer->get());
        written = fmt::format("{}", integer->get());
    } else if (const auto* floating = node.as_floating_point()) {
        value = floating->get();
        written = formatReal(value);
    } else {
        failAt(node, path,
               fmt::format("expected {}, found {}", range.describe(), describeNode(node)));
    }
    if (!std::isfinite(value) || !range.contains(value)) {
        const std::string expected =
            std::isfinite(value) ? range.describe() : "a finite " + range.describe().substr(2);
        failAt(node, path, fmt::format("expected {}, found {}", expected, written));
    }
    return value;
}

const toml::array& TomlReader::arrayAt(const toml::node& node, const std::string& path,
                                       std::size_t count) const {
    const toml::array* elements = node.as_array();
    if (elements == nullptr || elements->size() != count) {
        failAt(
            node, path,
            fmt::format("expected an array of {} elements, found {}", count, describeNode(node)));
    }
    return *elements;
}

void TomlReader::fail(std::string_view key, std::string_view message) const {
    const toml::node* node = find(key);
    failAt(node != nullptr ? *node : static_cast<const toml::node&>(*m_table), keyPath(key),
           message);
}

void TomlReader::failAt(const toml::node& node, const std::string& path,
                        std::string_view message) const {
    // The root table has no header to point at: name the file alone.
    const toml::source_position position =
        (&node == m_table && m_path.empty()) ? toml::source_position{} : node.source().begin;
    throw InputError(
        fmt::format("{}: key '{}': {}", sourceLocation(m_sourceName, position), path, message));
}

std::uint32_t TomlReader::line(std::string_view key) const {
    const toml::node* node = find(key);
    return (node != nullptr ? node->source() : m_table->source()).begin.line;
}

const toml::node& TomlReader::require(std::string_view key, std::string_view expected) const {
    const toml::node* node = find(key);
    if (node == nullptr) {
        fail(key, fmt::format("missing (expected {})", expected));
    }
    return *node;
}

void TomlReader::assertAllowed(std::string_view key) const {
    // A read of an undeclared key would accept a key the constructor rejected: a loader bug.
    assert(std::find(m_allowedKeys.begin(), m_allowedKeys.end(), key) != m_allowedKeys.end());
    (void)key;
}

} // namespace abrade
