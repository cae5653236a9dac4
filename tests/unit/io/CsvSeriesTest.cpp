#include "abrade/io/CsvSeries.hpp"

#include "abrade/core/Error.hpp"

#include "IoTestSupport.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <sstream>
#include <stdexcept>

namespace abrade {
namespace csv_series_test {

namespace fs = std::filesystem;

TEST(CsvSeries, IsPartialUntilFinish) {
    const fs::path directory = test::freshTestDirectory("CsvPartial");
    const fs::path path = directory / "curve.csv";
    CsvSeries series(path, {"t", "q"});
    EXPECT_EQ(series.partialPath(), directory / "curve.csv.partial");
    EXPECT_FALSE(fs::exists(path));
    EXPECT_EQ(test::readFileBytes(series.partialPath()), "t,q\n");

    const std::array<double, 2> row = {0.5, 2.0};
    series.addRow(row);
    // Flushed after every row by default: already readable by another process.
    EXPECT_EQ(test::readFileBytes(series.partialPath()), "t,q\n0.5,2\n");
    EXPECT_FALSE(fs::exists(path));

    series.finish();
    EXPECT_EQ(test::readFileBytes(path), "t,q\n0.5,2\n");
    EXPECT_EQ(test::directoryEntries(directory), std::vector<std::string>{"curve.csv"});
    EXPECT_THROW(series.addRow(row), std::logic_error);
    EXPECT_THROW(series.finish(), std::logic_error);
}

TEST(CsvSeries, WritesShortestRoundTripNumbers) {
    const fs::path directory = test::freshTestDirectory("CsvBytes");
    const std::array<double, 8> values = {0.1, -2.5,          1.0 / 3.0, 1e-300,
                                          0.0, 6.02214076e23, 5e-324,    100.0};
    {
        CsvSeries series(directory / "a.csv", {"a", "b", "c", "d", "e", "f", "g", "h"});
        series.addRow(values);
        series.finish();
    }
    const std::string expected = "a,b,c,d,e,f,g,h\n"
                                 "0.1,-2.5,0.3333333333333333,1e-300,0,6.02214076e+23,5e-324,100\n";
    EXPECT_EQ(test::readFileBytes(directory / "a.csv"), expected);

    // Independent check of the round trip: strtod gives back every double bit for bit.
    std::istringstream lines(test::readFileBytes(directory / "a.csv"));
    std::string header, row, field;
    std::getline(lines, header);
    std::getline(lines, row);
    std::istringstream fields(row);
    for (const double value : values) {
        ASSERT_TRUE(std::getline(fields, field, ','));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(std::strtod(field.c_str(), nullptr)),
                  std::bit_cast<std::uint64_t>(value))
            << field;
    }
}

TEST(CsvSeries, SameDoublesGiveSameBytes) {
    const fs::path directory = test::freshTestDirectory("CsvSame");
    for (const char* name : {"one.csv", "two.csv"}) {
        CsvSeries series(directory / name, {"x", "y"});
        for (int i = 0; i < 50; ++i) {
            const std::array<double, 2> row = {i * 0.1, 1.0 / (i + 1)};
            series.addRow(row);
        }
        series.finish();
    }
    EXPECT_EQ(test::readFileBytes(directory / "one.csv"),
              test::readFileBytes(directory / "two.csv"));
}

TEST(CsvSeries, RejectsRowOfWrongLength) {
    const fs::path directory = test::freshTestDirectory("CsvWrongLength");
    CsvSeries series(directory / "c.csv", {"a", "b", "c"});
    const std::array<double, 2> shortRow = {1, 2};
    const std::array<double, 4> longRow = {1, 2, 3, 4};
    EXPECT_THROW(series.addRow(shortRow), std::invalid_argument);
    EXPECT_THROW(series.addRow(longRow), std::invalid_argument);
    EXPECT_EQ(series.rowCount(), 0U);
    EXPECT_EQ(test::readFileBytes(series.partialPath()), "a,b,c\n");
}

TEST(CsvSeries, RejectsBadColumnNames) {
    const fs::path directory = test::freshTestDirectory("CsvColumns");
    EXPECT_THROW(CsvSeries(directory / "a.csv", {}), std::invalid_argument);
    EXPECT_THROW(CsvSeries(directory / "b.csv", {"a,b"}), std::invalid_argument);
    EXPECT_THROW(CsvSeries(directory / "c.csv", {""}), std::invalid_argument);
    EXPECT_THROW(CsvSeries(directory / "d.csv", {"line\nbreak"}), std::invalid_argument);
}

TEST(CsvSeries, FlushesEveryGivenNumberOfRows) {
    const fs::path directory = test::freshTestDirectory("CsvFlushEvery");
    CsvSeries series(directory / "f.csv", {"v"});
    EXPECT_EQ(series.flushEveryRows(), 1U);
    EXPECT_THROW(series.setFlushEveryRows(0), std::invalid_argument);
    series.setFlushEveryRows(3);
    const std::array<double, 1> one = {1}, two = {2}, three = {3};
    series.addRow(one);
    series.addRow(two);
    EXPECT_EQ(test::readFileBytes(series.partialPath()), "v\n");
    series.addRow(three);
    EXPECT_EQ(test::readFileBytes(series.partialPath()), "v\n1\n2\n3\n");
}

TEST(CsvSeries, UnfinishedSeriesKeepsItsRowsAsPartial) {
    const fs::path directory = test::freshTestDirectory("CsvUnfinished");
    {
        CsvSeries series(directory / "u.csv", {"v"});
        series.setFlushEveryRows(10);
        const std::array<double, 1> row = {7.25};
        series.addRow(row);
        CsvSeries moved(std::move(series));
        moved.addRow(row);
    }
    EXPECT_EQ(test::directoryEntries(directory), std::vector<std::string>{"u.csv.partial"});
    EXPECT_EQ(test::readFileBytes(directory / "u.csv.partial"), "v\n7.25\n7.25\n");
}

TEST(CsvSeries, MissingDirectoryGivesInputErrorNamingThePath) {
    const fs::path path = test::freshTestDirectory("CsvMissing") / "absent" / "c.csv";
    try {
        CsvSeries series(path, {"v"});
        FAIL() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
    }
}

} // namespace csv_series_test
} // namespace abrade
