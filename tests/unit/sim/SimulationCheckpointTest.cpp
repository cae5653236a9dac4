#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/InputErrorMessage.hpp"

#include "../contact/MeshFixtures.hpp"
#include "../io/CheckpointTestSupport.hpp"
#include "../io/IoTestSupport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace abrade {
namespace simulation_checkpoint_test {

namespace fs = std::filesystem;
using test::inputErrorMessage;

const std::vector<std::string> kSections = {"sim.settings", "sim.materials", "sim.contacts",
                                            "sim.bodies",   "sim.spheres",   "sim.planes",
                                            "sim.meshes",   "sim.clock",     "sim.mesh-contacts"};

/// A few spheres and a clump settling on a plane and a mesh patch, 50 steps in: every section
/// non-empty.
Simulation settledScene() {
    SimulationSettings settings;
    settings.gravity = Vec3(0, 0, -9.81);
    Simulation sim(settings);
    const MaterialId soft = sim.addMaterial(Material{"soft", 50e6, 0.25, 0.5, 2650, false});
    sim.addPlane(Vec3::Zero(), Vec3::UnitZ(), soft);
    sim.addMesh(test::flatGrid(-2, 2, -2, 2, 5e-3), soft);
    // Overlaps of 1 µm: gentle contacts that last.
    sim.addSphere(Vec3(0, 0, 5e-3 - 1e-6), 5e-3, soft);
    sim.addSphere(Vec3(0, 10e-3 - 1e-6, 5e-3 - 1e-6), 5e-3, soft);
    BodyDescription clump;
    clump.members = {{Vec3(3e-3, 0, 0), 4e-3}, {Vec3(-3e-3, 0, 0), 4e-3}};
    clump.mass = 1e-3;
    clump.principalInertia = Vec3(1e-8, 2e-8, 2e-8);
    clump.position = Vec3(0, -9e-3, 4e-3 - 1e-6);
    clump.material = soft;
    sim.addBody(clump);
    sim.run(50);
    EXPECT_GT(sim.sphereContacts().size(), 0u);
    EXPECT_GT(sim.meshContacts().contactCount(), 0u);
    return sim;
}

/// The bytes of settledScene() saved at `path`.
std::string savedScene(const fs::path& path) {
    Simulation sim = settledScene();
    CheckpointWriter writer;
    sim.save(writer);
    writer.write(path);
    return test::readFileBytes(path);
}

/// The message of the InputError that restoring `bytes` throws.
std::string refusal(const fs::path& path, std::string_view bytes) {
    test::writeTextFile(path, bytes);
    return inputErrorMessage([&] { Simulation::restore(CheckpointReader(path), 1); });
}

bool contains(const std::string& message, std::string_view part) {
    return message.find(part) != std::string::npos;
}

TEST(SimulationCheckpoint, WritesTheDocumentedSections) {
    const fs::path directory = test::freshTestDirectory("SimCheckpointSections");
    const test::RawCheckpoint raw = test::parseCheckpoint(savedScene(directory / "good.ck"));
    std::vector<std::string> names;
    for (const test::RawSection& s : raw.sections)
        names.push_back(s.name);
    std::vector<std::string> expected = kSections;
    std::sort(expected.begin(), expected.end());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, expected);
}

// In memory a contact set holds its histories and outputs as columns; the file keeps the rows
// of docs/checkpoint-format.md, as before the columns, so that older checkpoints restore: per
// set the keys, then per contact F_s (x y z), ΣS and ΣW, then per contact F_n, S and δ. Read
// here number by number, apart from the code that writes them.
TEST(SimulationCheckpoint, StoresContactHistoriesAndOutputsAsRows) {
    const fs::path directory = test::freshTestDirectory("SimCheckpointContactRows");
    const Simulation sim = settledScene();
    CheckpointWriter writer;
    sim.save(writer);
    writer.write(directory / "rows.ck");
    const CheckpointReader file(directory / "rows.ck");
    CheckpointSectionReader section = file.section("sim.contacts");
    std::size_t springs = 0;
    for (const ContactSet* set : {&sim.sphereContacts(), &sim.wallContacts()}) {
        ASSERT_GT(set->size(), 0u);
        std::vector<std::uint64_t> keys;
        section.read(keys);
        EXPECT_EQ(keys, set->keys);
        ASSERT_EQ(section.readCount(5 * sizeof(Real)), set->size());
        for (std::size_t k = 0; k < set->size(); ++k) {
            const ShearHistory h = set->history[k];
            for (const Real expected : {h.shearForce.x(), h.shearForce.y(), h.shearForce.z(),
                                        h.slidingDistance, h.frictionalWork})
                EXPECT_EQ(section.read<Real>(), expected) << "history of contact " << k;
            springs += h.shearForce.squaredNorm() > 0;
        }
        ASSERT_EQ(section.readCount(3 * sizeof(Real)), set->size());
        for (std::size_t k = 0; k < set->size(); ++k) {
            const ContactOutput o = set->output[k];
            for (const Real expected : {o.normalForce, o.sliding, o.overlap})
                EXPECT_EQ(section.read<Real>(), expected) << "output of contact " << k;
        }
    }
    EXPECT_GT(springs, 0u); // the rows hold springs, not only zeros
}

TEST(SimulationCheckpoint, RefusesTruncatedOrFlippedFilesNamingTheSection) {
    const fs::path directory = test::freshTestDirectory("SimCheckpointDamage");
    const std::string good = savedScene(directory / "good.ck");
    const fs::path path = directory / "bad.ck";
    for (const test::RawSection& s : test::parseCheckpoint(good).sections) {
        const std::size_t middle = s.payloadOffset + s.payload.size() / 2;
        std::string message = refusal(path, std::string_view(good).substr(0, middle));
        EXPECT_TRUE(contains(message, path.string())) << message;
        EXPECT_TRUE(contains(message, "truncated")) << message;
        EXPECT_TRUE(contains(message, "section '" + s.name + "'")) << message;
        EXPECT_TRUE(contains(message, "ends at offset " + std::to_string(middle))) << message;
        std::string flipped = good;
        flipped[middle] = char(flipped[middle] ^ 0x01);
        message = refusal(path, flipped);
        EXPECT_TRUE(contains(message, "corrupted: checksum mismatch")) << s.name << message;
    }
    std::string other = good;
    test::putLittleEndian(other, 8, 99, 4);
    EXPECT_TRUE(contains(refusal(path, other), "unsupported checkpoint version 99"));
    other = good;
    other[0] = 'a';
    EXPECT_TRUE(contains(refusal(path, other), "not an abrade checkpoint"));
}

TEST(SimulationCheckpoint, RefusesAMissingSectionOrOneOfTheWrongSize) {
    const fs::path directory = test::freshTestDirectory("SimCheckpointWrongSize");
    const test::RawCheckpoint good = test::parseCheckpoint(savedScene(directory / "good.ck"));
    const fs::path path = directory / "bad.ck";
    for (std::size_t i = 0; i < good.sections.size(); ++i) {
        const std::string& name = good.sections[i].name;
        test::RawCheckpoint edited = good;
        edited.sections.erase(edited.sections.begin() + std::ptrdiff_t(i));
        std::string message = refusal(path, test::assembleCheckpoint(edited));
        EXPECT_TRUE(contains(message, path.string())) << message;
        EXPECT_TRUE(contains(message, "missing section '" + name + "'")) << message;
        for (const bool longer : {true, false}) {
            edited = good;
            std::string& payload = edited.sections[i].payload;
            if (longer)
                payload.push_back('\0');
            else
                payload.pop_back();
            message = refusal(path, test::assembleCheckpoint(edited));
            EXPECT_TRUE(contains(message, "section '" + name + "' has the wrong size"))
                << (longer ? "longer: " : "shorter: ") << message;
        }
    }
}

TEST(SimulationCheckpoint, RefusesIdsOutOfRange) {
    const fs::path directory = test::freshTestDirectory("SimCheckpointIds");
    const test::RawCheckpoint good = test::parseCheckpoint(savedScene(directory / "good.ck"));
    const fs::path path = directory / "bad.ck";
    // sim.spheres: geometry (u64 n, 32n bytes), motion (u64 n, 48n bytes), then the bodies.
    test::RawCheckpoint edited = good;
    std::string& spheres = test::payloadOf(edited, "sim.spheres");
    const std::size_t n = test::littleEndianAt(spheres, 0, 8);
    test::putLittleEndian(spheres, 8 + 32 * n + 8 + 48 * n + 8, 12345, 4);
    std::string message = refusal(path, test::assembleCheckpoint(edited));
    EXPECT_TRUE(contains(message, "section 'sim.spheres' is corrupted")) << message;
    // sim.meshes: u64 mesh count, then vertices (u64 n, 24n bytes), then the triangles.
    edited = good;
    std::string& meshes = test::payloadOf(edited, "sim.meshes");
    const std::size_t vertices = test::littleEndianAt(meshes, 8, 8);
    test::putLittleEndian(meshes, 8 + 8 + 24 * vertices + 8, vertices, 4);
    message = refusal(path, test::assembleCheckpoint(edited));
    EXPECT_TRUE(contains(message, "section 'sim.meshes' is corrupted")) << message;
}

} // namespace simulation_checkpoint_test
} // namespace abrade
