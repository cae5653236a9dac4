#include "CheckpointTestSupport.hpp"

#include <zlib.h>

#include <stdexcept>

namespace abrade::test {
namespace {

std::uint32_t crcOf(std::string_view bytes) {
    return std::uint32_t(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()),
                               uInt(bytes.size())));
}

void appendLittleEndian(std::string& out, std::uint64_t value, int bytes) {
    for (int i = 0; i < bytes; ++i)
        out.push_back(char((value >> (8 * i)) & 0xff));
}

} // namespace

std::uint64_t littleEndianAt(std::string_view data, std::size_t offset, int bytes) {
    if (offset + std::size_t(bytes) > data.size()) throw std::runtime_error("read past the end");
    std::uint64_t value = 0;
    for (int i = 0; i < bytes; ++i)
        value |= std::uint64_t(static_cast<unsigned char>(data[offset + std::size_t(i)]))
                 << (8 * i);
    return value;
}

void putLittleEndian(std::string& data, std::size_t offset, std::uint64_t value, int bytes) {
    for (int i = 0; i < bytes; ++i)
        data.at(offset + std::size_t(i)) = char((value >> (8 * i)) & 0xff);
}

RawCheckpoint parseCheckpoint(std::string_view bytes) {
    if (bytes.substr(0, 8) != "ABRADECK") throw std::runtime_error("magic");
    RawCheckpoint out;
    out.version = std::uint32_t(littleEndianAt(bytes, 8, 4));
    const std::uint64_t count = littleEndianAt(bytes, 12, 4);
    if (littleEndianAt(bytes, 16, 8) != bytes.size()) throw std::runtime_error("declared size");
    const std::size_t body = bytes.size() - 4;
    if (littleEndianAt(bytes, body, 4) != crcOf(bytes.substr(0, body)))
        throw std::runtime_error("checksum");
    std::size_t at = 24;
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::size_t nameBytes = std::size_t(littleEndianAt(bytes, at, 8));
        RawSection section{std::string(bytes.substr(at + 8, nameBytes)), "", 0};
        at += 8 + nameBytes;
        const std::size_t payloadBytes = std::size_t(littleEndianAt(bytes, at, 8));
        if (at + 8 + payloadBytes > body) throw std::runtime_error("payload overruns");
        section.payload = std::string(bytes.substr(at + 8, payloadBytes));
        section.payloadOffset = at + 8;
        at += 8 + payloadBytes;
        out.sections.push_back(std::move(section));
    }
    if (at != body) throw std::runtime_error("sections do not end at the checksum");
    return out;
}

std::string assembleCheckpoint(const RawCheckpoint& checkpoint) {
    std::string out = "ABRADECK";
    appendLittleEndian(out, checkpoint.version, 4);
    appendLittleEndian(out, checkpoint.sections.size(), 4);
    std::uint64_t size = 24 + 4;
    for (const RawSection& s : checkpoint.sections)
        size += 16 + s.name.size() + s.payload.size();
    appendLittleEndian(out, size, 8);
    for (const RawSection& s : checkpoint.sections) {
        appendLittleEndian(out, s.name.size(), 8);
        out += s.name;
        appendLittleEndian(out, s.payload.size(), 8);
        out += s.payload;
    }
    appendLittleEndian(out, crcOf(out), 4);
    return out;
}

std::string& payloadOf(RawCheckpoint& checkpoint, std::string_view name) {
    for (RawSection& s : checkpoint.sections)
        if (s.name == name) return s.payload;
    throw std::runtime_error("no section " + std::string(name));
}

} // namespace abrade::test
