#pragma once
/// Writing a checkpoint: named sections of typed values, stored in one file with a header and
/// a CRC-32 (docs/checkpoint-format.md), written atomically.

#include "abrade/io/CheckpointFormat.hpp"

#include <cstring>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace abrade {

/// The content of one section: values appended in order, each as documented in
/// docs/checkpoint-format.md ("Values"). Read back in the same order by
/// CheckpointSectionReader.
class CheckpointSectionWriter {
public:
    /// A scalar: its little-endian bytes.
    template <CheckpointScalar T> void write(T value) { append(&value, sizeof(T)); }
    /// A bool: one byte, 0 or 1.
    void write(bool value) { write(std::uint8_t(value ? 1 : 0)); }
    /// x, y, z as three doubles.
    void write(const Vec3& value) { append(value.data(), sizeof(Vec3)); }
    /// x, y, z, w (Eigen's coefficient order) as four doubles.
    void write(const Quat& value) { append(value.coeffs().data(), sizeof(Quat)); }
    /// A u64 byte count, then the bytes.
    void write(std::string_view text);
    /// A u8 flag (1: present), then the value if present.
    template <class T> void write(const std::optional<T>& value) {
        write(value.has_value());
        if (value) write(*value);
    }
    /// A u64 element count, then the elements' bytes.
    template <CheckpointElement T> void write(const std::vector<T>& values) {
        write(std::uint64_t(values.size()));
        append(values.data(), values.size() * sizeof(T));
    }

    /// The bytes written so far.
    const std::string& bytes() const { return m_bytes; }

private:
    void append(const void* data, std::size_t size);

    std::string m_bytes;
};

/// A checkpoint being assembled in memory: sections in the order they are added, then written
/// to a file in one go. Each layer adds its own sections; names are unique.
class CheckpointWriter {
public:
    /// Starts a section named `name` (1–255 printable ASCII characters, no space) and returns
    /// its writer, which stays valid as long as this object. Throws std::invalid_argument for
    /// a bad or repeated name.
    CheckpointSectionWriter& section(std::string_view name);

    /// Writes the checkpoint to `path` atomically (io/AtomicFile.hpp: the old file or the new
    /// one, never a mix). Throws InputError naming the file if it cannot be written.
    void write(const std::filesystem::path& path) const;

private:
    std::string encode() const;

    // A deque: references to its elements survive push_back.
    std::deque<std::pair<std::string, CheckpointSectionWriter>> m_sections;
};

} // namespace abrade
