#include "abrade/io/LineReader.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <utility>

namespace abrade {

LineReader::LineReader(std::string_view text, std::string sourceName)
    : m_text(text), m_sourceName(std::move(sourceName)) {}

bool LineReader::nextLine(std::string_view& line) {
    if (m_position >= m_text.size()) return false;
    const std::size_t end = m_text.find('\n', m_position);
    const std::size_t stop = end == std::string_view::npos ? m_text.size() : end;
    line = m_text.substr(m_position, stop - m_position);
    m_position = end == std::string_view::npos ? m_text.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++m_lineNumber;
    return true;
}

void LineReader::fail(long line, std::string_view what) const {
    throw InputError(fmt::format("{}:{}: {}", m_sourceName, line, what));
}

} // namespace abrade
