#pragma once
/// Typed reading of one TOML table of an input file, with errors that say where. Internal to
/// config/: only the loaders include it, so no other module ever sees a TOML node.

#include "abrade/core/Types.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace abrade {

/// A set of admissible reals, for range checks and their messages ("a number in [0, 1)").
struct Interval {
    /// Lower end; -infinity for none.
    Real low = -std::numeric_limits<Real>::infinity();
    /// Upper end; +infinity for none.
    Real high = std::numeric_limits<Real>::infinity();
    /// Whether `low` itself is admissible.
    bool lowIncluded = false;
    /// Whether `high` itself is admissible.
    bool highIncluded = false;

    /// (0, +inf): strictly positive.
    static Interval positive() { return {0, std::numeric_limits<Real>::infinity(), false, false}; }
    /// [0, +inf): zero or positive.
    static Interval nonNegative() {
        return {0, std::numeric_limits<Real>::infinity(), true, false};
    }
    /// Whether `value` lies in the interval (NaN never does).
    bool contains(Real value) const;
    /// "a number > 0", "a number in [0, 1)", ...
    std::string describe() const;
};

/// A view of one table of a parsed TOML document that reads typed keys and throws InputError
/// with "FILE:LINE:COL: key 'PATH': expected ..., found ..." when a key is missing, has the
/// wrong type or is out of range. The table (owned by the caller's toml::table document) must
/// outlive the reader. Integers are accepted wherever a real is expected; reals must be finite.
class TomlReader {
public:
    /// Reads `table`, whose dotted path in the file is `path` ("" for the document root,
    /// "simulation", "material[1]"), from the file named `sourceName`. Throws InputError at
    /// once if the table has a key not in `allowedKeys` (the first in file order), so that a
    /// misspelt key is never silently ignored; every later read must use an allowed key.
    TomlReader(const toml::table& table, std::string path, std::string sourceName,
               std::initializer_list<std::string_view> allowedKeys);

    /// Dotted path of `key` in this table, e.g. "simulation.damping".
    std::string keyPath(std::string_view key) const;
    /// Whether the table has `key`.
    bool has(std::string_view key) const;
    /// The node of `key`, or nullptr when absent (for keys of more than one admissible type).
    const toml::node* find(std::string_view key) const;

    /// A required real in `range`.
    Real real(std::string_view key, const Interval& range = {}) const;
    /// An optional real in `range`.
    std::optional<Real> optionalReal(std::string_view key, const Interval& range = {}) const;
    /// A required integer in [minimum, maximum].
    std::int64_t integer(std::string_view key, std::int64_t minimum,
                         std::int64_t maximum = std::numeric_limits<std::int64_t>::max()) const;
    /// An optional integer in [minimum, maximum].
    std::optional<std::int64_t>
    optionalInteger(std::string_view key, std::int64_t minimum,
                    std::int64_t maximum = std::numeric_limits<std::int64_t>::max()) const;
    /// An optional boolean.
    std::optional<bool> optionalBoolean(std::string_view key) const;
    /// A required non-empty string.
    std::string string(std::string_view key) const;
    /// A required array of exactly 3 reals, each in `range`.
    Vec3 vec3(std::string_view key, const Interval& range = {}) const;
    /// A required array of exactly `count` reals, each in `range`.
    std::vector<Real> reals(std::string_view key, std::size_t count,
                            const Interval& range = {}) const;
    /// A required non-empty array (its elements are read with realAt() and friends).
    const toml::array& array(std::string_view key) const;

    /// A required sub-table (a [section] or an inline { } table), read with `allowedKeys`.
    TomlReader table(std::string_view key,
                     std::initializer_list<std::string_view> allowedKeys) const;
    /// An optional sub-table, read with `allowedKeys`.
    std::optional<TomlReader>
    optionalTable(std::string_view key, std::initializer_list<std::string_view> allowedKeys) const;
    /// A required, non-empty array of tables ([[key]]), each read with `allowedKeys` and named
    /// "key[i]" (i from 0, file order).
    std::vector<TomlReader> tables(std::string_view key,
                                   std::initializer_list<std::string_view> allowedKeys) const;

    /// `node` (an element of an array read from this file) as a real in `range`; `path` names
    /// it in messages, e.g. "particles.spheres[2][3]".
    Real realAt(const toml::node& node, const std::string& path, const Interval& range = {}) const;
    /// `node` as an array of exactly `count` elements; `path` names it in messages.
    const toml::array& arrayAt(const toml::node& node, const std::string& path,
                               std::size_t count) const;

    /// Throws InputError "FILE:LINE:COL: key 'PATH': message" located at the value of `key`,
    /// or at this table when `key` is absent.
    [[noreturn]] void fail(std::string_view key, std::string_view message) const;
    /// Throws InputError located at `node`, naming `path`.
    [[noreturn]] void failAt(const toml::node& node, const std::string& path,
                             std::string_view message) const;

    /// Source line (from 1) of the value of `key`, or of this table when `key` is absent.
    std::uint32_t line(std::string_view key) const;

private:
    /// The node of `key`, or an InputError "missing (expected `expected`)" at this table.
    const toml::node& require(std::string_view key, std::string_view expected) const;
    /// Debug check that `key` was declared in allowedKeys.
    void assertAllowed(std::string_view key) const;

    const toml::table* m_table;
    std::string m_path;
    std::string m_sourceName;
    std::vector<std::string> m_allowedKeys;
};

/// "FILE:LINE:COL" of `position` in the file named `sourceName`, or "FILE" when toml++ gives
/// no position.
std::string sourceLocation(const std::string& sourceName, const toml::source_position& position);

/// "the string \"auto\"", "the integer 3", "the number 0.5", "an array of 2 elements", ...:
/// how a found value is shown in error messages.
std::string describeNode(const toml::node& node);

} // namespace abrade
