// Wear during a triaxial shear test of the small sample: mass conservation against the
// Archard volumes asked for, and the effect of the batch size (docs/wear.md).

#include "SmallSample.hpp"

#include "abrade/lab/IsotropicCompression.hpp"
#include "abrade/lab/ShearTest.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace abrade {
namespace wear_in_shear_test {

struct WornShear {
    std::vector<ShearMeasurement> rows;
    WearTotals totals;
    Real massLost = 0;    ///< kg, from the bodies' masses
    Real initialMass = 0; ///< kg
};

// The small sample compressed to 5 kPa without wear, then sheared to 3% with `settings`.
WornShear shearWithWear(const WearSettings& settings) {
    test::CompressedSmallSample compressed("wear-in-shear");
    const PreparedSample& sample = compressed.sample;
    Simulation& sim = *sample.sim;
    const ServoSettings servo = test::smallSampleServo();
    const IsotropicStageConfig stage = test::smallSampleStage();

    const ShearTestConfig test = test::shortShear(0, 0.03);
    WornShear result;
    ClumpWear wear(sim, settings);
    ShearTestOutputs outputs;
    outputs.measure = [&](const ShearMeasurement& m) { result.rows.push_back(m); };
    outputs.progress = [](const std::string&) {};
    ShearTestState state;
    runShearTest(sim, sample.cell, test, stage.pressure, servo, wear, state, outputs);
    result.totals = wear.totals();
    result.initialMass = wear.initialMass();
    Real mass = 0;
    for (Real m : sim.bodies().mass)
        mass += m;
    result.massLost = result.initialMass - mass;
    return result;
}

WearSettings strongWear(Real batchFraction) {
    WearSettings s;
    // Large for the soft test rock, so that a 3% test wears about 1% of the mass.
    s.coefficient = 1e-5;
    s.batchFraction = batchFraction;
    return s;
}

TEST(WearInShear, MassLostIsDensityTimesTheArchardVolumes) {
    const WornShear r = shearWithWear(strongWear(WearSettings{}.batchFraction));
    const Real density = 2650;
    std::printf("requested %.6g m3, removed %.6g m3, mass lost %.4g%%, events %lld, merges %lld\n",
                r.totals.requested, r.totals.removed, 100 * r.massLost / r.initialMass,
                static_cast<long long>(r.totals.events), static_cast<long long>(r.totals.merges));
    ASSERT_GT(r.totals.events, 20);
    // Everything asked for was realised by the end of the test (flushed), and the mass lost
    // is ρ Σ ΔV within 1% (each event's volume is within its 1% tolerance).
    EXPECT_EQ(r.totals.pending, 0);
    EXPECT_EQ(r.totals.unrealised, 0);
    EXPECT_NEAR(r.massLost, density * r.totals.requested, 0.01 * density * r.totals.requested);
    EXPECT_NEAR(r.massLost, density * r.totals.removed, 1e-9 * r.massLost);
    // The measurement rows say the same.
    EXPECT_NEAR(r.rows.back().massLostPercent, 100 * r.massLost / r.initialMass,
                1e-9 * r.rows.back().massLostPercent);
    EXPECT_EQ(r.rows.front().massLostPercent, 0);
    for (std::size_t i = 1; i < r.rows.size(); ++i)
        EXPECT_GE(r.rows[i].massLostPercent, r.rows[i - 1].massLostPercent) << i;
}

TEST(WearInShear, AFiveTimesSmallerBatchChangesLittle) {
    const WornShear coarse = shearWithWear(strongWear(WearSettings{}.batchFraction));
    const WornShear fine = shearWithWear(strongWear(WearSettings{}.batchFraction / 5));
    std::printf("events %lld / %lld\n", static_cast<long long>(coarse.totals.events),
                static_cast<long long>(fine.totals.events));
    ASSERT_GT(fine.totals.events, 3 * coarse.totals.events / 2);
    const Real lostCoarse = coarse.massLost, lostFine = fine.massLost;
    Real largestRatioChange = 0;
    const std::size_t n = std::min(coarse.rows.size(), fine.rows.size());
    for (std::size_t i = n / 3; i < n; ++i)
        largestRatioChange =
            std::max(largestRatioChange,
                     std::abs(coarse.rows[i].stressRatio - fine.rows[i].stressRatio));
    std::printf("mass lost %.5g / %.5g kg (default batch / a fifth), largest q/p change %.4g\n",
                lostCoarse, lostFine, largestRatioChange);
    EXPECT_NEAR(lostCoarse, lostFine, 0.05 * lostFine);
    EXPECT_LT(largestRatioChange, 0.05);
}

} // namespace wear_in_shear_test
} // namespace abrade
