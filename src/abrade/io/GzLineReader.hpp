#pragma once
/// Line-by-line reading of a text file that may be gzip-compressed.

#include <filesystem>
#include <string>

namespace abrade {

/// Reads a plain or gzip file line by line through zlib (gzopen reads a file that is not
/// gzip as it is, so one path serves both). Counts lines for error messages. Owns the zlib
/// handle; not copyable or movable.
class GzLineReader {
public:
    /// Opens `path`; throws InputError "PATH: cannot open: <strerror>" if it cannot.
    explicit GzLineReader(std::filesystem::path path);
    /// Closes the file.
    ~GzLineReader();
    GzLineReader(const GzLineReader&) = delete;
    GzLineReader& operator=(const GzLineReader&) = delete;

    /// Reads the next line into `line` without its line break ("\n" or "\r\n"); returns
    /// false at the end of the file. Throws InputError "PATH:LINE: ..." for a read error or a
    /// corrupt or truncated gzip stream.
    bool nextLine(std::string& line);
    /// Number of the line last returned by nextLine() (1-based; 0 before the first).
    long lineNumber() const { return m_lineNumber; }
    /// The file read.
    const std::filesystem::path& path() const { return m_path; }

private:
    std::filesystem::path m_path;
    // gzFile is a pointer to zlib's opaque state; kept as void* so zlib.h stays out of the
    // header.
    void* m_file = nullptr;
    long m_lineNumber = 0;
};

} // namespace abrade
