#include "abrade/io/AtomicFile.hpp"

#include "abrade/core/Error.hpp"

#include <cerrno>
#include <fcntl.h>
#include <fmt/format.h>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace abrade {
namespace {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
    std::filesystem::path temporary = path;
    temporary += fmt::format(".tmp.{}", ::getpid());
    return temporary;
}

std::string osErrorText(int errorNumber) {
    return std::generic_category().message(errorNumber);
}

} // namespace

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path)
    : m_path(std::move(path)), m_temporaryPath(temporaryPathFor(m_path)), m_buffer(m_temporaryPath),
      m_stream(&m_buffer) {
    m_stream.exceptions(std::ios::badbit);
}

AtomicFileWriter::~AtomicFileWriter() {
    // The descriptor is closed by m_buffer's destructor; unlinking an open file is fine.
    if (!m_committed) ::unlink(m_temporaryPath.c_str());
}

void AtomicFileWriter::commit() {
    if (m_committed) {
        throw std::logic_error(fmt::format("'{}' is already committed", m_path.string()));
    }
    // A write that failed earlier, whose exception the caller swallowed, must not be
    // committed as if the content were complete.
    if (!m_stream) {
        throw InputError(
            fmt::format("cannot write '{}': an earlier write failed", m_temporaryPath.string()));
    }
    m_buffer.syncToDisk();
    m_buffer.close();
    renameDurably(m_temporaryPath, m_path);
    m_committed = true;
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
    AtomicFileWriter writer(path);
    writer.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
    writer.commit();
}

void renameDurably(const std::filesystem::path& from, const std::filesystem::path& to) {
    if (::rename(from.c_str(), to.c_str()) != 0) {
        throw InputError(fmt::format("cannot rename '{}' to '{}': {}", from.string(), to.string(),
                                     osErrorText(errno)));
    }
    // The rename lives in the directory entry: without this fsync a power cut can bring the
    // old name back although the data were synced.
    const std::filesystem::path directory =
        to.has_parent_path() ? to.parent_path() : std::filesystem::path(".");
    const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        throw InputError(fmt::format("cannot open directory '{}' to sync '{}': {}",
                                     directory.string(), to.string(), osErrorText(errno)));
    }
    const int syncResult = ::fsync(fd);
    const int syncErrno = errno;
    ::close(fd);
    if (syncResult != 0) {
        throw InputError(fmt::format("cannot sync directory '{}' after writing '{}': {}",
                                     directory.string(), to.string(), osErrorText(syncErrno)));
    }
}

} // namespace abrade
