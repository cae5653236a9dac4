#include "abrade/io/GzFile.hpp"

#include "abrade/core/Error.hpp"

#include <array>
#include <cerrno>
#include <fmt/format.h>
#include <memory>
#include <system_error>
#include <zlib.h>

namespace abrade {

std::string readPlainOrGzipFile(const std::filesystem::path& path) {
    errno = 0;
    const std::unique_ptr<gzFile_s, int (*)(gzFile)> file(gzopen(path.c_str(), "rb"), gzclose);
    if (file == nullptr) {
        // errno is 0 when zlib itself failed (out of memory).
        throw InputError(fmt::format("{}: cannot open: {}", path.string(),
                                     errno != 0 ? std::generic_category().message(errno)
                                                : std::string("zlib could not allocate")));
    }
    gzbuffer(file.get(), 128 * 1024);
    std::string text;
    std::array<char, 64 * 1024> chunk{};
    while (true) {
        const int count = gzread(file.get(), chunk.data(), static_cast<unsigned>(chunk.size()));
        // A truncated or corrupt stream sets the error after returning what it could decode.
        int zlibError = Z_OK;
        const char* message = gzerror(file.get(), &zlibError);
        if (count < 0 || zlibError != Z_OK) {
            const std::string what = zlibError == Z_ERRNO ? std::generic_category().message(errno)
                                                          : std::string(message);
            throw InputError(fmt::format("{}: cannot read: {}", path.string(), what));
        }
        if (count == 0) return text;
        text.append(chunk.data(), static_cast<std::size_t>(count));
    }
}

} // namespace abrade
