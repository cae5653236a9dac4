/// A run saved after N steps and restored into a fresh Simulation continues bit for bit like
/// the run that was never interrupted, with 1 or 2 threads on either side of the save: clumps
/// and lone spheres thrown onto a bumpy mesh floor whose vertices move, between planes one of
/// which moves, over enough steps for contact-list rebuilds and time-step rechecks.
/// A member of Simulation left out of the checkpoint makes these comparisons fail.

#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SameState.hpp"

#include "../unit/io/IoTestSupport.hpp"
#include "TestScenes.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <omp.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace abrade {
namespace checkpoint_resume_test {

namespace fs = std::filesystem;
using test::expectSameState;
using test::sameBits;

constexpr int kSaveAt = 150, kSteps = 450;

/// 55 lone spheres and 8 clumps on a 5 × 5 × 3 lattice, pushed by a moving plane, and one
/// clump far above them all (no candidate contact: its members lag its body between builds).
Simulation makeScene(int threads) {
    SimulationSettings settings = test::floorSceneSettings(threads);
    settings.timeStepRecheckInterval = 25; // re-estimated 12 times after the save
    Simulation sim(settings);
    test::addFloorScene(sim, {.cellsPerSide = 5,
                              .layers = 3,
                              .loneSpheres = 55,
                              .clumps = 8,
                              .pushVelocity = 0.3,
                              .idleClump = true});
    return sim;
}

/// The checkpoint of `sim` written to `path`, and its bytes.
std::string saveTo(const Simulation& sim, const fs::path& path) {
    CheckpointWriter writer;
    sim.save(writer);
    writer.write(path);
    return test::readFileBytes(path);
}

/// What a run produced from the save to the end: the figures after every step, the time step
/// in use, the builds, and the final state as checkpoint bytes.
struct Continuation {
    std::vector<SimulationStats> series;
    std::vector<Real> timeSteps;
    std::int64_t buildsAtSave = 0;
    std::string finalState;
};

Continuation continueToEnd(Simulation& sim, const fs::path& finalPath) {
    Continuation c;
    c.buildsAtSave = sim.buildCount();
    while (sim.stepCount() < kSteps) {
        sim.step();
        c.series.push_back(sim.stats());
        c.timeSteps.push_back(sim.timeStep());
    }
    c.finalState = saveTo(sim, finalPath);
    return c;
}

TEST(CheckpointResume, ContinuesBitForBitWithOneOrTwoThreads) {
    ASSERT_GE(omp_get_thread_limit(), 2);
    const fs::path directory = test::freshTestDirectory("CheckpointResume");
    // The uninterrupted runs, saving on the way (save() is const: it cannot disturb them).
    std::string saved[2];
    Continuation reference[2];
    std::optional<Simulation> atSave; // an in-memory copy of the state saved
    for (int threads : {1, 2}) {
        Simulation sim = makeScene(threads);
        sim.run(kSaveAt);
        saved[threads - 1] = saveTo(sim, directory / fmt::format("saved{}.ck", threads));
        if (threads == 1) atSave.emplace(sim);
        reference[threads - 1] = continueToEnd(sim, directory / "end.ck");
    }
    const Continuation& ref = reference[0];
    // The state does not depend on the thread count, and the file does not record it.
    EXPECT_EQ(saved[0], saved[1]);
    EXPECT_EQ(reference[1].finalState, ref.finalState);

    // The continuation must exercise what a checkpoint could lose: list rebuilds, time-step
    // changes, and touching sphere, plane and mesh contacts with shear springs.
    {
        Simulation probe = Simulation::restore(CheckpointReader(directory / "saved1.ck"), 1);
        std::size_t springs = 0;
        const HistoryColumns& history = probe.sphereContacts().history;
        for (std::size_t k = 0; k < history.size(); ++k)
            springs += history[k].shearForce.squaredNorm() > 0;
        std::size_t pushed = 0; // touching the moving plane
        for (std::size_t k = 0; k < probe.wallContacts().size(); ++k)
            pushed += keySecond(probe.wallContacts().keys[k]) == 0 &&
                      probe.wallContacts().output[k].overlap > 0;
        std::printf("at the save: %zu sphere contacts (%zu with a spring), %zu plane and mesh "
                    "contacts (%zu on the mesh, %zu on the moving plane)\n",
                    probe.stats().sphereContacts, springs, probe.stats().wallContacts,
                    probe.meshContacts().contactCount(), pushed);
        EXPECT_GT(probe.stats().sphereContacts, 10u);
        EXPECT_GT(probe.meshContacts().contactCount(), 5u);
        EXPECT_GT(pushed, 0u);
        EXPECT_GT(springs, 10u);
    }
    std::size_t timeStepChanges = 0;
    for (std::size_t k = 1; k < ref.timeSteps.size(); ++k)
        timeStepChanges += ref.timeSteps[k] != ref.timeSteps[k - 1];
    const std::int64_t rebuilds =
        Simulation::restore(CheckpointReader(directory / "end.ck"), 1).buildCount() -
        ref.buildsAtSave;
    EXPECT_GE(rebuilds, 3);
    EXPECT_GE(timeStepChanges, 3u);

    Simulation uninterrupted = makeScene(1);
    uninterrupted.run(kSteps);
    for (int savedWith : {1, 2})
        for (int restoredWith : {1, 2}) {
            const std::string label =
                fmt::format("saved with {} thread(s), restored with {}", savedWith, restoredWith);
            const fs::path file = directory / fmt::format("saved{}.ck", savedWith);
            Simulation restored = Simulation::restore(CheckpointReader(file), restoredWith);
            EXPECT_EQ(restored.settings().threads, restoredWith);
            EXPECT_EQ(saveTo(restored, directory / "again.ck"), saved[savedWith - 1]) << label;
            expectSameState(restored, *atSave, label + ", at the save");
            const Continuation resumed = continueToEnd(restored, directory / "resumed.ck");
            EXPECT_TRUE(sameBits(resumed.series, ref.series)) << label;
            EXPECT_TRUE(sameBits(resumed.timeSteps, ref.timeSteps)) << label;
            EXPECT_TRUE(resumed.finalState == ref.finalState) << label;
            expectSameState(restored, uninterrupted, label + ", at the end");
        }
    std::printf("checkpoint resume: saved at step %d of %d, then %lld rebuilds and %zu time-step "
                "changes; identical bits for 1/2 threads before and after\n",
                kSaveAt, kSteps, static_cast<long long>(rebuilds), timeStepChanges);
}

TEST(CheckpointResume, ASmallDifferenceInTheRestoredStateIsSeen) {
    // The comparisons above must be able to fail: a restored state that differs from the
    // saved one in one velocity component by one part in 10⁹ ends elsewhere.
    const fs::path directory = test::freshTestDirectory("CheckpointResumeControl");
    Simulation sim = makeScene(1);
    sim.run(kSaveAt);
    saveTo(sim, directory / "saved.ck");
    const Continuation reference = continueToEnd(sim, directory / "end.ck");
    Simulation restored = Simulation::restore(CheckpointReader(directory / "saved.ck"), 1);
    const BodyId body = 7;
    Vec3 velocity = restored.bodies().velocity[body];
    velocity.x() *= 1 + 1e-9;
    restored.setMotion(body, Motion::Free, velocity, restored.bodies().angularVelocity[body]);
    const Continuation perturbed = continueToEnd(restored, directory / "perturbed.ck");
    EXPECT_NE(perturbed.finalState, reference.finalState);
    EXPECT_FALSE(sameBits(restored.bodies().position, sim.bodies().position));
}

} // namespace checkpoint_resume_test
} // namespace abrade
