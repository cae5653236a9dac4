#include "abrade/lab/StateSettings.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/CheckpointFormat.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace abrade {

namespace {

/// The lines of a settings record, added key by key. Numbers are written in their shortest
/// exact form ({} of fmt), so equal settings give equal text whatever the file spelled.
class SettingsRecord {
public:
    template <class Value> void add(const std::string& key, const Value& value) {
        m_text += fmt::format("{} = {}\n", key, value);
    }
    template <class Value> void add(const std::string& key, const std::optional<Value>& value) {
        if (value)
            add(key, *value);
        else
            add(key, "default");
    }
    const std::string& text() const { return m_text; }

private:
    std::string m_text;
};

std::string fileBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot read the clump template", path.string()));
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void addSample(SettingsRecord& r, const TriaxialExperimentConfig& c, PhaseEnd end) {
    r.add("run.damping", c.run.damping);
    r.add("run.seed", c.run.seed);
    for (std::size_t m = 0; m < c.materials.size(); ++m) {
        const MaterialConfig& material = c.materials[m];
        const std::string key = fmt::format("material[{}].", m);
        r.add(key + "name", material.name);
        r.add(key + "friction", material.friction);
        if (material.elastic) {
            r.add(key + "shear_modulus", material.elastic->shearModulus);
            r.add(key + "poisson_ratio", material.elastic->poissonRatio);
            r.add(key + "density", material.elastic->density);
        }
    }
    const GradedParticlesConfig& p = c.particles;
    // The checkpoints' own CRC-32: it tells a changed template, not a forged one.
    r.add("particles.template (CRC-32 of its bytes)",
          fmt::format("{:08x}", checkpointChecksum(fileBytes(p.templateFile))));
    r.add("particles.material", p.material);
    r.add("particles.grading", p.grading.name);
    for (const SieveLimit& sieve : p.grading.sieves)
        r.add(fmt::format("particles.grading.sieve {} m", sieve.aperture),
              fmt::format("{} to {} %", sieve.minPassing, sieve.maxPassing));
    for (const BandRequirement& band : p.grading.bands)
        r.add(fmt::format("particles.grading.band {} to {} m", band.lowerAperture,
                          band.upperAperture),
              fmt::format("at least {} %", band.minPercent));
    r.add("particles.count", p.count);
    r.add("particles.mass", p.mass);
    const SampleConfig& s = c.sample;
    r.add("sample.diameter", s.diameter);
    r.add("sample.height", s.height);
    r.add("sample.deposition_trials", s.depositionTrials);
    r.add("sample.gravity", s.gravity);
    r.add("sample.deposition_friction", s.depositionFriction);
    r.add("sample.platen_speed", s.platenSpeed);
    r.add("sample.seating_stress", s.seatingStress);
    if (end == PhaseEnd::Open) return;
    r.add("sample.rest_ratio", s.restRatio);
    r.add("sample.rest_speed", s.restSpeed);
    r.add("sample.max_settle_time", s.maxSettleTime);
}

void addStages(SettingsRecord& r, const TriaxialExperimentConfig& c, Real wearCoefficient,
               std::size_t last, PhaseEnd end) {
    const CellConfig& cell = c.cell;
    r.add("cell.membrane_around", cell.membraneAround);
    r.add("cell.membrane_rows", cell.membraneRows);
    r.add("cell.platen_material", cell.platenMaterial);
    r.add("cell.membrane_material", cell.membraneMaterial);
    r.add("cell.servo_relaxation", cell.servoRelaxation);
    r.add("cell.membrane_wrap_speed", cell.membraneWrapSpeed);
    r.add("cell.membrane_contact_speed", cell.membraneContactSpeed);
    r.add("cell.platen_max_speed", cell.platenMaxSpeed);
    const WearConfig& w = c.wear;
    r.add("wear.coefficient (this series)", wearCoefficient);
    r.add("wear.batch_fraction", w.batchFraction);
    r.add("wear.interval", w.interval);
    r.add("wear.realise_interval", w.realiseInterval);
    r.add("wear.abrade_walls", w.abradeWalls);
    r.add("wear.volume_tolerance", w.volumeTolerance);
    for (std::size_t i = 0; i <= last; ++i) {
        const IsotropicStageConfig& stage = c.stages.at(i);
        const std::string key = fmt::format("stage[{}].", i);
        r.add(key + "name", stage.name);
        r.add(key + "pressure", stage.pressure);
        if (i == last && end == PhaseEnd::Open) break;
        r.add(key + "stress_tolerance", stage.stressTolerance);
        r.add(key + "rest_ratio", stage.restRatio);
        r.add(key + "max_time", stage.maxTime);
    }
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

std::string keyOf(const std::string& line) {
    return line.substr(0, line.find(" = "));
}

std::string valueOf(const std::string& line) {
    const std::size_t at = line.find(" = ");
    return at == std::string::npos ? line : line.substr(at + 3);
}

} // namespace

std::string sampleSettings(const TriaxialExperimentConfig& config, PhaseEnd end) {
    SettingsRecord record;
    addSample(record, config, end);
    return record.text();
}

std::string stageSettings(const TriaxialExperimentConfig& config, Real wearCoefficient,
                          std::size_t stage, PhaseEnd end) {
    SettingsRecord record;
    addSample(record, config, PhaseEnd::Reached);
    addStages(record, config, wearCoefficient, stage, end);
    return record.text();
}

std::string testSettings(const TriaxialExperimentConfig& config, Real wearCoefficient,
                         std::size_t test) {
    const ShearTestConfig& t = config.tests.at(test);
    SettingsRecord record;
    addSample(record, config, PhaseEnd::Reached);
    addStages(record, config, wearCoefficient, t.fromStage, PhaseEnd::Reached);
    record.add("test.name", t.name);
    record.add("test.from", config.stages.at(t.fromStage).name);
    record.add("test.stress_controlled_ratio", t.stressControlledRatio);
    record.add("test.deviator_rate", t.deviatorRate);
    record.add("test.axial_strain_rate", t.axialStrainRate);
    record.add("test.output_interval", t.outputInterval);
    return record.text();
}

void checkStateSettings(const std::filesystem::path& checkpoint,
                        const std::optional<std::string>& recorded, const std::string& expected) {
    if (!recorded || *recorded == expected) return;
    const std::vector<std::string> made = lines(*recorded), now = lines(expected);
    std::size_t i = 0;
    while (i < made.size() && i < now.size() && made[i] == now[i])
        ++i;
    const std::string what =
        i < made.size() && i < now.size() && keyOf(made[i]) == keyOf(now[i])
            ? fmt::format("{} was {} there and is {} in the experiment file now", keyOf(now[i]),
                          valueOf(made[i]), valueOf(now[i]))
        : i < now.size() ? fmt::format("'{}' in the experiment file has no match there", now[i])
                         : fmt::format("'{}' there has no match in the experiment file", made[i]);
    throw InputError(fmt::format(
        "{}: made with other settings than the experiment's ({}); --resume would go on from a "
        "state the file does not describe. Remove it, and what was made from it, to make it "
        "again, or run into a new output folder",
        checkpoint.string(), what));
}

} // namespace abrade
