#pragma once
/// A check of the characters of a TOML text before it reaches toml++. Internal to config/.

#include <string>
#include <string_view>

namespace abrade {

/// Throws InputError "FILE:LINE:COL: invalid TOML: ..." for a non-ASCII character that
/// toml++ 3.3.0 (Debian 12's) would test for Unicode white space. That test reaches
/// __builtin_unreachable for most code points in U+00A1-U+0499, U+2F6E-U+3367 and
/// U+FC26-U+FEFE (é, ü, ß, Greek, Cyrillic, kana among them): undefined behaviour (toml++
/// issues #190 and #295, fixed after 3.3.0). Refused are non-ASCII characters
///  - outside strings and comments, where TOML allows none anyway;
///  - in the run of characters after a digit or a sign that starts a token, up to white
///    space, ']', '}', ',' or '#', quotes included: toml++ scans that run ahead to tell a
///    number from a date, so `x = 1"é"` is a case;
///  - right after a backslash in a multi-line basic string, or first after the white space
///    and new lines that a line-ending backslash skips: TOML allows the latter, abrade does
///    not (write the character on the line before, or as \uXXXX).
/// Non-ASCII text in strings and comments, and a UTF-8 byte-order mark at the start, are
/// left to toml++, which validates the UTF-8. `sourceName` (a file name) begins the message.
void checkTomlCharacters(std::string_view text, const std::string& sourceName);

} // namespace abrade
