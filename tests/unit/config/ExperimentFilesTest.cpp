#include "abrade/config/ExperimentLoader.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

// The experiment files under tests/cli/, read through loadExperiment(): the same files and the
// same "# expect: <regex>" lines the command-line tests (tests/cli/cli_tests.cmake) use.

namespace abrade {
namespace experiment_files_test {

const std::filesystem::path kCliDir = std::filesystem::path(ABRADE_SOURCE_DIR) / "tests" / "cli";

/// The regex on the "# expect: " first line of `path`, or "" when there is none.
std::string expectationOf(const std::filesystem::path& path) {
    std::ifstream file(path);
    std::string line;
    std::getline(file, line);
    const std::string prefix = "# expect: ";
    return line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : "";
}

std::vector<std::filesystem::path> badFiles() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(kCliDir / "bad")) {
        if (entry.path().extension() == ".toml") {
            files.push_back(entry.path());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

TEST(ExperimentFiles, TinyFileLoads) {
    const ExperimentConfig config = loadExperiment(kCliDir / "good" / "tiny.toml");
    EXPECT_EQ(config.particles.count, 10);
    EXPECT_EQ(config.simulation.duration, 0.01);
    EXPECT_FALSE(config.simulation.fixedTimeStep.has_value());
    ASSERT_EQ(config.materials.size(), 2u);
    EXPECT_EQ(config.box.material, 1); // steel: rigid walls
    EXPECT_FALSE(config.materials[config.box.material].elastic.has_value());
    EXPECT_EQ(config.particles.spheres.size(), 2u);
    EXPECT_EQ(config.output.vtkInterval, 0.005);
}

TEST(ExperimentFiles, EveryBadFileFailsWithItsExpectedMessage) {
    const std::vector<std::filesystem::path> files = badFiles();
    // One file per defect the loader must catch (see tests/cli/bad/).
    EXPECT_GE(files.size(), 20u);
    for (const std::filesystem::path& path : files) {
        SCOPED_TRACE(path.filename().string());
        const std::string expectation = expectationOf(path);
        ASSERT_FALSE(expectation.empty()) << "no '# expect: <regex>' first line";
        try {
            loadExperiment(path);
            ADD_FAILURE() << "no InputError";
        } catch (const InputError& error) {
            const std::string message = error.what();
            // The message names the file as it was given, then says where and what.
            EXPECT_EQ(message.rfind(path.string(), 0), 0u) << message;
            EXPECT_TRUE(std::regex_search(message, std::regex(expectation)))
                << "message: " << message << "\nexpected to match: " << expectation;
        }
    }
}

} // namespace experiment_files_test
} // namespace abrade
