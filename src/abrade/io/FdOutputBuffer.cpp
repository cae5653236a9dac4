#include "abrade/io/FdOutputBuffer.hpp"

#include "abrade/core/Error.hpp"

#include <cerrno>
#include <fcntl.h>
#include <fmt/format.h>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace abrade {

FdOutputBuffer::FdOutputBuffer(std::filesystem::path path)
    : m_path(std::move(path)), m_buffer(kCapacity) {
    do {
        m_fd = ::open(m_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    } while (m_fd < 0 && errno == EINTR);
    if (m_fd < 0) fail("create", errno);
    setp(m_buffer.data(), m_buffer.data() + m_buffer.size());
}

FdOutputBuffer::~FdOutputBuffer() {
    if (m_fd >= 0) ::close(m_fd);
}

void FdOutputBuffer::write(std::string_view text) {
    xsputn(text.data(), static_cast<std::streamsize>(text.size()));
}

void FdOutputBuffer::flushToOs() {
    requireOpen();
    const std::size_t pending = static_cast<std::size_t>(pptr() - pbase());
    // Reset first: after a failed write the bytes are not retried, and the next call does
    // not report the same failure twice.
    setp(m_buffer.data(), m_buffer.data() + m_buffer.size());
    writeAll(m_buffer.data(), pending);
}

void FdOutputBuffer::syncToDisk() {
    flushToOs();
    if (::fsync(m_fd) != 0) fail("sync", errno);
}

void FdOutputBuffer::close() {
    flushToOs();
    const int fd = m_fd;
    m_fd = -1;
    setp(nullptr, nullptr);
    // close(2) can report a deferred write error (NFS, quota); EINTR must not be retried on
    // Linux, where the descriptor is already released.
    if (::close(fd) != 0 && errno != EINTR) fail("close", errno);
}

FdOutputBuffer::int_type FdOutputBuffer::overflow(int_type ch) {
    flushToOs();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
        *pptr() = traits_type::to_char_type(ch);
        pbump(1);
    }
    return traits_type::not_eof(ch);
}

std::streamsize FdOutputBuffer::xsputn(const char* data, std::streamsize count) {
    requireOpen();
    const auto size = static_cast<std::size_t>(count);
    const auto room = static_cast<std::size_t>(epptr() - pptr());
    if (size <= room) {
        traits_type::copy(pptr(), data, size);
        pbump(static_cast<int>(size));
        return count;
    }
    // Too big for what is left: send the buffer, then either buffer the text or, if it would
    // fill the buffer anyway, write it directly without a copy.
    flushToOs();
    if (size < m_buffer.size()) {
        traits_type::copy(pptr(), data, size);
        pbump(static_cast<int>(size));
    } else {
        writeAll(data, size);
    }
    return count;
}

int FdOutputBuffer::sync() {
    flushToOs();
    return 0;
}

void FdOutputBuffer::writeAll(const char* data, std::size_t size) {
    while (size > 0) {
        const ssize_t written = ::write(m_fd, data, size);
        if (written < 0) {
            if (errno == EINTR) continue;
            fail("write", errno);
        }
        data += written;
        size -= static_cast<std::size_t>(written);
    }
}

void FdOutputBuffer::requireOpen() const {
    if (m_fd < 0) throw std::logic_error(fmt::format("'{}' is already closed", m_path.string()));
}

void FdOutputBuffer::fail(std::string_view operation, int errorNumber) const {
    throw InputError(fmt::format("cannot {} '{}': {}", operation, m_path.string(),
                                 std::generic_category().message(errorNumber)));
}

} // namespace abrade
