#include "abrade/io/TextFields.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace abrade {

std::vector<std::string_view> splitFields(std::string_view line) {
    std::vector<std::string_view> fields;
    constexpr std::string_view kSpace = " \t\r\v\f";
    std::size_t start = line.find_first_not_of(kSpace);
    while (start != std::string_view::npos) {
        const std::size_t end = line.find_first_of(kSpace, start);
        fields.push_back(line.substr(start, end - start));
        start = end == std::string_view::npos ? end : line.find_first_not_of(kSpace, end);
    }
    return fields;
}

std::optional<Real> parseFiniteReal(std::string_view text) {
    // from_chars rejects a leading '+', which a hand-edited file may well have.
    if (text.size() > 1 && text.front() == '+') text.remove_prefix(1);
    Real value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
        return std::nullopt;
    }
    return value;
}

} // namespace abrade
