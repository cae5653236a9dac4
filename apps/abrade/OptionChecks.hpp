#pragma once
/// Checks of command-line values that the subcommands share.

#include <CLI/CLI.hpp>

#include <string>

namespace abrade::app {

/// A number greater than 0 (a count of steps or threads, a length). CLI11's PositiveNumber
/// rejects 0 with "Value 0 not in range 0.000000 to 1797693134862315708145…", the largest double
/// written out in its 309 digits; this says what was expected.
inline const CLI::Validator kPositive{[](std::string& value) -> std::string {
                                          double number = 0;
                                          if (!CLI::detail::lexical_cast(value, number))
                                              return "expected a number > 0, got '" + value + "'";
                                          return number > 0 ? std::string()
                                                            : "expected a number > 0, got " + value;
                                      },
                                      "> 0"};

} // namespace abrade::app
