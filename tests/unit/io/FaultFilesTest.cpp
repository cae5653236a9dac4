// The diagnostic files of a numerical fault (io/FaultFiles.hpp): a checkpoint that restores
// the state of the fault, a VTK frame, a message naming them; a folder that cannot be
// written still gives the fault's message.

#include "abrade/io/FaultFiles.hpp"

#include "abrade/io/CheckpointReader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

namespace abrade {
namespace fault_files_test {

// A sphere given a NaN velocity; returns the fault of the step after.
NumericalFault faultOf(Simulation& sim) {
    const MaterialId m = sim.addMaterial(Material{"granite", 28e9, 0.25, 0.5, 2650, false});
    sim.addSphere(Vec3(0, 0, 0.1), 0.01, m);
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), m);
    sim.run(5);
    sim.setMotion(0, Motion::Free, Vec3(std::numeric_limits<Real>::quiet_NaN(), 0, 0));
    try {
        sim.step();
    } catch (const NumericalFault& fault) {
        return fault;
    }
    throw std::logic_error("no fault");
}

// A simulation at its fault, and its checkpoint.
struct Faulty {
    Simulation sim{SimulationSettings{.fixedTimeStep = 1e-6}};
    NumericalFault fault = faultOf(sim);
    CheckpointWriter state = checkpointOf(sim);

    static CheckpointWriter checkpointOf(const Simulation& sim) {
        CheckpointWriter writer;
        sim.save(writer);
        return writer;
    }
};

TEST(FaultFiles, TheCheckpointRestoresTheStateOfTheFaultAndTheMessageNamesTheFiles) {
    const auto folder = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "fault-files" / "run";
    std::filesystem::remove_all(folder);
    Faulty f;
    const NumericalFault& fault = f.fault;
    const Simulation& sim = f.sim;
    try {
        throwWithFaultFiles(fault, folder, f.state, f.sim, WallView{});
        FAIL() << "no NumericalError";
    } catch (const NumericalError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.rfind(fault.what(), 0), 0u) << message;
        for (const char* name : {"fault.ckpt", "fault-particles.vtu", "fault-walls.vtu"}) {
            EXPECT_TRUE(std::filesystem::exists(folder / name)) << name;
            EXPECT_NE(message.find((folder / name).string()), std::string::npos) << message;
        }
    }
    const Simulation restored = Simulation::restore(CheckpointReader(folder / "fault.ckpt"), 1);
    EXPECT_EQ(restored.stepCount(), 6);
    EXPECT_EQ(restored.time(), sim.time());
    EXPECT_TRUE(std::isnan(restored.bodies().velocity[0].x()));
    EXPECT_EQ(restored.bodies().position[0].z(), sim.bodies().position[0].z());
}

TEST(FaultFiles, AFolderThatCannotBeWrittenStillGivesTheFaultsMessage) {
    const auto dir = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "fault-files";
    std::filesystem::create_directories(dir);
    const auto file = dir / "a-file";
    std::ofstream(file) << "not a folder\n";
    Faulty f;
    const NumericalFault& fault = f.fault;
    try {
        throwWithFaultFiles(fault, file / "out", f.state, f.sim, WallView{});
        FAIL() << "no NumericalError";
    } catch (const NumericalError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.rfind(fault.what(), 0), 0u) << message;
        EXPECT_NE(message.find("(no diagnostic files: "), std::string::npos) << message;
        EXPECT_NE(message.find("a-file/out/fault.ckpt"), std::string::npos) << message;
    }
}

} // namespace fault_files_test
} // namespace abrade
