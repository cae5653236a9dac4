#include "abrade/io/CheckpointWriter.hpp"

#include "abrade/io/AtomicFile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace abrade {

void CheckpointSectionWriter::write(std::string_view text) {
    write(std::uint64_t(text.size()));
    append(text.data(), text.size());
}

void CheckpointSectionWriter::append(const void* data, std::size_t size) {
    // A null pointer with size 0 (an empty vector) is fine for append but not for memcpy.
    if (size != 0) m_bytes.append(static_cast<const char*>(data), size);
}

CheckpointSectionWriter& CheckpointWriter::section(std::string_view name) {
    const bool printable = std::all_of(name.begin(), name.end(), [](char c) {
        return static_cast<unsigned char>(c) > 0x20 && static_cast<unsigned char>(c) < 0x7f;
    });
    if (name.empty() || name.size() > kCheckpointMaxNameBytes || !printable)
        throw std::invalid_argument(fmt::format(
            "checkpoint section name '{}': 1 to {} printable ASCII characters without spaces", name,
            kCheckpointMaxNameBytes));
    for (const auto& [existing, content] : m_sections)
        if (existing == name)
            throw std::invalid_argument(
                fmt::format("checkpoint section '{}' is written twice", name));
    return m_sections.emplace_back(std::string(name), CheckpointSectionWriter{}).second;
}

std::string CheckpointWriter::encode() const {
    // Header, then each section as its name and its payload (u64 length, bytes), then the
    // CRC-32 of everything before it (docs/checkpoint-format.md).
    std::uint64_t size = kCheckpointHeaderBytes + kCheckpointChecksumBytes;
    for (const auto& [name, content] : m_sections)
        size += 8 + name.size() + 8 + content.bytes().size();
    CheckpointSectionWriter out;
    for (char c : kCheckpointMagic)
        out.write(c);
    out.write(kCheckpointVersion);
    out.write(std::uint32_t(m_sections.size()));
    out.write(size);
    for (const auto& [name, content] : m_sections) {
        out.write(std::string_view(name));
        out.write(std::string_view(content.bytes()));
    }
    out.write(checkpointChecksum(out.bytes()));
    return out.bytes();
}

void CheckpointWriter::write(const std::filesystem::path& path) const {
    writeFileAtomically(path, encode());
}

} // namespace abrade
