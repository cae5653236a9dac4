#pragma once
/// The checkpoint file layout shared by CheckpointWriter and CheckpointReader
/// (docs/checkpoint-format.md gives it byte by byte).

#include "abrade/core/Types.hpp"

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>
#include <type_traits>

namespace abrade {

// Values are written as the bytes of the host's integers and IEEE-754 doubles; the format is
// little-endian, so a big-endian host would need byte swapping, which is not written.
static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");
static_assert(std::numeric_limits<Real>::is_iec559 && sizeof(Real) == 8,
              "checkpoints store Real as IEEE-754 binary64");

/// The first 8 bytes of every checkpoint file.
inline constexpr std::array<char, 8> kCheckpointMagic = {'A', 'B', 'R', 'A', 'D', 'E', 'C', 'K'};
/// The format version written, and the only one read. Bump it whenever the container or
/// what any section holds changes (a reader refuses other versions).
inline constexpr std::uint32_t kCheckpointVersion = 2;
/// Header: magic (8), version u32, section count u32, file size u64.
inline constexpr std::size_t kCheckpointHeaderBytes = 24;
/// Offset of the version in the header.
inline constexpr std::size_t kCheckpointVersionOffset = 8;
/// Offset of the section count in the header.
inline constexpr std::size_t kCheckpointCountOffset = 12;
/// Offset of the total file size in the header.
inline constexpr std::size_t kCheckpointSizeOffset = 16;
/// The trailing CRC-32 (zlib's) of every byte before it.
inline constexpr std::size_t kCheckpointChecksumBytes = 4;
/// Longest section name, bytes (names are printable ASCII without spaces).
inline constexpr std::size_t kCheckpointMaxNameBytes = 255;

/// The CRC-32 of `bytes`: zlib's crc32 (the ISO-HDLC / PKZIP CRC, reflected polynomial
/// 0xEDB88320), as crc32(0, bytes) gives it.
std::uint32_t checkpointChecksum(std::string_view bytes);

/// True for element types a section stores as their raw bytes: trivially copyable types
/// without padding (their indeterminate padding bytes would otherwise reach the file), and
/// Eigen's Vec3 and Quat (contiguous Reals: Eigen does not declare them trivially
/// copyable). A layer may opt a struct of plain numbers in with a specialisation next to a
/// static_assert on its size, visible wherever the struct is written or read.
template <class T> inline constexpr bool kCheckpointBytes = std::is_trivially_copyable_v<T>;
template <> inline constexpr bool kCheckpointBytes<Vec3> = true;
template <> inline constexpr bool kCheckpointBytes<Quat> = true;
static_assert(sizeof(Vec3) == 3 * sizeof(Real) && sizeof(Quat) == 4 * sizeof(Real));

/// Integer, floating-point and enumeration scalars, written as their bytes (bool apart: it
/// is one byte, 0 or 1, checked when read).
template <class T>
concept CheckpointScalar = (std::is_arithmetic_v<T> || std::is_enum_v<T>)&&!std::is_same_v<T, bool>;

/// Element types of a vector a section stores: kCheckpointBytes ones other than bool.
template <class T>
concept CheckpointElement = kCheckpointBytes<T> && !std::is_same_v<T, bool>;

} // namespace abrade
