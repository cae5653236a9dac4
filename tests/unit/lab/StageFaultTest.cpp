// A numerical fault inside a lab stage: the stage named, the sample kept, and the diagnostic
// files (fault.ckpt a sample checkpoint that restores the state of the fault, the VTK frame).

#include "abrade/lab/StageFault.hpp"

#include "abrade/lab/SampleCheckpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace abrade {
namespace stage_fault_test {

constexpr Real kDt = 1e-5;

// A sphere in an empty cell, given a NaN velocity after two good steps.
PreparedSample faultySample() {
    SimulationSettings settings;
    settings.fixedTimeStep = kDt;
    PreparedSample sample;
    sample.sim = std::make_unique<Simulation>(settings);
    Simulation& sim = *sample.sim;
    const MaterialId m = sim.addMaterial(Material{"rock", 1e8, 0.25, 0.5, 2650, false});
    sample.cell = addTriaxialCell(sim, 0.04, 0.05, 12, 4, m, m);
    const BodyId body = sim.addSphere(Vec3(0.01, 0, 0.025), 0.005, m);
    sim.run(2);
    sim.setMotion(body, Motion::Free, Vec3(0, std::numeric_limits<Real>::quiet_NaN(), 0));
    return sample;
}

TEST(StageFault, ANumericalFaultInAStageNamesItAndKeepsTheSample) {
    PreparedSample sample = faultySample();
    const Simulation* sim = sample.sim.get();
    try {
        runStage("stage 'iso5'", "iso5", sample, [&] { sample.sim->run(10); });
        FAIL() << "no fault";
    } catch (const StageFault& fault) {
        EXPECT_EQ(fault.details().stage, "stage 'iso5'");
        EXPECT_EQ(fault.details().step, 3);
        EXPECT_EQ(fault.details().quantity, FaultQuantity::Velocity);
        EXPECT_EQ(fault.folder(), "iso5");
        EXPECT_EQ(std::string(fault.what()).rfind("stage 'iso5', step 3 (t = 3e-05 s): body 0", 0),
                  0u)
            << fault.what();
        // The same simulation, as the faulty step left it.
        EXPECT_EQ(fault.sample().sim.get(), sim);
        EXPECT_EQ(fault.sample().sim->stepCount(), 3);
        EXPECT_EQ(sample.sim, nullptr);
    }
}

TEST(StageFault, AnInnerStageKeepsItsName) {
    PreparedSample outer = faultySample();
    try {
        runStage("test 'shear5'", "shear5", outer, [&] {
            PreparedSample inner = faultySample();
            runStage("stage 'iso5'", "iso5", inner, [&] { inner.sim->step(); });
        });
        FAIL() << "no fault";
    } catch (const StageFault& fault) {
        EXPECT_EQ(fault.details().stage, "stage 'iso5'");
        EXPECT_EQ(fault.folder(), "iso5");
        EXPECT_NE(outer.sim, nullptr); // the outer sample was not taken
    }
}

TEST(StageFault, TheFaultFilesHoldTheStateAtTheFaultAndAreNamedInTheMessage) {
    const auto out = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "stage-fault";
    std::filesystem::remove_all(out);
    PreparedSample sample = faultySample();
    try {
        runStage("stage 'iso5'", "iso5", sample, [&] { sample.sim->run(10); });
        FAIL() << "no fault";
    } catch (const StageFault& fault) {
        try {
            throwWithStageFaultFiles(fault, out);
        } catch (const NumericalError& error) {
            const std::string message = error.what();
            EXPECT_EQ(message.rfind(fault.what(), 0), 0u) << message;
            for (const char* name : {"fault.ckpt", "fault-particles.vtu", "fault-walls.vtu"}) {
                EXPECT_TRUE(std::filesystem::exists(out / "iso5" / name)) << name;
                EXPECT_NE(message.find((out / "iso5" / name).string()), std::string::npos)
                    << message;
            }
        }
        const PreparedSample restored = loadSampleCheckpoint(out / "iso5" / "fault.ckpt", 1);
        const Simulation& a = *restored.sim;
        const Simulation& b = *fault.sample().sim;
        EXPECT_EQ(a.stepCount(), 3);
        EXPECT_EQ(a.time(), b.time());
        EXPECT_TRUE(std::isnan(a.bodies().velocity[0].y()));
        EXPECT_EQ(a.bodies().position[0].x(), b.bodies().position[0].x());
        EXPECT_EQ(restored.cell.membrane, fault.sample().cell.membrane);
        EXPECT_EQ(restored.cell.around, 12);
    }
}

} // namespace stage_fault_test
} // namespace abrade
