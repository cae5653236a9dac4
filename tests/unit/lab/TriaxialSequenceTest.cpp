// The sequence on disk: its isotropic stages and tests run with the triaxial stages' Verlet
// skin, not the one the sample was deposited with.

#include "abrade/lab/TriaxialSequence.hpp"

#include "abrade/lab/SampleCheckpoint.hpp"

#include "unit/lab/SmallSample.hpp"

#include <gtest/gtest.h>

namespace abrade {
namespace {

TEST(TriaxialSequence, TheStagesRunWithTheStageSkin) {
    const std::filesystem::path out =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "sequence-skin";
    std::filesystem::remove_all(out);
    TriaxialExperimentConfig config = test::smallSample(out);
    config.stages = {test::smallSampleStage()};
    auto quiet = [](const std::string&) {};
    prepareSampleOnDisk(config, out, false, quiet);
    const PreparedSample sample = loadSampleCheckpoint(sampleCheckpointPath(out), 1);
    const Real median = sample.sim->medianSphereRadius();
    // The deposition's default skin: a tenth of the median radius.
    EXPECT_DOUBLE_EQ(sample.sim->settings().skin, 0.1 * median);

    const SeriesLayout series = seriesLayouts(config, out).front();
    runIsotropicStages(config, series, out, false, test::smallSampleServo(), quiet);
    const PreparedSample stage =
        loadSampleCheckpoint(stageCheckpointPath(series, config.stages[0]), 1);
    EXPECT_EQ(stage.sim->settings().skin, kStageSkinOfMedianRadius * median);
    EXPECT_FALSE(std::filesystem::exists(runningStageCheckpointPath(series, config.stages[0])));
}

} // namespace
} // namespace abrade
