// The isotropic stage on a small sample: the membrane's mean stress and the top platen at the
// set pressure within the stage tolerance (1%), the vertex spread reported, the sample
// compressed; a stage continued from a checkpoint inside it ends in the same state bit for bit.

#include "abrade/lab/IsotropicCompression.hpp"

#include "abrade/lab/SampleCheckpoint.hpp"
#include "unit/io/IoTestSupport.hpp"
#include "unit/lab/SmallSample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace abrade {
namespace isotropic_compression_test {

TEST(IsotropicCompression, MembraneAndPlatensReachThePressure) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "isotropic-compression";
    const TriaxialExperimentConfig config = test::smallSample(folder);
    PreparedSample sample = prepareSample(config, [](const std::string&) {});
    Simulation& sim = *sample.sim;
    const Real volumeBefore = enclosedVolume(sim, sample.cell);

    const IsotropicStageConfig stage = test::smallSampleStage();
    const ServoSettings servo = test::smallSampleServo();
    ClumpWear noWear(sim, WearSettings{});
    const IsotropicResult r =
        compressIsotropically(sim, sample.cell, stage, servo, noWear, [](const std::string&) {});

    // The stage's convergence test, read back: the membrane through the stage's own measure
    // (MembraneServo::stress), the platens from the walls' forces.
    const Real p = stage.pressure;
    EXPECT_NEAR(r.membrane.mean, p, 0.01 * p);
    EXPECT_NEAR(platenStresses(sim, sample.cell).second, p, 0.01 * p);
    // At rest the sample is in equilibrium axially: the bottom platen carries the top one's
    // load and the membrane's axial push (the particles' force on it); the stages run
    // without gravity, so there is no weight to add.
    ASSERT_TRUE(sim.settings().gravity.isZero());
    const Real area = platenArea(sample.cell);
    const Real membranePush = sim.meshes()[std::size_t(sample.cell.membrane)].force.z() / area;
    const auto [bottom, top] = platenStresses(sim, sample.cell);
    EXPECT_NEAR(bottom, top + membranePush, 0.01 * bottom);
    EXPECT_LT(r.membrane.least, r.membrane.mean);
    EXPECT_GT(r.membrane.largest, r.membrane.mean);
    EXPECT_GT(r.membrane.deviation, 0);
    EXPECT_LT(r.unbalancedRatio, stage.restRatio);
    EXPECT_LT(enclosedVolume(sim, sample.cell), volumeBefore);
    std::printf("isotropic %.0f Pa: membrane %.1f Pa (vertices %.1f to %.1f, sd %.1f), platens "
                "%.1f / %.1f Pa (membrane's axial push %.1f Pa), %lld steps\n",
                p, r.membrane.mean, r.membrane.least, r.membrane.largest, r.membrane.deviation,
                r.bottomStress, r.topStress, membranePush, static_cast<long long>(r.steps));
}

TEST(IsotropicCompression, AWornStageContinuedFromItsCheckpointEndsTheSameBitForBit) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "isotropic-continued";
    const TriaxialExperimentConfig config = test::smallSample(folder);
    PreparedSample sample = prepareSample(config, [](const std::string&) {});
    Simulation& sim = *sample.sim;
    const IsotropicStageConfig stage = test::smallSampleStage();
    const ServoSettings servo = test::smallSampleServo();
    WearSettings settings;
    settings.coefficient = 1e-5;
    ClumpWear wear(sim, settings);
    auto quiet = [](const std::string&) {};

    // Through, saving the first of the checkpoints the stage asks for.
    const std::filesystem::path midway = folder / "stage.ckpt";
    int saves = 0;
    const IsotropicCheckpoints checkpoints{[&](const IsotropicStageState& now) {
                                               if (saves++ == 0)
                                                   saveSampleCheckpoint(midway, sim, sample.cell,
                                                                        &wear, nullptr, &now);
                                           },
                                           20000};
    const IsotropicResult through =
        compressIsotropically(sim, sample.cell, stage, servo, wear, quiet, {}, checkpoints);
    ASSERT_GE(saves, 2) << "the stage ended before its second checkpoint";
    ASSERT_GT(wear.totals().events, 0);
    saveSampleCheckpoint(folder / "through.ckpt", sim, sample.cell, &wear);

    // Continued from the first checkpoint, to the end.
    WornSample continued = loadWornSample(midway, 1, settings);
    ASSERT_TRUE(continued.stage.has_value());
    EXPECT_EQ(continued.stage->stage, stage.name);
    EXPECT_LT(continued.sample.sim->stepCount(), sim.stepCount());
    Simulation& again = *continued.sample.sim;
    const IsotropicResult r = compressIsotropically(again, continued.sample.cell, stage, servo,
                                                    *continued.wear, quiet, *continued.stage);
    EXPECT_EQ(r.steps, through.steps);
    EXPECT_EQ(r.time, through.time);
    EXPECT_EQ(r.membrane.mean, through.membrane.mean);
    saveSampleCheckpoint(folder / "continued.ckpt", again, continued.sample.cell,
                         continued.wear.get());
    EXPECT_EQ(test::readFileBytes(folder / "continued.ckpt"),
              test::readFileBytes(folder / "through.ckpt"));

    // Another stage does not take this one's state.
    IsotropicStageConfig other = stage;
    other.name = "other";
    WornSample wrong = loadWornSample(midway, 1, settings);
    EXPECT_THROW(compressIsotropically(*wrong.sample.sim, wrong.sample.cell, other, servo,
                                       *wrong.wear, quiet, *wrong.stage),
                 std::invalid_argument);
}

} // namespace isotropic_compression_test
} // namespace abrade
