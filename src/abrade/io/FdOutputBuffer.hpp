#pragma once
/// A stream buffer that writes to a POSIX file descriptor and turns every failed system call
/// into an InputError naming the file and the OS error text.

#include <cstddef>
#include <filesystem>
#include <streambuf>
#include <string_view>
#include <vector>

namespace abrade {

/// Output stream buffer over a file it opens itself (created or truncated, mode 0666 less the
/// umask). Unlike std::filebuf it keeps the errno of a failed write, so that a full disk is
/// reported as such. Every failure throws InputError "cannot <op> 'PATH': <strerror>"; used
/// through a std::ostream, set `exceptions(std::ios::badbit)` on the stream so that the error
/// reaches the caller. Owns the descriptor; the destructor closes it without flushing, so
/// bytes not yet flushed are dropped (callers flush or close explicitly).
class FdOutputBuffer final : public std::streambuf {
public:
    /// Bytes held in memory before a write(2) hands them to the OS.
    static constexpr std::size_t kCapacity = 64 * 1024;

    /// Opens (creates or truncates) `path` for writing; throws InputError if it cannot.
    explicit FdOutputBuffer(std::filesystem::path path);
    /// Closes the descriptor, ignoring errors and dropping unflushed bytes.
    ~FdOutputBuffer() override;
    FdOutputBuffer(const FdOutputBuffer&) = delete;
    FdOutputBuffer& operator=(const FdOutputBuffer&) = delete;

    /// The file written.
    const std::filesystem::path& path() const { return m_path; }
    /// Appends `text` (buffered); throws InputError if a write to the OS fails.
    void write(std::string_view text);
    /// Hands every buffered byte to the OS (it then survives a crash of this process, not a
    /// power cut); throws InputError.
    void flushToOs();
    /// flushToOs(), then fsync(2): the bytes are on the disk. Throws InputError.
    void syncToDisk();
    /// flushToOs(), then close(2); later writes are a logic error. Throws InputError.
    void close();

protected:
    int_type overflow(int_type ch) override;
    std::streamsize xsputn(const char* data, std::streamsize count) override;
    int sync() override;

private:
    void writeAll(const char* data, std::size_t size);
    void requireOpen() const;
    [[noreturn]] void fail(std::string_view operation, int errorNumber) const;

    std::filesystem::path m_path;
    int m_fd = -1;
    std::vector<char> m_buffer;
};

} // namespace abrade
