#pragma once
/// Line-by-line reading of text held in memory, with "NAME:LINE: ..." error messages.

#include <string>
#include <string_view>

namespace abrade {

/// Splits a text into lines and counts them for error messages. Does not own the text: it
/// and the lines returned must not outlive it.
class LineReader {
public:
    /// Reads `text`, named `sourceName` (a file name) in messages.
    LineReader(std::string_view text, std::string sourceName);

    /// Sets `line` to the next line without its line break ("\n" or "\r\n"); returns false
    /// at the end of the text. A last line without a line break is a line; an empty text
    /// has none.
    bool nextLine(std::string_view& line);
    /// Number of the line last returned by nextLine() (1-based; 0 before the first).
    long lineNumber() const { return m_lineNumber; }
    /// The name given to the text.
    const std::string& sourceName() const { return m_sourceName; }

    /// Throws InputError "NAME:LINE: what" for line `line`.
    [[noreturn]] void fail(long line, std::string_view what) const;
    /// Throws InputError "NAME:LINE: what" for the line last returned.
    [[noreturn]] void fail(std::string_view what) const { fail(m_lineNumber, what); }

private:
    std::string_view m_text;
    std::string m_sourceName;
    std::size_t m_position = 0;
    long m_lineNumber = 0;
};

} // namespace abrade
