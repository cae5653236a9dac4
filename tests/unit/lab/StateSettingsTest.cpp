// The settings recorded in a checkpoint of the triaxial sequence, and the check that refuses
// to resume from one made with other settings: the record names every setting a state
// depends on, two files naming the same template by different paths agree, and the message
// names the checkpoint and the first setting that differs with both values.

#include "abrade/lab/StateSettings.hpp"

#include "abrade/core/Error.hpp"

#include "unit/lab/SmallSample.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

namespace abrade {
namespace state_settings_test {

std::filesystem::path freshFolder(const std::string& name) {
    const std::filesystem::path out = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / name;
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    return out;
}

/// The small sample with two isotropic stages and a test from the second.
TriaxialExperimentConfig twoStages(const std::filesystem::path& out) {
    TriaxialExperimentConfig config = test::smallSample(out);
    config.stages = {test::smallSampleStage(), test::smallSampleStage()};
    config.stages[1].name = "iso2";
    config.stages[1].pressure = 2 * config.stages[0].pressure;
    config.tests = {test::shortShear(0.3, 0.01)};
    config.tests[0].fromStage = 1;
    return config;
}

/// The InputError message of checkStateSettings, or "" if it passes.
std::string refusal(const std::string& recorded, const std::string& expected) {
    try {
        checkStateSettings("out/k0/iso2.ckpt", recorded, expected);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(StateSettings, EachRecordHoldsWhatItsStateDependsOn) {
    const TriaxialExperimentConfig config = twoStages(freshFolder("state-settings-record"));
    const std::string sample = sampleSettings(config);
    const std::string stage0 = stageSettings(config, 0, 0), stage1 = stageSettings(config, 0, 1);
    const std::string shear = testSettings(config, 0, 0);
    // Each record begins with the one it grows from.
    EXPECT_EQ(stage0.rfind(sample, 0), 0u);
    EXPECT_EQ(stage1.rfind(stage0, 0), 0u);
    EXPECT_EQ(shear.rfind(stage1, 0), 0u);
    EXPECT_NE(sample.find("material[0].friction = "), std::string::npos) << sample;
    EXPECT_NE(sample.find("particles.template (CRC-32 of its bytes) = "), std::string::npos);
    EXPECT_NE(stage0.find("stage[0].pressure = " + fmt::format("{}", config.stages[0].pressure)),
              std::string::npos)
        << stage0;
    EXPECT_EQ(stage0.find("stage[1]."), std::string::npos) << stage0;
    EXPECT_NE(shear.find("test.from = iso2\n"), std::string::npos) << shear;
    EXPECT_EQ(shear.find("final_axial_strain"), std::string::npos) << shear;
    // The series' wear coefficient is part of a stage's state, not of the sample's.
    EXPECT_NE(stageSettings(config, 1e-7, 1), stage1);
    EXPECT_EQ(sampleSettings(config), sample);
}

TEST(StateSettings, ThePhaseStillRunningIsRecordedWithoutItsEndCriteria) {
    const TriaxialExperimentConfig config = twoStages(freshFolder("state-settings-open"));
    const std::string preparing = sampleSettings(config, PhaseEnd::Open);
    EXPECT_NE(preparing.find("sample.seating_stress = "), std::string::npos) << preparing;
    for (const char* key : {"sample.rest_ratio", "sample.rest_speed", "sample.max_settle_time"}) {
        EXPECT_EQ(preparing.find(key), std::string::npos) << key;
        EXPECT_NE(sampleSettings(config).find(key), std::string::npos) << key;
    }
    // The second stage running: the first one's criteria in, its own out.
    const std::string running = stageSettings(config, 0, 1, PhaseEnd::Open);
    EXPECT_NE(running.find("stage[0].max_time = "), std::string::npos) << running;
    EXPECT_NE(running.find("stage[1].pressure = "), std::string::npos) << running;
    for (const char* key :
         {"stage[1].stress_tolerance", "stage[1].rest_ratio", "stage[1].max_time"}) {
        EXPECT_EQ(running.find(key), std::string::npos) << key;
        EXPECT_NE(stageSettings(config, 0, 1).find(key), std::string::npos) << key;
    }
    EXPECT_NE(running.find("sample.max_settle_time = "), std::string::npos) << running;
}

TEST(StateSettings, NumericsTheStagesTakeFromTheFileAndTheTemplatesPathAreLeftOut) {
    const std::filesystem::path out = freshFolder("state-settings-numerics");
    const TriaxialExperimentConfig config = twoStages(out);
    TriaxialExperimentConfig other = config;
    other.run.safetyFactor = 0.3;
    other.run.skin = 1e-4;
    other.cell.skin = 2e-4;
    other.run.threads = 2;
    other.output.checkpointInterval = 7;
    other.tests[0].finalAxialStrain = 0.1;
    // The same template bytes under another name.
    other.particles.templateFile = out / "copy.clump.txt";
    std::filesystem::copy_file(config.particles.templateFile, other.particles.templateFile);
    EXPECT_EQ(testSettings(other, 0, 0), testSettings(config, 0, 0));
    // One byte more in the template is another template.
    std::ofstream(other.particles.templateFile, std::ios::app) << "\n";
    EXPECT_NE(sampleSettings(other), sampleSettings(config));
}

TEST(StateSettings, AChangedSettingIsRefusedNamingTheCheckpointAndBothValues) {
    const TriaxialExperimentConfig config = twoStages(freshFolder("state-settings-refused"));
    const std::string made = stageSettings(config, 0, 1);
    EXPECT_EQ(refusal(made, made), "");
    EXPECT_NO_THROW(checkStateSettings("old.ckpt", std::nullopt, made)); // written before records

    TriaxialExperimentConfig changed = config;
    changed.stages[1].pressure = 61e3;
    const std::string message = refusal(made, stageSettings(changed, 0, 1));
    EXPECT_NE(message.find("out/k0/iso2.ckpt: made with other settings"), std::string::npos)
        << message;
    EXPECT_NE(message.find(fmt::format("stage[1].pressure was {} there and is 61000 in the "
                                       "experiment file now",
                                       config.stages[1].pressure)),
              std::string::npos)
        << message;

    changed = config;
    changed.materials[0].friction = 0.4;
    EXPECT_NE(refusal(made, stageSettings(changed, 0, 1))
                  .find(fmt::format("material[0].friction was {} there and is 0.4",
                                    config.materials[0].friction)),
              std::string::npos);
    // A stage more in the file than in the record: the first line with no match is named.
    EXPECT_NE(refusal(stageSettings(config, 0, 0), made)
                  .find("'stage[1].name = iso2' in the experiment file has no match there"),
              std::string::npos);
    EXPECT_NE(refusal(made, stageSettings(config, 0, 0))
                  .find("'stage[1].name = iso2' there has no match in the experiment file"),
              std::string::npos);
}

} // namespace state_settings_test
} // namespace abrade
