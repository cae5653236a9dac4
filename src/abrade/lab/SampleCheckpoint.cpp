#include "abrade/lab/SampleCheckpoint.hpp"

#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"

#include <fmt/format.h>

#include <cmath>

namespace abrade {

namespace {

constexpr std::string_view kCellSection = "lab.cell";
constexpr std::string_view kTestSection = "lab.shear-test";
constexpr std::string_view kStageSection = "lab.isotropic-stage";
constexpr std::string_view kSettingsSection = "lab.settings";

/// The fields of a ShearTestState, in file order, for the writer or the reader.
template <class Archive, class State> void testFields(Archive& a, State& t) {
    a(t.part);
    a(t.initialHeight);
    a(t.initialVolume);
    a(t.startTime);
    a(t.meanDiameter);
    a(t.lostAtStart);
    a(t.stressStart);
    a(t.nextOutput);
    a(t.nextFrame);
    a(t.lastStrain);
    a(t.lastTime);
    a(t.frames);
    a(t.rows);
}

/// The fields of an IsotropicStageState, in file order, for the writer or the reader.
template <class Archive, class State> void stageFields(Archive& a, State& s) {
    a(s.stage);
    a(s.startTime);
    a(s.firstStep);
}

} // namespace

CheckpointWriter sampleCheckpoint(const Simulation& sim, const TriaxialCell& cell,
                                  const ClumpWear* wear, const ShearTestState* test,
                                  const IsotropicStageState* stage, std::string_view settings) {
    CheckpointWriter writer;
    sim.save(writer);
    CheckpointSectionWriter& s = writer.section(kCellSection);
    s.write(cell.bottom);
    s.write(cell.top);
    s.write(cell.membrane);
    s.write(cell.around);
    s.write(cell.rows);
    s.write(cell.radius);
    if (wear) wear->save(writer);
    if (test) {
        CheckpointSectionWriter& t = writer.section(kTestSection);
        auto write = [&](const auto& value) { t.write(value); };
        testFields(write, *test);
    }
    if (stage) {
        CheckpointSectionWriter& t = writer.section(kStageSection);
        auto write = [&](const auto& value) { t.write(value); };
        stageFields(write, *stage);
    }
    if (!settings.empty()) writer.section(kSettingsSection).write(settings);
    return writer;
}

void saveSampleCheckpoint(const std::filesystem::path& path, const Simulation& sim,
                          const TriaxialCell& cell, const ClumpWear* wear,
                          const ShearTestState* test, const IsotropicStageState* stage,
                          std::string_view settings) {
    sampleCheckpoint(sim, cell, wear, test, stage, settings).write(path);
}

PreparedSample readSampleCheckpoint(const CheckpointReader& reader, int threads) {
    PreparedSample sample;
    sample.sim = std::make_unique<Simulation>(Simulation::restore(reader, threads));
    CheckpointSectionReader s = reader.section(kCellSection);
    TriaxialCell& cell = sample.cell;
    s.read(cell.bottom);
    s.read(cell.top);
    s.read(cell.membrane);
    s.read(cell.around);
    s.read(cell.rows);
    s.read(cell.radius);
    s.finish();
    const Simulation& sim = *sample.sim;
    const auto planes = PlaneId(sim.planes().size());
    const bool fits = cell.bottom >= 0 && cell.bottom < planes && cell.top >= 0 &&
                      cell.top < planes && cell.membrane >= 0 &&
                      std::size_t(cell.membrane) < sim.meshes().size() && cell.around > 2 &&
                      cell.rows > 0 && cell.radius > 0 &&
                      std::size_t(cell.around) * std::size_t(cell.rows + 1) ==
                          sim.meshVertices(cell.membrane).size();
    if (!fits)
        s.fail("the cell (platen ids, membrane ring layout, radius) does not fit the saved "
               "simulation");
    return sample;
}

PreparedSample loadSampleCheckpoint(const std::filesystem::path& path, int threads) {
    return readSampleCheckpoint(CheckpointReader(path), threads);
}

WornSample loadWornSample(const std::filesystem::path& path, int threads,
                          const WearSettings& settings) {
    const CheckpointReader reader(path);
    WornSample worn{readSampleCheckpoint(reader, threads), nullptr, {}, {}, {}};
    Simulation& sim = *worn.sample.sim;
    worn.wear = reader.hasSection("lab.wear")
                    ? std::make_unique<ClumpWear>(ClumpWear::restore(reader, sim, settings))
                    : std::make_unique<ClumpWear>(sim, settings);
    if (reader.hasSection(kTestSection)) {
        CheckpointSectionReader t = reader.section(kTestSection);
        auto read = [&](auto& value) { t.read(value); };
        testFields(read, worn.test);
        t.finish();
        const std::size_t columns = shearColumns().size();
        if (!(worn.test.part >= 1 && worn.test.part <= 3 && worn.test.initialHeight > 0 &&
              worn.test.initialVolume > 0 && worn.test.rows.size() % columns == 0 &&
              !worn.test.rows.empty()))
            t.fail("the shear test state is inconsistent");
    }
    if (reader.hasSection(kStageSection)) {
        CheckpointSectionReader t = reader.section(kStageSection);
        IsotropicStageState& stage = worn.stage.emplace();
        auto read = [&](auto& value) { t.read(value); };
        stageFields(read, stage);
        t.finish();
        if (!(!stage.stage.empty() && stage.firstStep >= 0 && stage.firstStep <= sim.stepCount() &&
              std::isfinite(stage.startTime) && stage.startTime <= sim.time()))
            t.fail("the isotropic stage state is inconsistent");
    }
    worn.settings = recordedSettings(reader);
    return worn;
}

std::optional<std::string> recordedSettings(const CheckpointReader& reader) {
    if (!reader.hasSection(kSettingsSection)) return std::nullopt;
    CheckpointSectionReader section = reader.section(kSettingsSection);
    std::string settings = section.read<std::string>();
    section.finish();
    return settings;
}

std::optional<std::string> recordedSettings(const std::filesystem::path& path) {
    return recordedSettings(CheckpointReader(path));
}

} // namespace abrade
