#include "abrade/config/TomlCharacters.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>

namespace abrade {
namespace {

/// Where a character of a TOML text stands, as toml++ reads it. Quotes, '#', '\\', new lines
/// and value runs change it the same way in every TOML prefix that toml++ reads without error,
/// and toml++ stops at its first error, so this agrees with toml++ wherever it matters.
enum class Context {
    Code,             ///< keys, punctuation, white space, values other than strings
    ValueRun,         ///< a run that toml++ scans ahead from a digit or a sign
    Comment,          ///< from '#' to the line's end
    BasicString,      ///< "..."
    LiteralString,    ///< '...'
    MultiLineBasic,   ///< """..."""
    MultiLineLiteral, ///< '''...'''
};

bool isNonAscii(char c) {
    return static_cast<unsigned char>(c) >= 0x80;
}

bool isDigit(char c) {
    return c >= '0' && c <= '9';
}

/// ASCII white space as toml++'s value terminators count it (new lines included).
bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

std::size_t runOf(std::string_view text, std::size_t at, char c) {
    const std::size_t end = text.find_first_not_of(c, at);
    return (end == std::string_view::npos ? text.size() : end) - at;
}

class Scanner {
public:
    Scanner(std::string_view text, const std::string& sourceName)
        : m_text(text), m_sourceName(sourceName) {}

    void run() {
        // toml++ skips a byte-order mark at the start.
        if (m_text.starts_with("\xEF\xBB\xBF")) m_at = m_lineStart = m_tokenStart = 3;
        while (m_at < m_text.size()) {
            const char c = m_text[m_at];
            if (c == '\n') {
                // Comments, single-line strings (unterminated: toml++'s error) and value runs
                // end at the line's end.
                if (m_context != Context::MultiLineBasic && m_context != Context::MultiLineLiteral)
                    m_context = Context::Code;
                newLine();
                continue;
            }
            switch (m_context) {
            case Context::Code:
                code(c);
                break;
            case Context::ValueRun:
                valueRun(c);
                break;
            case Context::Comment:
                ++m_at;
                break;
            case Context::BasicString:
                basicString(c);
                break;
            case Context::LiteralString:
                if (c == '\'') m_context = Context::Code;
                ++m_at;
                break;
            case Context::MultiLineBasic:
                multiLineBasic(c);
                break;
            case Context::MultiLineLiteral:
                closeOrSkip(c, '\'');
                break;
            }
        }
    }

private:
    void newLine() {
        ++m_at;
        ++m_line;
        m_lineStart = m_at;
    }

    [[noreturn]] void fail(std::string_view what) const {
        // Columns count characters, as toml++'s do: every byte but UTF-8 continuation bytes.
        const std::string_view before = m_text.substr(m_lineStart, m_at - m_lineStart);
        const auto column = 1 + std::count_if(before.begin(), before.end(), [](char b) {
                                return (static_cast<unsigned char>(b) & 0xC0) != 0x80;
                            });
        throw InputError(
            fmt::format("{}:{}:{}: invalid TOML: {}", m_sourceName, m_line, column, what));
    }

    void failIfNonAscii(char c) const {
        if (isNonAscii(c)) {
            fail("expected ASCII outside strings and comments, found a non-ASCII character");
        }
    }

    /// Whether the character at m_at begins a token: toml++ starts a value only after white
    /// space, '=', '[' or ',' ('{', ']' and '}' are counted too, to be safe).
    bool atTokenStart() const {
        if (m_at == m_tokenStart) return true;
        const char before = m_text[m_at - 1];
        return isSpace(before) || before == '=' || before == '[' || before == ',' ||
               before == '{' || before == ']' || before == '}';
    }

    void code(char c) {
        failIfNonAscii(c);
        if (c == '#') {
            m_context = Context::Comment;
        } else if (c == '"' || c == '\'') {
            const bool multiLine = runOf(m_text, m_at, c) >= 3;
            m_context = c == '"' ? (multiLine ? Context::MultiLineBasic : Context::BasicString)
                                 : (multiLine ? Context::MultiLineLiteral : Context::LiteralString);
            if (multiLine) m_at += 2;
        } else if ((isDigit(c) || c == '+' || c == '-') && atTokenStart()) {
            m_context = Context::ValueRun;
        }
        ++m_at;
    }

    /// toml++ (parse_value) reads ahead from a digit or sign to the next value terminator,
    /// testing every character for white space, quotes included; a date followed by one space
    /// and a digit is read on as a date-time.
    void valueRun(char c) {
        failIfNonAscii(c);
        if (c == ' ' && m_at + 1 < m_text.size() && isDigit(m_text[m_at + 1])) {
            m_at += 2;
            return;
        }
        if (c == '#')
            m_context = Context::Comment;
        else if (isSpace(c) || c == ']' || c == '}' || c == ',')
            m_context = Context::Code;
        ++m_at;
    }

    void basicString(char c) {
        if (c == '"') m_context = Context::Code;
        // An escape: the next byte is not a closing quote (a new line is left to run()).
        m_at += c == '\\' && m_at + 1 < m_text.size() && m_text[m_at + 1] != '\n' ? 2 : 1;
    }

    void multiLineBasic(char c) {
        if (c != '\\') {
            closeOrSkip(c, '"');
            return;
        }
        // toml++ tests the character after the backslash for white space, and after white
        // space skips on (over new lines, for a line-ending backslash) testing each one.
        ++m_at;
        while (m_at < m_text.size() && isSpace(m_text[m_at])) {
            if (m_text[m_at] == '\n')
                newLine();
            else
                ++m_at;
        }
        if (m_at < m_text.size() && isNonAscii(m_text[m_at])) {
            fail("expected an ASCII character after a backslash (and the white space and new "
                 "lines it skips) in a multi-line string, found a non-ASCII character (write "
                 "it on the line before, or as \\uXXXX)");
        }
        // An escape such as \" or \\: the escaped byte is not a closing quote.
        if (m_at < m_text.size() && m_text[m_at - 1] == '\\') ++m_at;
    }

    /// In a multi-line string closed by three `quote`s: a run of three to five closes it (up to
    /// two belong to the string), a shorter run is text.
    void closeOrSkip(char c, char quote) {
        if (c != quote) {
            ++m_at;
            return;
        }
        const std::size_t run = runOf(m_text, m_at, quote);
        if (run >= 3) m_context = Context::Code;
        m_at += std::min<std::size_t>(run, 5);
    }

    std::string_view m_text;
    const std::string& m_sourceName;
    Context m_context = Context::Code;
    std::size_t m_at = 0;
    std::size_t m_lineStart = 0;
    std::size_t m_tokenStart = 0; ///< where the text begins, after a byte-order mark
    long m_line = 1;
};

} // namespace

void checkTomlCharacters(std::string_view text, const std::string& sourceName) {
    Scanner(text, sourceName).run();
}

} // namespace abrade
