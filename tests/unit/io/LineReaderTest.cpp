#include "abrade/io/LineReader.hpp"
#include "support/InputErrorMessage.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

namespace abrade {
namespace line_reader_test {

/// Every line of `text`, read to the end.
std::vector<std::string> linesOf(std::string_view text) {
    LineReader reader(text, "t.txt");
    std::vector<std::string> lines;
    std::string_view line;
    while (reader.nextLine(line)) {
        lines.emplace_back(line);
        EXPECT_EQ(reader.lineNumber(), static_cast<long>(lines.size()));
    }
    return lines;
}

TEST(LineReader, SplitsAtNewLinesAndDropsACarriageReturnBeforeThem) {
    using Lines = std::vector<std::string>;
    EXPECT_EQ(linesOf(""), Lines{});
    EXPECT_EQ(linesOf("\n"), Lines{""});
    EXPECT_EQ(linesOf("a\r\n\nb"), (Lines{"a", "", "b"}));
    EXPECT_EQ(linesOf("a\rb\r\r\n"), (Lines{"a\rb\r"}));
    EXPECT_EQ(linesOf(std::string_view("x\0y\n", 4)), Lines{std::string("x\0y", 3)});
}

TEST(LineReader, FailNamesTheSourceAndLine) {
    LineReader reader("a\nb\n", "t.txt");
    std::string_view line;
    ASSERT_TRUE(reader.nextLine(line));
    ASSERT_TRUE(reader.nextLine(line));
    EXPECT_EQ(test::inputErrorMessage([&] { reader.fail("bad"); }), "t.txt:2: bad");
    EXPECT_EQ(test::inputErrorMessage([&] { reader.fail(1, "worse"); }), "t.txt:1: worse");
    EXPECT_FALSE(reader.nextLine(line));
    EXPECT_EQ(reader.lineNumber(), 2);
}

} // namespace line_reader_test
} // namespace abrade
