#pragma once
/// Reading a checkpoint written by CheckpointWriter: the whole file is checked (magic,
/// version, sizes, CRC-32) before any section is handed out (docs/checkpoint-format.md).

#include "abrade/io/CheckpointFormat.hpp"

#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace abrade {

/// Reads the values of one section in the order they were written. Every read that would
/// go past the end of the section, and finish() with bytes left over, throws InputError
/// "<file>: section '<name>' has the wrong size: ...". Refers to the bytes of the
/// CheckpointReader that made it, which must outlive it.
class CheckpointSectionReader {
public:
    /// A scalar.
    template <CheckpointScalar T> void read(T& value) { take(&value, sizeof(T), "a value"); }
    /// A bool; a byte other than 0 or 1 throws InputError.
    void read(bool& value);
    /// Three doubles.
    void read(Vec3& value) { take(value.data(), sizeof(Vec3), "a vector"); }
    /// Four doubles, x y z w.
    void read(Quat& value) { take(value.coeffs().data(), sizeof(Quat), "a quaternion"); }
    /// A u64 byte count and the bytes; the count is checked against the section first.
    void read(std::string& text);
    /// A u8 flag (0 or 1) and the value if present.
    template <class T> void read(std::optional<T>& value) {
        bool present = false;
        read(present);
        value.reset();
        if (present) read(value.emplace());
    }
    /// A u64 element count and the elements; the count is checked against the bytes left in
    /// the section before anything is allocated.
    template <CheckpointElement T> void read(std::vector<T>& values) {
        const std::size_t n = readCount(sizeof(T));
        values.resize(n);
        take(values.data(), n * sizeof(T), "array elements");
    }
    /// The value of type T read next.
    template <class T> T read() {
        T value{};
        read(value);
        return value;
    }

    /// A u64 count of items that follow, each of at least `itemBytes` bytes (> 0): throws
    /// InputError (wrong size) if the rest of the section is too short for them, so the
    /// caller may allocate that many.
    std::size_t readCount(std::size_t itemBytes);
    /// Bytes not read yet.
    std::size_t remaining() const { return m_bytes.size() - m_at; }
    /// Throws InputError (wrong size) unless every byte of the section has been read.
    void finish() const;
    /// Throws InputError "<file>: section '<name>' is corrupted: <what>" (for checks of the
    /// values read, e.g. an index out of range).
    [[noreturn]] void fail(std::string_view what) const;

private:
    friend class CheckpointReader;
    CheckpointSectionReader(const std::filesystem::path& file, std::string_view name,
                            std::string_view bytes, std::size_t fileOffset)
        : m_file(&file), m_name(name), m_bytes(bytes), m_fileOffset(fileOffset) {}
    void take(void* out, std::size_t size, std::string_view what);

    const std::filesystem::path* m_file;
    std::string_view m_name;
    std::string_view m_bytes;
    std::size_t m_fileOffset; ///< of the first payload byte, for messages
    std::size_t m_at = 0;
};

/// A checkpoint file, read and verified at construction. Throws InputError naming the file
/// and the defect: it cannot be opened; it is not an abrade checkpoint (magic); its version is
/// not kCheckpointVersion; it is truncated (the message says at which offset and in which
/// section); it has bytes past its declared end, a section table that does not add up, or a
/// checksum mismatch ("corrupted"). Holds the whole file in memory. Not copyable or movable:
/// its section readers refer to it.
class CheckpointReader {
public:
    explicit CheckpointReader(std::filesystem::path path);
    CheckpointReader(const CheckpointReader&) = delete;
    CheckpointReader& operator=(const CheckpointReader&) = delete;

    /// The file read.
    const std::filesystem::path& path() const { return m_path; }
    /// True if the file has a section of that name.
    bool hasSection(std::string_view name) const;
    /// The section names, in file order.
    std::vector<std::string> sectionNames() const;
    /// A reader of the named section; throws InputError "<file>: missing section '<name>'".
    CheckpointSectionReader section(std::string_view name) const;

private:
    struct Entry {
        std::string name;
        std::size_t offset; ///< first payload byte
        std::size_t size;   ///< payload bytes
    };

    std::filesystem::path m_path;
    std::string m_bytes;
    std::vector<Entry> m_sections;
};

} // namespace abrade
