#include "abrade/io/CheckpointReader.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <fstream>
#include <iterator>
#include <system_error>

namespace abrade {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view what) {
    throw InputError(fmt::format("{}: {}", path.string(), what));
}

template <class T> T valueAt(std::string_view bytes, std::size_t offset) {
    T value;
    std::memcpy(&value, bytes.data() + offset, sizeof(T));
    return value;
}

/// The section entries of `bytes` from the end of the header up to `limit`: each a u64 name
/// length, the name, a u64 payload length and the payload. Returns "" if all `count` entries
/// fit, else where the first one that does not fit is cut (for the messages); `end` is then
/// the offset where the table stopped.
std::string walkSections(std::string_view bytes, std::size_t limit, std::uint32_t count,
                         std::vector<std::string>& names, std::vector<std::size_t>& offsets,
                         std::vector<std::size_t>& sizes, std::size_t& end) {
    std::size_t at = kCheckpointHeaderBytes;
    for (std::uint32_t i = 0; i < count; ++i) {
        end = at;
        const std::string which = fmt::format("section {} of {}", i + 1, count);
        if (limit - at < 8) return fmt::format("the name length of {} (offset {})", which, at);
        const std::uint64_t nameBytes = valueAt<std::uint64_t>(bytes, at);
        if (nameBytes == 0 || nameBytes > kCheckpointMaxNameBytes)
            return fmt::format("{} (offset {}), whose name length {} is not in 1..{}", which, at,
                               nameBytes, kCheckpointMaxNameBytes);
        if (limit - at - 8 < nameBytes)
            return fmt::format("the name of {} (offset {})", which, at + 8);
        const std::string name(bytes.substr(at + 8, std::size_t(nameBytes)));
        at += 8 + std::size_t(nameBytes);
        if (limit - at < 8)
            return fmt::format("the payload length of section '{}' (offset {})", name, at);
        const std::uint64_t payload = valueAt<std::uint64_t>(bytes, at);
        at += 8;
        if (limit - at < payload)
            return fmt::format("section '{}' (its {} bytes start at offset {})", name, payload, at);
        names.push_back(name);
        offsets.push_back(at);
        sizes.push_back(std::size_t(payload));
        at += std::size_t(payload);
    }
    end = at;
    return "";
}

} // namespace

void CheckpointSectionReader::read(bool& value) {
    const std::size_t at = m_at;
    const auto byte = read<std::uint8_t>();
    if (byte > 1)
        fail(fmt::format("byte {} at offset {} is not a bool (0 or 1)", byte, m_fileOffset + at));
    value = byte == 1;
}

void CheckpointSectionReader::read(std::string& text) {
    const std::size_t n = readCount(1);
    text.assign(m_bytes.substr(m_at, n));
    m_at += n;
}

void CheckpointSectionReader::finish() const {
    if (remaining() != 0)
        throw InputError(fmt::format("{}: section '{}' has the wrong size: {} bytes, of which "
                                     "{} are left over after its content",
                                     m_file->string(), m_name, m_bytes.size(), remaining()));
}

void CheckpointSectionReader::fail(std::string_view what) const {
    throw InputError(
        fmt::format("{}: section '{}' is corrupted: {}", m_file->string(), m_name, what));
}

std::size_t CheckpointSectionReader::readCount(std::size_t itemBytes) {
    const std::size_t at = m_at;
    const auto n = read<std::uint64_t>();
    // Checked against the bytes left before anything is allocated: a damaged count must not
    // ask for terabytes.
    if (n > remaining() / itemBytes)
        throw InputError(fmt::format("{}: section '{}' has the wrong size: the count {} at "
                                     "offset {} asks for {} × {} bytes, {} are left",
                                     m_file->string(), m_name, n, m_fileOffset + at, n, itemBytes,
                                     remaining()));
    return std::size_t(n);
}

void CheckpointSectionReader::take(void* out, std::size_t size, std::string_view what) {
    if (size > remaining())
        throw InputError(fmt::format("{}: section '{}' has the wrong size: {} bytes, too short "
                                     "for {} ({} bytes) at offset {}",
                                     m_file->string(), m_name, m_bytes.size(), what, size,
                                     m_fileOffset + m_at));
    if (size != 0) std::memcpy(out, m_bytes.data() + m_at, size);
    m_at += size;
}

CheckpointReader::CheckpointReader(std::filesystem::path path) : m_path(std::move(path)) {
    {
        std::ifstream in(m_path, std::ios::binary);
        if (!in)
            fail(m_path, fmt::format("cannot open: {}", std::generic_category().message(errno)));
        m_bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (in.bad()) fail(m_path, "read error");
    }
    const std::string_view bytes = m_bytes;
    const std::size_t size = bytes.size();
    const std::string_view magic(kCheckpointMagic.data(), kCheckpointMagic.size());
    if (bytes.substr(0, magic.size()) != magic.substr(0, std::min(size, magic.size())))
        fail(m_path, fmt::format("not an abrade checkpoint (it does not begin with '{}')", magic));
    if (size >= kCheckpointVersionOffset + 4) {
        const auto version = valueAt<std::uint32_t>(bytes, kCheckpointVersionOffset);
        if (version != kCheckpointVersion)
            fail(m_path, fmt::format("unsupported checkpoint version {} (supported: {})", version,
                                     kCheckpointVersion));
    }
    if (size < kCheckpointHeaderBytes)
        fail(m_path, fmt::format("truncated: the file ends at offset {}, inside the {}-byte "
                                 "header",
                                 size, kCheckpointHeaderBytes));
    const auto count = valueAt<std::uint32_t>(bytes, kCheckpointCountOffset);
    const auto declared = valueAt<std::uint64_t>(bytes, kCheckpointSizeOffset);
    if (declared < kCheckpointHeaderBytes + kCheckpointChecksumBytes)
        fail(m_path, fmt::format("corrupted: the header declares a size of {} bytes, less than "
                                 "header and checksum",
                                 declared));
    std::vector<std::string> names;
    std::vector<std::size_t> offsets, sizes;
    std::size_t end = 0;
    if (size < declared) {
        const std::string cut = walkSections(bytes, size, count, names, offsets, sizes, end);
        fail(m_path, fmt::format("truncated: the file has {} bytes, its header declares {}; it "
                                 "ends at offset {}, inside {}",
                                 size, declared, size,
                                 cut.empty() ? fmt::format("the checksum (offset {})", end) : cut));
    }
    if (size > declared)
        fail(m_path, fmt::format("corrupted: {} bytes past the declared end at offset {}",
                                 size - declared, declared));
    const std::size_t body = size - kCheckpointChecksumBytes;
    const auto stored = valueAt<std::uint32_t>(bytes, body);
    const std::uint32_t computed = checkpointChecksum(bytes.substr(0, body));
    if (stored != computed)
        fail(m_path, fmt::format("corrupted: checksum mismatch (stored {:#010x}, computed "
                                 "{:#010x})",
                                 stored, computed));
    // The checksum holds, so the table below was written like this; these checks only stop a
    // file assembled by hand from being read out of bounds.
    const std::string cut = walkSections(bytes, body, count, names, offsets, sizes, end);
    if (!cut.empty()) fail(m_path, fmt::format("corrupted: the section table overruns at {}", cut));
    if (end != body)
        fail(m_path, fmt::format("corrupted: the {} sections end at offset {}, the checksum "
                                 "is at {}",
                                 count, end, body));
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (hasSection(names[i]))
            fail(m_path, fmt::format("corrupted: section '{}' appears twice", names[i]));
        m_sections.push_back(Entry{names[i], offsets[i], sizes[i]});
    }
}

bool CheckpointReader::hasSection(std::string_view name) const {
    for (const Entry& e : m_sections)
        if (e.name == name) return true;
    return false;
}

std::vector<std::string> CheckpointReader::sectionNames() const {
    std::vector<std::string> names;
    for (const Entry& e : m_sections)
        names.push_back(e.name);
    return names;
}

CheckpointSectionReader CheckpointReader::section(std::string_view name) const {
    for (const Entry& e : m_sections)
        if (e.name == name)
            return CheckpointSectionReader(
                m_path, e.name, std::string_view(m_bytes).substr(e.offset, e.size), e.offset);
    fail(m_path, fmt::format("missing section '{}'", name));
}

} // namespace abrade
