/// libFuzzer target: the experiment-file loaders (parseExperiment for box drops and
/// parseTriaxialExperiment) on arbitrary bytes. Every input must either load or throw
/// InputError, for each loader; anything else (another exception, a crash,
/// a sanitizer report, a hang, a huge allocation) is a bug.

#include "abrade/config/ExperimentLoader.hpp"
#include "abrade/config/TriaxialExperimentLoader.hpp"
#include "abrade/core/Error.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        abrade::parseExperiment(text, "fuzz.toml");
    } catch (const abrade::InputError&) {
        // Refused with a message: the expected outcome for bad input.
    }
    try {
        abrade::parseTriaxialExperiment(text, "fuzz.toml", "/fuzz");
    } catch (const abrade::InputError&) {
    }
    return 0;
}
