#include "abrade/config/TriaxialExperimentLoader.hpp"

#include "abrade/config/ExperimentFile.hpp"
#include "abrade/config/MaterialSection.hpp"
#include "abrade/config/SettingRanges.hpp"
#include "abrade/config/TomlReader.hpp"
#include "abrade/core/Error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <limits>

namespace abrade {

namespace {

/// Admissible fractions with both ends excluded, (0, 1).
const Interval kOpenFraction{0, 1, false, false};
/// The name of the built-in grading, the default of particles.grading.
constexpr std::string_view kEn13450Name = "EN 13450 31.5/50 A";

/// [run].
RunConfig parseRun(const TomlReader& root) {
    RunConfig run;
    const std::optional<TomlReader> section =
        root.optionalTable("run", {"safety_factor", "damping", "threads", "skin", "seed"});
    if (!section) return run;
    run.safetyFactor =
        section->optionalReal("safety_factor", kSafetyRange).value_or(run.safetyFactor);
    run.damping = section->optionalReal("damping", kDampingRange).value_or(run.damping);
    if (const auto threads = section->optionalInteger("threads", 1, 1024))
        run.threads = int(*threads);
    run.skin = section->optionalReal("skin", Interval::positive());
    run.seed = std::uint64_t(section->optionalInteger("seed", 0).value_or(std::int64_t(run.seed)));
    return run;
}

/// particles.grading: the built-in name, or a table of sieves (apertures in mm) and bands.
GradingTable parseGrading(const TomlReader& particles) {
    const toml::node* node = particles.find("grading");
    if (node == nullptr) return en13450Ballast31_5to50A();
    if (const auto* name = node->as_string()) {
        if (name->get() != kEn13450Name) {
            particles.fail("grading", fmt::format("expected \"{}\" or a table {{ name, sieves, "
                                                  "bands }}, found \"{}\"",
                                                  kEn13450Name, name->get()));
        }
        return en13450Ballast31_5to50A();
    }
    const TomlReader table = particles.table("grading", {"name", "sieves", "bands"});
    GradingTable grading;
    grading.name = table.string("name");
    const toml::array& sieves = table.array("sieves");
    for (std::size_t i = 0; i < sieves.size(); ++i) {
        const std::string path = fmt::format("{}[{}]", table.keyPath("sieves"), i);
        const toml::array& row = table.arrayAt(sieves[i], path, 3);
        const Real aperture = table.realAt(row[0], path + "[0]", Interval::positive());
        const Real low = table.realAt(row[1], path + "[1]", {0, 100, true, true});
        const Real high = table.realAt(row[2], path + "[2]", {0, 100, true, true});
        grading.sieves.push_back(SieveLimit{aperture * 1e-3, low, high});
    }
    if (table.has("bands")) {
        const toml::array& bands = table.array("bands");
        for (std::size_t i = 0; i < bands.size(); ++i) {
            const std::string path = fmt::format("{}[{}]", table.keyPath("bands"), i);
            const toml::array& row = table.arrayAt(bands[i], path, 3);
            grading.bands.push_back(
                BandRequirement{table.realAt(row[0], path + "[0]", Interval::positive()) * 1e-3,
                                table.realAt(row[1], path + "[1]", Interval::positive()) * 1e-3,
                                table.realAt(row[2], path + "[2]", {0, 100, true, true})});
        }
    }
    try {
        validateGradingTable(grading);
    } catch (const InputError& error) {
        table.fail("sieves", fmt::format("expected a valid grading table: {}", error.what()));
    }
    return grading;
}

/// [particles].
GradedParticlesConfig parseParticles(const TomlReader& root,
                                     const std::vector<MaterialConfig>& materials,
                                     const std::filesystem::path& folder) {
    const TomlReader section =
        root.table("particles", {"template", "material", "grading", "count", "mass"});
    GradedParticlesConfig particles;
    const std::filesystem::path file = section.string("template");
    particles.templateFile = file.is_absolute() ? file : folder / file;
    particles.material = materialByName(section, "material", materials);
    if (!materials[particles.material].elastic) {
        section.fail("material", fmt::format("expected a deformable material, found the rigid "
                                             "material '{}'",
                                             materials[particles.material].name));
    }
    particles.grading = parseGrading(section);
    if (section.has("count") == section.has("mass")) {
        section.fail(section.has("count") ? "mass" : "count",
                     "expected exactly one of 'count' (number of clumps) and 'mass' (kg)");
    }
    if (section.has("count"))
        particles.count =
            std::int32_t(section.integer("count", 1, std::numeric_limits<std::int32_t>::max()));
    else
        particles.mass = section.real("mass", Interval::positive());
    return particles;
}

/// [sample] (all keys optional: the defaults are the paper's cell).
SampleConfig parseSample(const TomlReader& root) {
    SampleConfig sample;
    const TomlReader section =
        root.table("sample", {"diameter", "height", "gravity", "deposition_friction",
                              "platen_speed", "seating_stress", "rest_ratio", "max_settle_time",
                              "deposition_trials", "rest_speed"});
    auto read = [&](std::string_view key, Real& value, const Interval& range) {
        value = section.optionalReal(key, range).value_or(value);
    };
    read("diameter", sample.diameter, Interval::positive());
    read("height", sample.height, Interval::positive());
    read("gravity", sample.gravity, Interval::positive());
    sample.depositionFriction =
        section.optionalReal("deposition_friction", Interval::nonNegative());
    read("platen_speed", sample.platenSpeed, Interval::positive());
    read("seating_stress", sample.seatingStress, Interval::positive());
    read("rest_ratio", sample.restRatio, kOpenFraction);
    read("max_settle_time", sample.maxSettleTime, Interval::positive());
    sample.restSpeed = section.optionalReal("rest_speed", Interval::positive());
    if (const auto trials = section.optionalInteger("deposition_trials", 1, 100000))
        sample.depositionTrials = int(*trials);
    return sample;
}

/// The default membrane material: the particles' elastic properties without friction. The
/// membrane has no in-plane stiffness and its vertices move only along their normals
/// (physics.md §7), so it could not carry a shear traction without deforming; with friction
/// its tangential reaction would come from the vertices' kinematic constraint, a rigid sleeve
/// that no latex membrane is (docs/triaxial-cell.md).
MaterialId addFrictionlessMembrane(std::vector<MaterialConfig>& materials,
                                   MaterialId particleMaterial) {
    MaterialConfig membrane = materials[particleMaterial];
    membrane.name = fmt::format("{} (frictionless membrane)", membrane.name);
    membrane.friction = 0;
    materials.push_back(membrane);
    return MaterialId(materials.size() - 1);
}

/// [cell] (optional; the platens default to the particle material, the membrane to a
/// frictionless copy of it, appended to `materials`).
CellConfig parseCell(const TomlReader& root, std::vector<MaterialConfig>& materials,
                     MaterialId particleMaterial) {
    CellConfig cell;
    cell.platenMaterial = particleMaterial;
    const std::optional<TomlReader> section =
        root.optionalTable("cell", {"membrane_around", "membrane_rows", "platen_material",
                                    "membrane_material", "servo_relaxation", "membrane_wrap_speed",
                                    "membrane_contact_speed", "platen_max_speed", "skin"});
    if (!section || !section->has("membrane_material"))
        cell.membraneMaterial = addFrictionlessMembrane(materials, particleMaterial);
    if (!section) return cell;
    cell.membraneAround = int(section->optionalInteger("membrane_around", 8, 4096).value_or(48));
    cell.membraneRows = int(section->optionalInteger("membrane_rows", 1, 4096).value_or(45));
    if (section->has("platen_material"))
        cell.platenMaterial = materialByName(*section, "platen_material", materials);
    if (section->has("membrane_material"))
        cell.membraneMaterial = materialByName(*section, "membrane_material", materials);
    cell.servoRelaxation =
        section->optionalReal("servo_relaxation", kOpenFraction).value_or(cell.servoRelaxation);
    cell.membraneWrapSpeed = section->optionalReal("membrane_wrap_speed", Interval::positive())
                                 .value_or(cell.membraneWrapSpeed);
    cell.membraneContactSpeed =
        section->optionalReal("membrane_contact_speed", Interval::positive())
            .value_or(cell.membraneContactSpeed);
    cell.platenMaxSpeed = section->optionalReal("platen_max_speed", Interval::positive())
                              .value_or(cell.platenMaxSpeed);
    cell.skin = section->optionalReal("skin", Interval::positive());
    return cell;
}

/// Fails at `key` of `entry` if `name` is already in `names`.
void requireUniqueName(const TomlReader& entry, const std::vector<std::string>& names,
                       const std::string& name, std::string_view what) {
    for (const std::string& other : names) {
        if (other == name)
            entry.fail("name", fmt::format("expected a name no other {} has, found '{}' again",
                                           what, name));
    }
}

/// [[stage]] (optional: without stages the experiment only makes the sample).
std::vector<IsotropicStageConfig> parseStages(const TomlReader& root) {
    std::vector<IsotropicStageConfig> stages;
    if (!root.has("stage")) return stages;
    std::vector<std::string> names;
    for (const TomlReader& entry : root.tables(
             "stage", {"name", "type", "pressure", "stress_tolerance", "rest_ratio", "max_time"})) {
        IsotropicStageConfig stage;
        stage.name = entry.string("name");
        requireUniqueName(entry, names, stage.name, "[[stage]]");
        names.push_back(stage.name);
        if (const std::string type = entry.string("type"); type != "isotropic")
            entry.fail("type", fmt::format("expected \"isotropic\", found \"{}\"", type));
        stage.pressure = entry.real("pressure", Interval::positive());
        stage.stressTolerance = entry.optionalReal("stress_tolerance", {0, 0.5, false, false})
                                    .value_or(stage.stressTolerance);
        stage.restRatio = entry.optionalReal("rest_ratio", kOpenFraction).value_or(stage.restRatio);
        stage.maxTime =
            entry.optionalReal("max_time", Interval::positive()).value_or(stage.maxTime);
        stages.push_back(std::move(stage));
    }
    return stages;
}

/// The array `key` of `table`: wear coefficients (m²/N), each >= 0 and given once.
std::vector<Real> distinctCoefficients(const TomlReader& table, std::string_view key) {
    std::vector<Real> coefficients;
    const toml::array& values = table.array(key);
    for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string path = fmt::format("{}[{}]", table.keyPath(key), i);
        const Real k = table.realAt(*values.get(i), path, Interval::nonNegative());
        if (std::find(coefficients.begin(), coefficients.end(), k) != coefficients.end())
            table.failAt(*values.get(i), path, "expected a coefficient not given before");
        coefficients.push_back(k);
    }
    return coefficients;
}

/// [[test]] (optional), in the series of `wear`.
std::vector<ShearTestConfig> parseTests(const TomlReader& root,
                                        const std::vector<IsotropicStageConfig>& stages,
                                        const WearConfig& wear) {
    std::vector<ShearTestConfig> tests;
    if (!root.has("test")) return tests;
    std::vector<std::string> names;
    for (const TomlReader& entry :
         root.tables("test", {"name", "from", "stress_controlled_ratio", "deviator_rate",
                              "axial_strain_rate", "final_axial_strain", "output_interval",
                              "wear_coefficients", "on_request"})) {
        ShearTestConfig test;
        test.name = entry.string("name");
        requireUniqueName(entry, names, test.name, "[[test]]");
        names.push_back(test.name);
        const std::string from = entry.string("from");
        std::size_t index = 0;
        while (index < stages.size() && stages[index].name != from)
            ++index;
        if (index == stages.size())
            entry.fail("from", fmt::format("expected the name of a [[stage]], found '{}'", from));
        test.fromStage = index;
        test.stressControlledRatio =
            entry.optionalReal("stress_controlled_ratio", Interval::nonNegative()).value_or(0);
        if (test.stressControlledRatio > 0)
            test.deviatorRate = entry.real("deviator_rate", Interval::positive());
        test.axialStrainRate = entry.optionalReal("axial_strain_rate", Interval::positive())
                                   .value_or(test.axialStrainRate);
        test.finalAxialStrain =
            entry.optionalReal("final_axial_strain", kOpenFraction).value_or(test.finalAxialStrain);
        test.outputInterval =
            entry.optionalReal("output_interval", kOpenFraction).value_or(test.outputInterval);
        if (entry.has("wear_coefficients")) {
            test.wearCoefficients = distinctCoefficients(entry, "wear_coefficients");
            for (Real k : test.wearCoefficients)
                if (std::find(wear.coefficients.begin(), wear.coefficients.end(), k) ==
                    wear.coefficients.end())
                    entry.fail("wear_coefficients",
                               fmt::format("expected coefficients of [wear] ({}), found {:g}",
                                           fmt::join(wear.coefficients, ", "), k));
        }
        test.onRequest = entry.optionalBoolean("on_request").value_or(false);
        tests.push_back(std::move(test));
    }
    return tests;
}

/// [output].
TriaxialOutputConfig parseTriaxialOutput(const TomlReader& root) {
    const TomlReader section =
        root.table("output", {"directory", "vtk", "vtk_interval", "checkpoint_interval"});
    TriaxialOutputConfig output;
    output.directory = section.string("directory");
    output.vtk = section.optionalBoolean("vtk").value_or(true);
    output.vtkInterval = section.optionalReal("vtk_interval", Interval::positive());
    output.checkpointInterval =
        section.optionalInteger("checkpoint_interval", 1).value_or(output.checkpointInterval);
    return output;
}

/// [wear] (optional: no wear).
WearConfig parseWear(const TomlReader& root) {
    WearConfig wear;
    const auto section = root.optionalTable(
        "wear", {"coefficients", "batch_fraction", "interval", "realise_interval", "abrade_walls",
                 "volume_tolerance"});
    if (!section) return wear;
    if (section->has("coefficients"))
        wear.coefficients = distinctCoefficients(*section, "coefficients");
    wear.batchFraction =
        section->optionalReal("batch_fraction", Interval{0, 1, false, true})
            .value_or(wear.batchFraction);
    wear.interval =
        int(section->optionalInteger("interval", 1, 1'000'000).value_or(wear.interval));
    wear.realiseInterval =
        section->optionalInteger("realise_interval", 0).value_or(wear.realiseInterval);
    if (wear.realiseInterval % wear.interval != 0)
        section->fail("realise_interval", "expected a multiple of wear.interval");
    wear.abradeWalls = section->optionalBoolean("abrade_walls").value_or(false);
    wear.volumeTolerance =
        section->optionalReal("volume_tolerance", Interval{0, 0.1, false, true}).value_or(0.01);
    return wear;
}

} // namespace

TriaxialExperimentConfig loadTriaxialExperiment(const std::filesystem::path& path) {
    return parseTriaxialExperiment(readExperimentFile(path), path.string(), path.parent_path());
}

TriaxialExperimentConfig parseTriaxialExperiment(std::string_view text,
                                                 const std::string& sourceName,
                                                 const std::filesystem::path& folder) {
    const toml::table document = parseToml(text, sourceName);
    const TomlReader root(
        document, "", sourceName,
        {"run", "material", "particles", "sample", "cell", "stage", "test", "wear", "output"});
    TriaxialExperimentConfig config;
    config.run = parseRun(root);
    config.materials = parseMaterials(root);
    config.particles = parseParticles(root, config.materials, folder);
    config.sample = parseSample(root);
    config.cell = parseCell(root, config.materials, config.particles.material);
    config.stages = parseStages(root);
    config.wear = parseWear(root);
    config.tests = parseTests(root, config.stages, config.wear);
    config.output = parseTriaxialOutput(root);
    return config;
}

} // namespace abrade
