#include "abrade/io/Base64.hpp"

#include <cstdint>

namespace abrade {

std::string encodeBase64(std::span<const std::byte> bytes) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    // Whole groups: 3 bytes -> 24 bits -> 4 characters of 6 bits (RFC 4648 §4).
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t group = std::to_integer<std::uint32_t>(bytes[i]) << 16 |
                                    std::to_integer<std::uint32_t>(bytes[i + 1]) << 8 |
                                    std::to_integer<std::uint32_t>(bytes[i + 2]);
        out.push_back(kAlphabet[group >> 18 & 0x3f]);
        out.push_back(kAlphabet[group >> 12 & 0x3f]);
        out.push_back(kAlphabet[group >> 6 & 0x3f]);
        out.push_back(kAlphabet[group & 0x3f]);
    }
    // A last group of 1 or 2 bytes is zero-padded to 4 characters ending in '=' or '=='.
    const std::size_t rest = bytes.size() - i;
    if (rest > 0) {
        std::uint32_t group = std::to_integer<std::uint32_t>(bytes[i]) << 16;
        if (rest == 2) group |= std::to_integer<std::uint32_t>(bytes[i + 1]) << 8;
        out.push_back(kAlphabet[group >> 18 & 0x3f]);
        out.push_back(kAlphabet[group >> 12 & 0x3f]);
        out.push_back(rest == 2 ? kAlphabet[group >> 6 & 0x3f] : '=');
        out.push_back('=');
    }
    return out;
}

} // namespace abrade
