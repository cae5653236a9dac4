/// libFuzzer target: the checkpoint reader and the restore of a simulation and its wear state
/// (Simulation::restore, ClumpWear::restore) from it. Every input must either load or throw
/// InputError.
///
/// The mutated bytes would almost never carry a valid CRC-32, and the reader refuses those
/// before it reads a section, so the target writes the input's length into the header's
/// size field and its CRC into the last four bytes first: the fuzzer then reaches the section
/// readers. (Wrong sizes and checksums are the unit tests' cases, CheckpointFileTest.)

#include "abrade/core/Error.hpp"
#include "abrade/io/CheckpointFormat.hpp"
#include "abrade/io/CheckpointReader.hpp"
#include "abrade/sim/Simulation.hpp"
#include "abrade/wear/ClumpWear.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

/// The input with its size field and checksum made to match it.
std::string withValidChecksum(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    if (size < abrade::kCheckpointHeaderBytes + abrade::kCheckpointChecksumBytes) return bytes;
    const std::uint64_t declared = size;
    std::memcpy(bytes.data() + abrade::kCheckpointSizeOffset, &declared, sizeof declared);
    const std::size_t body = size - abrade::kCheckpointChecksumBytes;
    const std::uint32_t crc = abrade::checkpointChecksum(std::string_view(bytes).substr(0, body));
    std::memcpy(bytes.data() + body, &crc, sizeof crc);
    return bytes;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The reader takes a file: one per fuzzing process, written for every input and removed
    // after it (the fuzzer stops by exit(), so a file left at the end would stay in /tmp).
    static const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                              ("abrade-fuzz-" + std::to_string(getpid()) +
                                               ".ckpt");
    {
        const std::string bytes = withValidChecksum(data, size);
        std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(),
                                                                      std::streamsize(size));
    }
    try {
        const abrade::CheckpointReader reader(path);
        const abrade::Simulation sim = abrade::Simulation::restore(reader, 1);
        if (reader.hasSection("lab.wear"))
            abrade::ClumpWear::restore(reader, sim, abrade::WearSettings{});
    } catch (const abrade::InputError&) {
        // Refused with a message: the expected outcome for bad input.
    }
    std::filesystem::remove(path);
    return 0;
}
