#pragma once
/// Checks of command-line values that the subcommands share.

#include <CLI/CLI.hpp>

#include <charconv>
#include <string>
#include <system_error>

namespace abrade::app {

/// What is wrong with `value` as a number greater than 0, or nothing.
inline std::string notPositive(const std::string& value) {
    double number = 0;
    const char* end = value.data() + value.size();
    const auto [stop, error] = std::from_chars(value.data(), end, number);
    if (error != std::errc() || stop != end) return "expected a number > 0, got '" + value + "'";
    return number > 0 ? std::string() : "expected a number > 0, got " + value;
}

/// A number greater than 0 (a count of steps or threads, a length). CLI11's PositiveNumber
/// rejects 0 with "Value 0 not in range 0.000000 to 1797693134862315708145…", the largest double
/// written out in its 309 digits; this says what was expected.
inline const CLI::Validator kPositive{[](std::string& value) { return notPositive(value); }, "> 0"};

} // namespace abrade::app
