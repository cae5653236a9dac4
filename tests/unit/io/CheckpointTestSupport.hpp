#pragma once
/// Test helpers: the checkpoint container parsed and assembled from its description in
/// docs/checkpoint-format.md, independently of CheckpointWriter and CheckpointReader, so
/// that tests can check the layout and build damaged files whose checksum still holds.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace abrade::test {

/// One section of a checkpoint file: its name and payload bytes.
struct RawSection {
    std::string name;
    std::string payload;
    std::size_t payloadOffset = 0; ///< in the parsed file (not used when assembling)
};

/// A checkpoint file taken apart.
struct RawCheckpoint {
    std::uint32_t version = 0;
    std::vector<RawSection> sections;
};

/// Parses `bytes` by the documented layout; throws std::runtime_error if it does not match
/// (magic, declared size, checksum, section table).
RawCheckpoint parseCheckpoint(std::string_view bytes);

/// The bytes of a file holding `checkpoint`, checksum included.
std::string assembleCheckpoint(const RawCheckpoint& checkpoint);

/// The payload of the named section (throws std::runtime_error if there is none).
std::string& payloadOf(RawCheckpoint& checkpoint, std::string_view name);

/// The little-endian unsigned integer of `bytes` bytes at `offset` of `data`.
std::uint64_t littleEndianAt(std::string_view data, std::size_t offset, int bytes);

/// Overwrites `bytes` bytes at `offset` of `data` with `value`, little-endian.
void putLittleEndian(std::string& data, std::size_t offset, std::uint64_t value, int bytes);

} // namespace abrade::test
