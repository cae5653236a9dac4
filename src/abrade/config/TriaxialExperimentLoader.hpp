#pragma once
/// Reading a triaxial experiment file (TOML) into a validated TriaxialExperimentConfig. The
/// format is described in docs/triaxial-experiment-file.md.

#include "abrade/config/TriaxialExperiment.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace abrade {

/// Reads and validates the triaxial experiment file at `path`; relative paths inside it (the
/// clump template) are resolved against its folder. Touches nothing on disk but that file.
/// Throws InputError "FILE:LINE:COL: key 'section.key': expected ..., found ..." on the first
/// defect (as loadExperiment does), including an invalid grading table, a [[test]] whose
/// `from` names no [[stage]], and duplicate stage or test names.
TriaxialExperimentConfig loadTriaxialExperiment(const std::filesystem::path& path);

/// As loadTriaxialExperiment(), on the file contents `text`; `sourceName` names the file in
/// messages and `folder` is where relative paths are resolved from.
TriaxialExperimentConfig parseTriaxialExperiment(std::string_view text,
                                                 const std::string& sourceName,
                                                 const std::filesystem::path& folder);

} // namespace abrade
