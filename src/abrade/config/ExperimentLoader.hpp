#pragma once
/// Reading an experiment file (TOML) into a validated ExperimentConfig. The format is described
/// in docs/experiment-file.md.

#include "abrade/config/Experiment.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace abrade {

/// Reads and validates the experiment file at `path`. Touches nothing on disk but that file.
/// Throws InputError with one message "FILE:LINE:COL: key 'section.key': expected ..., found
/// ..." on the first defect: a missing or unreadable file, invalid TOML, an unknown section or
/// key, a value of the wrong type or out of range, a missing required key, an unknown material
/// name, or a fixed time step above the Rayleigh step of the smallest particle sphere. A
/// non-ASCII character outside strings and comments is invalid TOML (checkTomlCharacters).
ExperimentConfig loadExperiment(const std::filesystem::path& path);

/// As loadExperiment(), on the file contents `text`; `sourceName` is the file name used in
/// error messages.
ExperimentConfig parseExperiment(std::string_view text, const std::string& sourceName);

} // namespace abrade
