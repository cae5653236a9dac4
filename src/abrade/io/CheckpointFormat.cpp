#include "abrade/io/CheckpointFormat.hpp"

#include <zlib.h>

#include <algorithm>

namespace abrade {

std::uint32_t checkpointChecksum(std::string_view bytes) {
    // crc32 takes a uInt length: feed it in pieces that fit.
    constexpr std::size_t kPiece = std::size_t(1) << 30;
    uLong crc = crc32(0L, Z_NULL, 0);
    for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
        const std::size_t n = std::min(kPiece, bytes.size() - at);
        crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), uInt(n));
    }
    return std::uint32_t(crc);
}

} // namespace abrade
