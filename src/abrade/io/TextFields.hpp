#pragma once
/// Splitting text lines into fields and parsing numbers, shared by the text-file readers.

#include "abrade/core/Types.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace abrade {

/// The whitespace-separated fields of `line` (space, tab, CR, VT, FF). The views point into
/// `line`, which must outlive them.
std::vector<std::string_view> splitFields(std::string_view line);

/// The whole of `text` as a finite double (a leading '+' is accepted), or nothing: trailing
/// characters, NaN and infinities are rejected.
std::optional<Real> parseFiniteReal(std::string_view text);

} // namespace abrade
