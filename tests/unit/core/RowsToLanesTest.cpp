// Rows of numbers turned into lanes (core/RowsToLanes.hpp): lane j of vector c holds number c of
// row j, for every c and j, each number distinct so that a misplaced one shows.

#include "abrade/core/RowsToLanes.hpp"

#include <gtest/gtest.h>

namespace abrade {
namespace rows_to_lanes_test {

// Number c of row j: distinct for every (j, c).
Real number(int j, int c) {
    return 10 * j + c + 0.5;
}

TEST(RowsToLanes, RowsOfFourBecomeFourVectorsOfEightLanes) {
    Real records[8][4];
    Row4 rows[8];
    for (int j = 0; j < 8; ++j) {
        for (int c = 0; c < 4; ++c)
            records[j][c] = number(j, c);
        loadRow(records[j], rows[j]);
    }
    alignas(64) Real lanes[4][8] = {};
    rowsToLanes(rows, lanes[0], lanes[1], lanes[2], lanes[3]);
    for (int c = 0; c < 4; ++c)
        for (int j = 0; j < 8; ++j)
            EXPECT_EQ(lanes[c][j], number(j, c)) << "number " << c << " of row " << j;
}

TEST(RowsToLanes, RowsOfTwoBecomeTwoVectorsOfEightLanes) {
    Real records[8][2];
    Row2 rows[8];
    for (int j = 0; j < 8; ++j) {
        for (int c = 0; c < 2; ++c)
            records[j][c] = number(j, c);
        loadRow(records[j], rows[j]);
    }
    alignas(64) Real lanes[2][8] = {};
    rowsToLanes(rows, lanes[0], lanes[1]);
    for (int c = 0; c < 2; ++c)
        for (int j = 0; j < 8; ++j)
            EXPECT_EQ(lanes[c][j], number(j, c)) << "number " << c << " of row " << j;
}

// A row is read from any address: the records of the spheres are 4 and 6 numbers long, so most
// rows of the motion store do not start on a vector's alignment.
TEST(RowsToLanes, ARowIsReadFromAnUnalignedAddress) {
    alignas(64) Real numbers[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    Row4 row;
    loadRow(numbers + 1, row);
    for (int c = 0; c < 4; ++c)
        EXPECT_EQ(row[c], numbers[1 + c]);
}

} // namespace rows_to_lanes_test
} // namespace abrade
