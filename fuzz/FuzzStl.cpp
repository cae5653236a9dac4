/// libFuzzer target: the STL reader (ASCII and binary) and the checks `abrade clump` runs on
/// the mesh it reads (checkClosedSolid, then the solid's mass properties, the first step of
/// fitClump). Every input must either pass or throw InputError.

#include "abrade/core/Error.hpp"
#include "abrade/io/StlReader.hpp"
#include "abrade/shape/MeshSolid.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        const abrade::ClosedSolid solid =
            abrade::checkClosedSolid(abrade::parseStl(bytes, "fuzz.stl"), "fuzz.stl");
        abrade::solidMassProperties(solid.mesh, 1.0);
    } catch (const abrade::InputError&) {
        // Refused with a message: the expected outcome for bad input.
    }
    return 0;
}
