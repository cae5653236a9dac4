#include "abrade/config/TomlCharacters.hpp"
#include "support/InputErrorMessage.hpp"

#include <gtest/gtest.h>

#include <string>

namespace abrade {
namespace toml_characters_test {

using test::inputErrorMessage;

constexpr const char* kSource = "chars.toml";

/// The message for `text`, which must be refused.
std::string refusal(const std::string& text) {
    return inputErrorMessage([&] { checkTomlCharacters(text, kSource); });
}

TEST(TomlCharacters, LeavesNonAsciiInStringsAndCommentsToToml) {
    // e-grave U+00E8 and section sign U+00A7: code points toml++ 3.3.0 mis-classifies.
    const std::string accepted[] = {
        "# gr\xc3\xa8s\n",
        "name = \"gr\xc3\xa8s\"  # \xc2\xa7\n",
        "name = 'gr\xc3\xa8s'\n",
        "s = \"\"\"\ngr\xc3\xa8s\n\xc2\xa7\"\"\"\n",
        "s = '''\n\xc2\xa7\n'''\n",
        "s = \"a\\\"\xc3\xa8\"\n",            // an escaped quote does not close
        "s = \"\"\"a\\\\\n\xc2\xa7\"\"\"\n",  // \\ then a new line: no continuation
        "s = \"\"\"a\"\"\"\"\" # \xc3\xa8\n", // five quotes: two belong to the string
        "\xef\xbb\xbf# a byte-order mark first\n",
        "x = [1, \"\xc3\xa8\"]\ny = [1,'\xc3\xa8']\n",   // a value run ends at ' ' and ','
        "x = 1 # \xc3\xa8\ny = {a=-1,b=\"\xc3\xa8\"}\n", // ... and at '#' and '}'
        "a1 = \"\xc3\xa8\"\n",                           // a digit inside a key starts no run
    };
    for (const std::string& text : accepted) {
        SCOPED_TRACE(text);
        EXPECT_NO_THROW(checkTomlCharacters(text, kSource));
    }
}

TEST(TomlCharacters, RefusesNonAsciiOutsideStringsAtItsLineAndColumn) {
    struct Case {
        std::string text, where;
    };
    const Case cases[] = {
        {"\xc3\xa9", ":1:1:"},                    // found by fuzzing
        {"\xef\xbb\xaf# expect: ...\n", ":1:1:"}, // U+FEEF, found by fuzzing
        {"a = 1 \xc3\xa9\n", ":1:7:"},
        {"a = \"\xc3\xa9\" \xc3\xbc\n", ":1:9:"}, // columns count characters
        {"a = 'x\\' \xc3\xa9\n", ":1:10:"},       // a literal string has no escapes
        {"s = \"\"\"\nx\n\"\"\"\n\xc3\xa9", ":4:1:"},
        {"s = \"\"\"a\"\"\"\xc3\xa9\n", ":1:12:"},
        {"a = \"x\n\xc3\xa9\n", ":2:1:"},              // a basic string ends at the line
        {"x = 0\'\'\'C\'\xef\xb1\xbf# e\n", ":1:11:"}, // found by fuzzing: a value run
        {"x = -\"\xc3\xa9\"\n", ":1:7:"},
        {"x = 1[\"\xc3\xa9\"]\n", ":1:8:"},
        {"x = 1979-05-27 0\"\xc3\xa9\"\n", ":1:18:"}, // a date-time read on after a space
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const std::string message = refusal(c.text);
        EXPECT_EQ(
            message.rfind(std::string(kSource) + c.where + " invalid TOML: expected ASCII", 0), 0u)
            << message;
    }
}

TEST(TomlCharacters, RefusesNonAsciiAfterABackslashInAMultiLineString) {
    // toml++ issue #190: the character after a backslash, and the first after the white space
    // that a line-ending backslash skips, are tested for white space.
    const std::string texts[] = {
        "s = \"\"\"\\\n\xc2\xa7\"\"\"\n",
        "s = \"\"\"x\\  \r\n\n  \xc2\xa7\"\"\"",
        "s = \"\"\"\\\xc3\xa9\"\"\"",
        "s = \"\"\"\\ \xc3\xa9\"\"\"",
    };
    for (const std::string& text : texts) {
        SCOPED_TRACE(text);
        const std::string message = refusal(text);
        EXPECT_NE(message.find("after a backslash"), std::string::npos) << message;
    }
    EXPECT_EQ(refusal(texts[1]).rfind("chars.toml:3:3:", 0), 0u);
}

} // namespace toml_characters_test
} // namespace abrade
