#pragma once
/// Files that are either absent, the old version, or the complete new version: never half
/// written, whatever happens to the process or the machine while they are written.

#include "abrade/io/FdOutputBuffer.hpp"

#include <filesystem>
#include <ostream>
#include <string_view>

namespace abrade {

/// Writes a file through a temporary `<path>.tmp.<pid>` in the same directory and renames it
/// onto `path` at commit(), so readers see the old file or the new one, never a mix.
/// Every failure (missing or unwritable directory, full disk) throws InputError naming the
/// file and the OS error text. Not copyable or movable: the stream refers to the buffer.
class AtomicFileWriter {
public:
    /// Creates the temporary file next to `path`; throws InputError if it cannot.
    explicit AtomicFileWriter(std::filesystem::path path);
    /// Removes the temporary file unless commit() succeeded.
    ~AtomicFileWriter();
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

    /// The stream to write the content to. A failed write throws InputError from the
    /// insertion itself (badbit is in the stream's exception mask).
    std::ostream& stream() { return m_stream; }
    /// Flushes, fsyncs the file, renames it onto path() and fsyncs the directory, so the new
    /// file survives a power cut. Throws InputError; a second call is a logic error.
    void commit();
    /// The final file.
    const std::filesystem::path& path() const { return m_path; }
    /// The temporary file written until commit().
    const std::filesystem::path& temporaryPath() const { return m_temporaryPath; }

private:
    std::filesystem::path m_path;
    std::filesystem::path m_temporaryPath;
    FdOutputBuffer m_buffer;
    std::ostream m_stream;
    bool m_committed = false;
};

/// Writes `content` to `path` through an AtomicFileWriter. Throws InputError.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// rename(2) `from` onto `to`, then fsync the directory of `to` so that the rename itself is
/// on the disk. Both must be in the same file system. Throws InputError naming both paths.
void renameDurably(const std::filesystem::path& from, const std::filesystem::path& to);

} // namespace abrade
