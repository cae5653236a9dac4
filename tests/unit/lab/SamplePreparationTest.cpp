// Sample preparation end to end on a small sample of coarse clumps (4 spheres each), so that
// it runs in seconds: every clump inside the cell, the sample at rest and seated, porosity
// from an independent prism volume, a coordination number of a settled packing.

#include "abrade/lab/SamplePreparation.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/CheckpointReader.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "unit/lab/SmallSample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace abrade {
namespace sample_preparation_test {

using test::smallSample;

TEST(SamplePreparation, ASmallSampleSettlesInsideTheCellAndIsSeated) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "sample-preparation";
    const TriaxialExperimentConfig config = smallSample(folder);
    PreparedSample sample = prepareSample(config, [](const std::string&) {});
    Simulation& sim = *sample.sim;
    const SampleReport& r = sample.report;

    ASSERT_EQ(r.count, 25u);
    EXPECT_TRUE(r.grading.ok());
    EXPECT_LT(r.unbalancedRatio, config.sample.restRatio);
    // Seated: the target height reached, or the platen carrying the seating stress.
    EXPECT_TRUE(r.height <= config.sample.height * (1 + 1e-12) ||
                r.topStress >= config.sample.seatingStress)
        << "height " << r.height << " stress " << r.topStress;
    EXPECT_EQ(sim.settings().gravity, Vec3::Zero());

    // Every member sphere inside the cell, to within a contact overlap: 0.1 mm, the Hertz
    // overlap of a 10 mm sphere on a wall under the whole seating force (10 N) at G = 0.1 GPa.
    const Real radius = 0.5 * config.sample.diameter, top = cellHeight(sim, sample.cell);
    const SphereStore& spheres = sim.spheres();
    for (std::size_t s = 0; s < spheres.size(); ++s) {
        const SphereGeometry& g = spheres.geometry[s];
        // The facets' mid-lines are at the radius; between them the polygon reaches out to
        // radius / cos(π/24).
        EXPECT_LE(g.position.head<2>().norm() + g.radius,
                  radius / std::cos(std::numbers::pi / 24) + 1e-4);
        EXPECT_GE(g.position.z() - g.radius, -1e-4);
        EXPECT_LE(g.position.z() + g.radius, top + 1e-4);
    }

    // Porosity against the prism of the 24-gon between the platens.
    const int n = config.cell.membraneAround;
    const Real rv = radius / std::cos(std::numbers::pi / n);
    const Real prism = 0.5 * n * rv * rv * std::sin(2 * std::numbers::pi / n) * r.height;
    Real solid = 0;
    for (std::size_t b = 0; b < sim.bodies().size(); ++b)
        solid += sim.bodies().mass[b] / 2650;
    EXPECT_NEAR(r.porosity, 1 - solid / prism, 1e-9);
    EXPECT_GT(r.porosity, 0.25);
    EXPECT_LT(r.porosity, 0.9);
    // At rest under gravity, no clump floats: each touches another clump or a wall.
    std::vector<int> touches(sim.bodies().size(), 0);
    const auto body = sim.sphereBodies();
    const ContactSet& pairs = sim.sphereContacts();
    for (std::size_t k = 0; k < pairs.size(); ++k)
        if (pairs.output[k].overlap > 0) {
            ++touches[std::size_t(body[pairs.first[k]])];
            ++touches[std::size_t(body[pairs.second[k]])];
        }
    const ContactSet& walls = sim.wallContacts();
    for (std::size_t k = 0; k < walls.size(); ++k)
        if (walls.output[k].overlap > 0) ++touches[std::size_t(body[walls.first[k]])];
    const MeshContactList& mesh = sim.meshContacts();
    for (std::int32_t g = 0; g < mesh.groupCount(); ++g)
        touches[std::size_t(body[mesh.sphere(g)])] += int(mesh.contacts(g).size());
    for (std::size_t b = 0; b < touches.size(); ++b)
        EXPECT_GT(touches[b], 0) << "clump " << b << " touches nothing";
    EXPECT_GT(r.coordination, 0.5);
    EXPECT_NEAR(r.mass, solid * 2650, 1e-9 * r.mass);
}

TEST(SamplePreparation, KineticSpeedIsTheSpeedOfTheKineticEnergyOverTheMass) {
    Simulation sim(SimulationSettings{});
    const MaterialId m = sim.addMaterial(Material{"rock", 1e8, 0.25, 0.5, 2650, false});
    // Equal spheres far apart: one at 2 m/s, one spinning at 100 rad/s.
    sim.addSphere(Vec3(0, 0, 0), 0.01, m, Vec3(2, 0, 0));
    BodyDescription spinning;
    spinning.members = {Sphere{Vec3::Zero(), 0.01}};
    spinning.mass = sim.bodies().mass[0];
    spinning.principalInertia = Vec3::Constant(0.4 * spinning.mass * 1e-4);
    spinning.position = Vec3(1, 0, 0);
    spinning.angularVelocity = Vec3(0, 0, 100);
    spinning.material = m;
    sim.addBody(spinning);
    const Real mass = spinning.mass, energy = 0.5 * mass * 4 + 0.5 * 0.4 * mass * 1e-4 * 1e4;
    EXPECT_NEAR(kineticSpeed(sim), std::sqrt(2 * energy / (2 * mass)), 1e-12);
}

// Two two-sphere clumps stacked so that both member pairs overlap, and a lone sphere touching
// one member of the lower clump: 3 overlapping sphere pairs make 2 particle contacts among 3
// particles.
TEST(SamplePreparation, ParticleContactsCountClumpPairsAndTheSpherePairsThatMakeThem) {
    Simulation sim(SimulationSettings{});
    const MaterialId m = sim.addMaterial(Material{"rock", 1e8, 0.25, 0.5, 2650, false});
    auto addPair = [&](Real height) {
        BodyDescription clump;
        clump.members = {Sphere{Vec3(-0.01, 0, 0), 0.01}, Sphere{Vec3(0.01, 0, 0), 0.01}};
        clump.mass = 0.01;
        clump.principalInertia = Vec3(1e-6, 2e-6, 2e-6);
        clump.position = Vec3(0.01, 0, height);
        clump.material = m;
        sim.addBody(clump);
    };
    addPair(0);
    addPair(0.019);                            // 1 mm overlap at each member pair
    sim.addSphere(Vec3(0.039, 0, 0), 0.01, m); // 1 mm overlap with the lower clump's right member
    sim.run(1);
    const ParticleContacts contacts = particleContacts(sim);
    EXPECT_DOUBLE_EQ(contacts.coordination, 2.0 * 2 / 3);
    EXPECT_DOUBLE_EQ(contacts.spherePairsPerContact, 1.5);
}

// With a force criterion no sample meets (1e-12 of a weight), the settling phases end on the
// kinetic speed when it is set, and without it the preparation stops at the time limit.
TEST(SamplePreparation, ASettlingPhaseEndsOnTheKineticSpeedWhenItIsSet) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "sample-rest-speed";
    TriaxialExperimentConfig config = smallSample(folder);
    config.sample.restRatio = 1e-12;
    config.sample.maxSettleTime = 0.5;
    EXPECT_THROW(
        {
            try {
                prepareSample(config, [](const std::string&) {});
            } catch (const NumericalError& e) {
                EXPECT_NE(std::string(e.what()).find("sample.rest_speed"), std::string::npos)
                    << e.what();
                throw;
            }
        },
        NumericalError);
    config.sample.restSpeed = 0.05; // m/s: a settled deposit of these soft clumps goes below
    const PreparedSample sample = prepareSample(config, [](const std::string&) {});
    // It ended on the speed: below 5 cm/s at the end, within the time limits.
    EXPECT_LT(kineticSpeed(*sample.sim), *config.sample.restSpeed);
    EXPECT_LT(sample.report.simulatedTime, 3 * config.sample.maxSettleTime);
    // Not before the largest clump could have fallen its size, in each of the two settlings
    // (the deposit starts at rest: without that wait the deposition would end at once).
    EXPECT_GE(sample.report.simulatedTime, 2 * fallTime(*sample.sim, config.sample.gravity));
    EXPECT_GT(fallTime(*sample.sim, config.sample.gravity), 0.02);
}

TEST(SamplePreparation, FallTimeIsThatOfTheLargestClumpFallingItsSize) {
    Simulation sim(SimulationSettings{});
    const MaterialId m = sim.addMaterial(Material{"rock", 1e8, 0.25, 0.5, 2650, false});
    sim.addSphere(Vec3(0, 0, 0), 0.01, m);
    sim.addSphere(Vec3(1, 0, 0), 0.03, m);
    EXPECT_NEAR(fallTime(sim, 9.81), std::sqrt(2 * 0.06 / 9.81), 1e-15);
}

// The time limit of a phase counts from its start: a preparation stopped at the limit and
// resumed with a raised sample.max_settle_time runs on to the new limit (as the error says).
TEST(SamplePreparation, AResumedPreparationGetsARaisedTimeLimit) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "sample-raised-limit";
    std::filesystem::remove_all(folder);
    TriaxialExperimentConfig config = smallSample(folder);
    config.sample.restRatio = 1e-12; // never at rest
    config.sample.maxSettleTime = 0.02;
    const PreparationCheckpoint checkpoint{folder / "preparation.ckpt", 200, true};
    auto savedTime = [&] {
        return Simulation::restore(CheckpointReader(checkpoint.file), 1).time();
    };
    const auto quiet = [](const std::string&) {};
    EXPECT_THROW(prepareSample(config, quiet, checkpoint), NumericalError);
    const Real first = savedTime();
    EXPECT_LE(first, 0.02 + 1e-3);
    config.sample.maxSettleTime = 0.04;
    EXPECT_THROW(prepareSample(config, quiet, checkpoint), NumericalError);
    EXPECT_GT(savedTime(), 0.03) << "first stop at " << first << " s";
    // The same with the rest criteria eased, as the message suggests; but a preparation of
    // another sample (another seed) is not taken up.
    config.sample.maxSettleTime = 0.05;
    config.sample.restRatio = 2e-12;
    EXPECT_THROW(prepareSample(config, quiet, checkpoint), NumericalError);
    config.run.seed = 5;
    try {
        prepareSample(config, quiet, checkpoint);
        FAIL() << "a preparation made with seed 1 was resumed with seed 5";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(checkpoint.file.string() +
                                             ": made with other settings than the experiment's "
                                             "(run.seed was 1 there and is 5"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SamplePreparation, TheSampleCheckpointContinuesBitForBit) {
    const std::filesystem::path folder =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "sample-checkpoint";
    TriaxialExperimentConfig config = smallSample(folder);
    config.particles.count = 12;
    PreparedSample sample = prepareSample(config, [](const std::string&) {});
    saveSampleCheckpoint(folder / "sample.ckpt", *sample.sim, sample.cell);
    PreparedSample loaded = loadSampleCheckpoint(folder / "sample.ckpt", 2);
    EXPECT_EQ(loaded.cell.membrane, sample.cell.membrane);
    EXPECT_EQ(loaded.cell.top, sample.cell.top);
    EXPECT_EQ(loaded.cell.radius, sample.cell.radius);
    // Both compressed by the top platen for a while: the same state, bit for bit.
    for (PreparedSample* s : {&sample, &loaded}) {
        setCellMotion(*s->sim, s->cell, -0.01, {});
        s->sim->run(500);
    }
    const BodyStore &a = sample.sim->bodies(), &b = loaded.sim->bodies();
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.position[i], b.position[i]);
        EXPECT_EQ(a.angularMomentum[i], b.angularMomentum[i]);
    }
    EXPECT_EQ(platenStresses(*sample.sim, sample.cell), platenStresses(*loaded.sim, loaded.cell));
}

} // namespace sample_preparation_test
} // namespace abrade
