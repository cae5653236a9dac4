// The sequence on disk: its isotropic stages and tests run with the triaxial stages' Verlet
// skin, not the one the sample was deposited with, and the file's safety factor; a running
// checkpoint that is not its stage's is refused, naming the file; so is, on resuming, a
// checkpoint made with settings other than the file's.

#include "abrade/lab/TriaxialSequence.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"

#include "unit/lab/SmallSample.hpp"

#include <gtest/gtest.h>

namespace abrade {
namespace triaxial_sequence_test {

void quiet(const std::string&) {}

std::filesystem::path freshFolder(const std::string& name) {
    const std::filesystem::path out = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / name;
    std::filesystem::remove_all(out);
    return out;
}

/// The small sample with one isotropic stage, its sample made in `out`.
TriaxialExperimentConfig oneStageSampleOnDisk(const std::filesystem::path& out) {
    TriaxialExperimentConfig config = test::smallSample(out);
    config.stages = {test::smallSampleStage()};
    prepareSampleOnDisk(config, out, false, quiet);
    return config;
}

TEST(TriaxialSequence, TheStagesRunWithTheStageSkinAndTheFilesSafetyFactor) {
    const std::filesystem::path out = freshFolder("sequence-skin");
    TriaxialExperimentConfig config = oneStageSampleOnDisk(out);
    ASSERT_EQ(config.run.safetyFactor, 0.2);
    config.run.safetyFactor = 0.3; // the file changed after the sample was made
    const PreparedSample sample = loadSampleCheckpoint(sampleCheckpointPath(out), 1);
    const Real median = sample.sim->medianSphereRadius();
    // The deposition's default skin: a tenth of the median radius.
    EXPECT_DOUBLE_EQ(sample.sim->settings().skin, 0.1 * median);

    const SeriesLayout series = seriesLayouts(config, out).front();
    runIsotropicStages(config, series, out, false, test::smallSampleServo(), quiet);
    const PreparedSample stage =
        loadSampleCheckpoint(stageCheckpointPath(series, config.stages[0]), 1);
    EXPECT_EQ(stage.sim->settings().skin, kStageSkinOfMedianRadius * median);
    EXPECT_EQ(sample.sim->settings().safetyFactor, 0.2);
    EXPECT_EQ(stage.sim->settings().safetyFactor, 0.3);
    EXPECT_FALSE(std::filesystem::exists(runningStageCheckpointPath(series, config.stages[0])));
}

TEST(TriaxialSequence, ARunningCheckpointWithoutItsStagesStateIsRefused) {
    const std::filesystem::path out = freshFolder("sequence-foreign-running");
    const TriaxialExperimentConfig config = oneStageSampleOnDisk(out);
    // The sample's checkpoint, which holds no stage state, where the stage's running one goes.
    const SeriesLayout series = seriesLayouts(config, out).front();
    const std::filesystem::path running = runningStageCheckpointPath(series, config.stages[0]);
    std::filesystem::copy_file(sampleCheckpointPath(out), running);
    try {
        runIsotropicStages(config, series, out, true, test::smallSampleServo(), quiet);
        FAIL() << "the running checkpoint was taken";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(running.string()), std::string::npos) << message;
        EXPECT_NE(message.find("not a checkpoint of stage 'iso'"), std::string::npos) << message;
    }
    EXPECT_FALSE(std::filesystem::exists(stageCheckpointPath(series, config.stages[0])));
}

/// The InputError message of `run`, or "" if it throws none.
template <class Run> std::string inputError(Run&& run) {
    try {
        run();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(TriaxialSequence, AStageCheckpointMadeWithAnotherPressureIsNotTakenUp) {
    const std::filesystem::path out = freshFolder("sequence-other-settings");
    TriaxialExperimentConfig config = oneStageSampleOnDisk(out);
    config.tests = {test::shortShear(0.3, 0.002)};
    const SeriesLayout series = seriesLayouts(config, out).front();
    runIsotropicStages(config, series, out, false, test::smallSampleServo(), quiet);
    const std::filesystem::path stage = stageCheckpointPath(series, config.stages[0]);
    // The same file resumes: the stage is done, nothing runs again.
    EXPECT_EQ(inputError([&] {
                  runIsotropicStages(config, series, out, true, test::smallSampleServo(), quiet);
              }),
              "");

    TriaxialExperimentConfig changed = config;
    changed.stages[0].pressure = 6e3;
    const std::string expected =
        stage.string() +
        ": made with other settings than the experiment's (stage[0].pressure was 5000 there "
        "and is 6000 in the experiment file now)";
    std::string message = inputError(
        [&] { runIsotropicStages(changed, series, out, true, test::smallSampleServo(), quiet); });
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    // A test run on its own (`--job`) from that stage is refused as well.
    message = inputError([&] {
        runShearTestFromCheckpoint(changed, series, 0, false, test::smallSampleServo(), quiet);
    });
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_FALSE(
        std::filesystem::exists(testSeriesPath(series, config.tests[0]).string() + ".partial"));
    // A second stage added after it, the first one's pressure changed: iso.ckpt is refused
    // where the second stage would take it up.
    changed = config;
    changed.stages.push_back(test::smallSampleStage());
    changed.stages[1].name = "iso2";
    changed.stages[0].pressure = 6e3;
    message = inputError(
        [&] { runIsotropicStages(changed, series, out, true, test::smallSampleServo(), quiet); });
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_FALSE(std::filesystem::exists(stageCheckpointPath(series, changed.stages[1])));
    // Another sample: its checkpoint is refused at the seed, by the parent that would keep it
    // and by a series run alone (`--job k0`) that would take it up.
    changed = config;
    changed.run.seed = 2;
    const std::string seed = sampleCheckpointPath(out).string() +
                             ": made with other settings than the experiment's (run.seed was 1 "
                             "there and is 2 in the experiment file now)";
    message = inputError([&] { prepareSampleOnDisk(changed, out, true, quiet); });
    EXPECT_EQ(message.rfind(seed, 0), 0u) << message;
    std::filesystem::remove(stage);
    message = inputError(
        [&] { runIsotropicStages(changed, series, out, true, test::smallSampleServo(), quiet); });
    EXPECT_EQ(message.rfind(seed, 0), 0u) << message;
    EXPECT_FALSE(std::filesystem::exists(stage));
}

} // namespace triaxial_sequence_test
} // namespace abrade
