// The isotropic stage on a small sample: the membrane's mean stress and the top platen at the
// set pressure within the stage tolerance (1%), the vertex spread reported, the sample
// compressed.

#include "abrade/lab/IsotropicCompression.hpp"

#include "unit/lab/SmallSample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace abrade {
namespace {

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

} // namespace
} // namespace abrade
