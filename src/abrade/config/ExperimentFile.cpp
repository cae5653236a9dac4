#include "abrade/config/ExperimentFile.hpp"

#include "abrade/config/TomlCharacters.hpp"
#include "abrade/config/TomlReader.hpp"
#include "abrade/core/Error.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>

namespace abrade {

std::string readExperimentFile(const std::filesystem::path& path) {
    const std::string sourceName = path.string();
    std::error_code error;
    if (!std::filesystem::exists(path, error)) {
        throw InputError(fmt::format("{}: cannot read the experiment file: no such file "
                                     "(expected an existing TOML file)",
                                     sourceName));
    }
    if (std::filesystem::is_directory(path, error)) {
        throw InputError(fmt::format("{}: cannot read the experiment file: it is a directory "
                                     "(expected a TOML file)",
                                     sourceName));
    }
    std::ifstream file(path, std::ios::binary);
    if (!file.is_open()) {
        throw InputError(fmt::format("{}: cannot open the experiment file (expected a readable "
                                     "TOML file; check its permissions)",
                                     sourceName));
    }
    std::string contents{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    if (file.bad()) {
        throw InputError(
            fmt::format("{}: cannot read the experiment file (a read error)", sourceName));
    }
    return contents;
}

toml::table parseToml(std::string_view text, const std::string& sourceName) {
    // Keeps from toml++ the characters it would classify with undefined behaviour.
    checkTomlCharacters(text, sourceName);
    try {
        return toml::parse(text, std::string_view(sourceName));
    } catch (const toml::parse_error& error) {
        throw InputError(fmt::format("{}: invalid TOML: {}",
                                     sourceLocation(sourceName, error.source().begin),
                                     error.description()));
    }
}

bool isTriaxialExperiment(const std::filesystem::path& path) {
    const toml::table document = parseToml(readExperimentFile(path), path.string());
    return document.contains("sample");
}

} // namespace abrade
