#include "abrade/io/Base64.hpp"

#include "IoTestSupport.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <span>
#include <string>

namespace abrade {
namespace base64_test {

std::string encodeText(std::string_view text) {
    return encodeBase64(std::as_bytes(std::span<const char>(text.data(), text.size())));
}

// The test vectors of RFC 4648 §10 cover every padding case.
TEST(Base64, MatchesRfc4648Vectors) {
    EXPECT_EQ(encodeText(""), "");
    EXPECT_EQ(encodeText("f"), "Zg==");
    EXPECT_EQ(encodeText("fo"), "Zm8=");
    EXPECT_EQ(encodeText("foo"), "Zm9v");
    EXPECT_EQ(encodeText("foob"), "Zm9vYg==");
    EXPECT_EQ(encodeText("fooba"), "Zm9vYmE=");
    EXPECT_EQ(encodeText("foobar"), "Zm9vYmFy");
}

TEST(Base64, DoublesRoundTripBitForBit) {
    const double quietNan = std::numeric_limits<double>::quiet_NaN();
    // Every kind of double, with a NaN payload that only a bit-exact path keeps.
    std::vector<double> values = {
        0.0,
        -0.0,
        1.0 / 3.0,
        -2.5e-7,
        std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::max(),
        std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(),
        std::bit_cast<double>(std::bit_cast<std::uint64_t>(quietNan) | 0x1234)};
    std::mt19937_64 random(42);
    for (int i = 0; i < 200; ++i)
        values.push_back(std::bit_cast<double>(random()));

    // Every prefix length, so that all three remainders of bytes mod 3 occur.
    for (std::size_t count = 0; count <= values.size(); ++count) {
        const std::span<const double> prefix(values.data(), count);
        const std::vector<std::byte> decoded =
            test::decodeBase64(encodeBase64(std::as_bytes(prefix)));
        ASSERT_EQ(decoded.size(), count * sizeof(double));
        const std::vector<double> back = test::valuesOf<double>(decoded);
        for (std::size_t i = 0; i < count; ++i) {
            ASSERT_EQ(std::bit_cast<std::uint64_t>(back[i]),
                      std::bit_cast<std::uint64_t>(values[i]))
                << "double " << i << " of " << count;
        }
    }
}

TEST(Base64, ArbitraryBytesRoundTrip) {
    std::mt19937 random(7);
    for (std::size_t size = 0; size < 100; ++size) {
        std::vector<std::byte> bytes(size);
        for (std::byte& b : bytes)
            b = std::byte(random() & 0xff);
        const std::string text = encodeBase64(bytes);
        EXPECT_EQ(text.size(), (size + 2) / 3 * 4);
        EXPECT_EQ(test::decodeBase64(text), bytes) << "size " << size;
    }
}

} // namespace base64_test
} // namespace abrade
