#pragma once
/// Reading an experiment file from disk and parsing its TOML, with the errors every kind of
/// experiment shares.

#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace abrade {

/// The whole text of the experiment file at `path`. Throws InputError naming the file when it
/// does not exist, is a directory, cannot be opened or cannot be read.
std::string readExperimentFile(const std::filesystem::path& path);

/// The TOML document of `text`; InputError "FILE:LINE:COL: invalid TOML: ..." when it is not
/// valid TOML (`sourceName` names the file).
toml::table parseToml(std::string_view text, const std::string& sourceName);

/// Whether the experiment file at `path` describes a triaxial experiment (it has a [sample]
/// table) rather than a box drop. Throws InputError as readExperimentFile and parseToml do.
bool isTriaxialExperiment(const std::filesystem::path& path);

} // namespace abrade
