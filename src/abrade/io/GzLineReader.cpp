#include "abrade/io/GzLineReader.hpp"

#include "abrade/core/Error.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <system_error>
#include <zlib.h>

namespace abrade {
namespace {

gzFile handle(void* file) {
    return static_cast<gzFile>(file);
}

} // namespace

GzLineReader::GzLineReader(std::filesystem::path path) : m_path(std::move(path)) {
    errno = 0;
    gzFile file = gzopen(m_path.c_str(), "rb");
    if (file == nullptr) {
        // errno is 0 when zlib itself failed (out of memory).
        throw InputError(fmt::format("{}: cannot open: {}", m_path.string(),
                                     errno != 0 ? std::generic_category().message(errno)
                                                : std::string("zlib could not allocate")));
    }
    m_file = file;
    gzbuffer(file, 128 * 1024);
}

GzLineReader::~GzLineReader() {
    gzclose(handle(m_file));
}

bool GzLineReader::nextLine(std::string& line) {
    line.clear();
    std::array<char, 4096> chunk{};
    bool readAny = false;
    // gzgets stops after a newline or when the chunk is full: a long line takes several calls.
    while (gzgets(handle(m_file), chunk.data(), static_cast<int>(chunk.size())) != nullptr) {
        readAny = true;
        line.append(chunk.data());
        if (!line.empty() && line.back() == '\n') break;
    }
    int zlibError = Z_OK;
    const char* message = gzerror(handle(m_file), &zlibError);
    if (zlibError != Z_OK) {
        const std::string text =
            zlibError == Z_ERRNO ? std::generic_category().message(errno) : std::string(message);
        throw InputError(
            fmt::format("{}:{}: cannot read: {}", m_path.string(), m_lineNumber + 1, text));
    }
    if (!readAny) return false;
    ++m_lineNumber;
    if (!line.empty() && line.back() == '\n') line.pop_back();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
}

} // namespace abrade
