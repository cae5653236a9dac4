/// libFuzzer target: the clump-template reader (parseClumpTemplate). Every input must either
/// load or throw InputError; a template that loads must also survive a write and a second
/// read unchanged (the format promises an exact round trip).

#include "abrade/core/Error.hpp"
#include "abrade/io/ClumpTemplateFile.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace {

bool sameTemplate(const abrade::ClumpTemplate& a, const abrade::ClumpTemplate& b) {
    if (a.spheres.size() != b.spheres.size()) return false;
    for (std::size_t i = 0; i < a.spheres.size(); ++i) {
        if (a.spheres[i].centre != b.spheres[i].centre) return false;
        if (a.spheres[i].radius != b.spheres[i].radius) return false;
    }
    return a.volume == b.volume && a.principalMomentsPerDensity == b.principalMomentsPerDensity &&
           a.boundingRadius == b.boundingRadius && a.minRadius == b.minRadius &&
           a.maxRadius == b.maxRadius;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    abrade::ClumpTemplate shape;
    try {
        shape = abrade::parseClumpTemplate(text, "fuzz.clump.txt");
    } catch (const abrade::InputError&) {
        return 0; // refused with a message: the expected outcome for bad input
    }
    // Outside the try: an InputError from the round trip of an accepted template is a bug.
    const abrade::ClumpTemplate again =
        abrade::parseClumpTemplate(abrade::formatClumpTemplate(shape), "round-trip");
    if (!sameTemplate(shape, again)) std::abort();
    return 0;
}
