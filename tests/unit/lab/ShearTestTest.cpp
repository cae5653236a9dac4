// A shear test on the small sample: stress-controlled to q/p′ = 0.5, then strain-controlled
// to 2%: measurements at the set strain interval, the deviator reached, the membrane holding
// the confining pressure, the sample resisting (q > 0), the inertial number of the set rate,
// the energy columns.

#include "abrade/lab/ShearTest.hpp"
#include "abrade/lab/IsotropicCompression.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "abrade/lab/SamplePreparation.hpp"

#include "unit/lab/SmallSample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace abrade {
namespace shear_test_test {

// The rows of `test` run on the compressed small sample.
std::vector<ShearMeasurement> shearRows(PreparedSample& sample, const ShearTestConfig& test,
                                        ClumpWear& wear) {
    std::vector<ShearMeasurement> rows;
    ShearTestOutputs outputs;
    outputs.measure = [&](const ShearMeasurement& m) { rows.push_back(m); };
    outputs.progress = [](const std::string&) {};
    ShearTestState state;
    runShearTest(*sample.sim, sample.cell, test, test::smallSampleStage().pressure,
                 test::smallSampleServo(), wear, state, outputs);
    return rows;
}

TEST(ShearTest, StressThenStrainControlledWithMeasurementsEveryInterval) {
    test::CompressedSmallSample compressed("shear");
    const Simulation& sim = *compressed.sample.sim;
    const IsotropicStageConfig stage = test::smallSampleStage();

    const ShearTestConfig test = test::shortShear(0.5, 0.02);
    const std::vector<ShearMeasurement> rows =
        shearRows(compressed.sample, test, compressed.noWear);

    ASSERT_GE(rows.size(), 20u);
    EXPECT_EQ(rows.front().axialStrain, 0.0);
    EXPECT_EQ(rows.front().volumetricStrain, 0.0);
    EXPECT_GE(rows.back().axialStrain, test.finalAxialStrain);
    for (std::size_t i = 1; i + 1 < rows.size(); ++i)
        EXPECT_GE(rows[i].axialStrain - rows[i - 1].axialStrain, 0.99 * test.outputInterval) << i;

    // The stress-controlled part reached its ratio; the deviator stayed on afterwards.
    Real largestRatio = 0, meanQ = 0;
    int strainControlled = 0;
    const Real d = [&] {
        Real sum = 0;
        for (std::size_t b = 0; b < sim.bodies().size(); ++b)
            sum += std::cbrt(6 * sim.bodies().mass[b] / (std::numbers::pi * 2650));
        return sum / Real(sim.bodies().size());
    }();
    for (const ShearMeasurement& m : rows) {
        EXPECT_EQ(shearRow(m).size(), shearColumns().size());
        // Every touching pair of clumps touches through at least one pair of members.
        EXPECT_GE(m.spherePairsPerContact, 1.0) << m.axialStrain;
        largestRatio = std::max(largestRatio, m.stressRatio);
        // The membrane holds the confining pressure while the sample is sheared (measured:
        // within 1%; docs/triaxial-cell.md).
        EXPECT_NEAR(m.membraneStress, stage.pressure, 0.02 * stage.pressure) << m.axialStrain;
        if (m.time > 0 && m.axialStrain > 0.005 && m.axialStrain < test.finalAxialStrain) {
            ++strainControlled;
            meanQ += m.q;
            // At the set rate: I = ε̇ d √(ρ/p′) to the rate measured between rows (2%).
            EXPECT_NEAR(m.inertialNumber, test.axialStrainRate * d * std::sqrt(2650 / m.p),
                        0.02 * m.inertialNumber);
        }
    }
    // The last row is measured on the final state: its contact figures are that state's.
    const ParticleContacts last = particleContacts(sim);
    EXPECT_EQ(rows.back().coordination, last.coordination);
    EXPECT_EQ(rows.back().spherePairsPerContact, last.spherePairsPerContact);
    EXPECT_GE(largestRatio, 0.5);
    ASSERT_GT(strainControlled, 5);
    EXPECT_GT(meanQ / strainControlled, 0);

    // The energy columns, summed over the steps from zero at the start (the sums themselves
    // are checked against the energy of contacts in TriaxialCell.TheWallsWorkIsTheEnergyOf
    // TheirContacts and LocalDampingDecay.TheDampingWorkIsTheEnergyLost): the platens
    // compress the sample, so the walls' work grows in every strain-controlled row, and the
    // damping takes a part of it (measured: 0.1%).
    EXPECT_EQ(rows.front().boundaryWork, 0.0);
    EXPECT_EQ(rows.front().dampingWork, 0.0);
    for (std::size_t i = 1; i < rows.size(); ++i) {
        if (rows[i].axialStrain > 0.005 && rows[i].axialStrain > rows[i - 1].axialStrain) {
            EXPECT_GT(rows[i].boundaryWork, rows[i - 1].boundaryWork) << rows[i].axialStrain;
        }
    }
    EXPECT_GT(rows.back().dampingWork, 0);
    EXPECT_LT(rows.back().dampingWork, rows.back().boundaryWork);
}

// The membrane gives way as fast as the particles push it out. At the paper's rate the top
// platen moves at 45 mm/s, more than twice the speed at which the membrane may wrap inward
// (0.02 m/s); capped at that speed outward too, the membrane lagged the bulging sample and
// read up to three times p. Here the platen moves at twice the small sample's wrapping cap;
// measured, the membrane's stress over the rows: mean +2.5% of p and largest +3.3%; without
// the servo following the particles +3.3% and +5.5%; with the two-way cap +24% and +38%.
TEST(ShearTest, TheMembraneHoldsThePressureWhenThePlatenOutrunsItsWrappingSpeed) {
    test::CompressedSmallSample compressed("shear-fast-platen");
    const ServoSettings servo = test::smallSampleServo();
    const IsotropicStageConfig stage = test::smallSampleStage();

    ShearTestConfig test = test::shortShear(0, 0.02);
    test.axialStrainRate = 2 * servo.membraneWrapSpeed / compressed.sample.report.height;
    const std::vector<ShearMeasurement> rows =
        shearRows(compressed.sample, test, compressed.noWear);

    ASSERT_GE(rows.size(), 20u);
    Real largest = 0, mean = 0;
    for (const ShearMeasurement& m : rows) {
        largest = std::max(largest, m.membraneStress);
        mean += m.membraneStress / Real(rows.size());
    }
    EXPECT_LT(mean, 1.03 * stage.pressure);
    EXPECT_LT(largest, 1.05 * stage.pressure);
}

TEST(ShearTest, AWornTestResumedFromItsCheckpointOnTwoThreadsGivesTheSameRowsBitForBit) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "shear-resume";
    PreparedSample sample = test::preparedSmallSample("shear-resume");
    Simulation& sim = *sample.sim;
    WearSettings settings;
    settings.coefficient = 1e-5;
    ClumpWear wear(sim, settings);
    test::compressSmallSample(sample, wear);
    const ServoSettings servo = test::smallSampleServo();
    const IsotropicStageConfig stage = test::smallSampleStage();

    const ShearTestConfig test = test::shortShear(0.3, 0.01);
    // Through, saving a checkpoint once, in the strain-controlled part.
    const std::filesystem::path file = folder / "test.ckpt";
    std::vector<double> through;
    bool saved = false;
    ShearTestOutputs outputs;
    outputs.measure = [&](const ShearMeasurement& m) {
        const std::vector<double> row = shearRow(m);
        through.insert(through.end(), row.begin(), row.end());
    };
    outputs.progress = [](const std::string&) {};
    outputs.checkpointInterval = 500;
    outputs.checkpoint = [&](const ShearTestState& state) {
        if (saved || state.part != 2 || state.rows.size() < 3 * shearColumns().size()) return;
        saveSampleCheckpoint(file, sim, sample.cell, &wear, &state);
        saved = true;
    };
    ShearTestState state;
    runShearTest(sim, sample.cell, test, stage.pressure, servo, wear, state, outputs);
    ASSERT_TRUE(saved);
    ASSERT_GT(wear.totals().events, 0);

    // Resumed, on two threads where the run through had one: the rows before the checkpoint
    // come with it, the rest are made again, the same to the last bit (results never depend
    // on the thread count).
    WornSample resumed = loadWornSample(file, 2, settings);
    std::vector<double> again = resumed.test.rows;
    ASSERT_LT(again.size(), through.size());
    outputs.checkpoint = {};
    outputs.measure = [&](const ShearMeasurement& m) {
        const std::vector<double> row = shearRow(m);
        again.insert(again.end(), row.begin(), row.end());
    };
    runShearTest(*resumed.sample.sim, resumed.sample.cell, test, stage.pressure, servo,
                 *resumed.wear, resumed.test, outputs);
    EXPECT_EQ(again, through);
    EXPECT_EQ(resumed.test.rows, state.rows);
}

} // namespace shear_test_test
} // namespace abrade
