#pragma once
/// Reading a whole text file that may be gzip-compressed.

#include <filesystem>
#include <string>

namespace abrade {

/// The whole content of the file `path`, decompressed if it is gzip (zlib's gzread reads a
/// file that is not gzip as it is, so one call serves both). The content is held in memory:
/// the readers that use it take files of a few megabytes. Throws InputError
/// "PATH: cannot open: <strerror>" or "PATH: cannot read: <what>" (a read error, or a corrupt
/// or truncated gzip stream).
std::string readPlainOrGzipFile(const std::filesystem::path& path);

} // namespace abrade
