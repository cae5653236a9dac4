/// libFuzzer target: the benchmark state readers (parseSphereState, parseClumpState), both on
/// every input: the header decides which one gets further. Every input must either load or
/// throw InputError.

#include "abrade/core/Error.hpp"
#include "abrade/io/BenchState.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        abrade::parseSphereState(text, "fuzz_spheres.txt");
    } catch (const abrade::InputError&) {
        // Refused with a message: the expected outcome for bad input.
    }
    try {
        abrade::parseClumpState(text, "fuzz_clumps.txt");
    } catch (const abrade::InputError&) {
    }
    return 0;
}
