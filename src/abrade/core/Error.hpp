#pragma once
/// Errors that carry where they happened (file, line or key) and what was expected.

#include <stdexcept>
#include <string>

namespace abrade {

/// Bad user input: a file that cannot be read, a key with a wrong value, a malformed
/// mesh. The message names the file, the line or key, and what was expected.
/// The command line turns it into exit code 2.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A numerical fault during a run (NaN, runaway body). Exit code 3.
class NumericalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Exit codes of the command-line program, documented in the README.
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kInputError = 2;
inline constexpr int kNumericalError = 3;
} // namespace exit_code

} // namespace abrade
