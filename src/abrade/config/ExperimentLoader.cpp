#include "abrade/config/ExperimentLoader.hpp"

#include "abrade/config/TomlCharacters.hpp"
#include "abrade/config/TomlReader.hpp"
#include "abrade/core/Error.hpp"
#include "abrade/law/RayleighTimeStep.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <limits>

namespace abrade {

namespace {

/// Default Verlet skin as a fraction of the smallest particle sphere radius (docs/).
constexpr Real kDefaultSkinFraction = 0.1;
/// Seed used when [simulation] gives none.
constexpr std::uint64_t kDefaultSeed = 1;

/// Admissible Poisson ratios of an isotropic elastic solid, (-1, 0.5).
const Interval kPoissonRange{-1, 0.5, false, false};
/// Admissible local damping coefficients, [0, 1): alpha = 1 would cancel all unbalanced force.
const Interval kDampingRange{0, 1, true, false};
/// Admissible safety factors on the critical step, (0, 1].
const Interval kSafetyRange{0, 1, false, true};

/// "'granite', 'steel'": the names a material key may take.
std::string materialNames(const std::vector<MaterialConfig>& materials) {
    std::string names;
    for (const MaterialConfig& material : materials) {
        names += fmt::format("{}'{}'", names.empty() ? "" : ", ", material.name);
    }
    return names;
}

/// The MaterialId named by the string `key` of `section`.
MaterialId materialByName(const TomlReader& section, std::string_view key,
                          const std::vector<MaterialConfig>& materials) {
    const std::string name = section.string(key);
    for (std::size_t i = 0; i < materials.size(); ++i) {
        if (materials[i].name == name) {
            return static_cast<MaterialId>(i);
        }
    }
    section.fail(key, fmt::format("expected the name of a [[material]] (one of: {}), found '{}'",
                                  materialNames(materials), name));
}

/// [[material]], one or more.
std::vector<MaterialConfig> parseMaterials(const TomlReader& root) {
    std::vector<MaterialConfig> materials;
    std::vector<TomlReader> entries = root.tables(
        "material", {"name", "rigid", "friction", "shear_modulus", "poisson_ratio", "density"});
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const TomlReader& entry = entries[i];
        MaterialConfig material;
        material.name = entry.string("name");
        for (std::size_t j = 0; j < i; ++j) {
            if (materials[j].name == material.name) {
                entry.fail("name", fmt::format("expected a name no other [[material]] has, found "
                                               "'{}', already the name of material[{}] (line {})",
                                               material.name, j, entries[j].line("name")));
            }
        }
        material.friction = entry.real("friction", Interval::nonNegative());
        if (entry.optionalBoolean("rigid").value_or(false)) {
            // A rigid material only bounds walls, whose contacts take their stiffness from the
            // sphere (physics.md §1): elastic keys would be ignored, so they are refused.
            for (const std::string_view key : {"shear_modulus", "poisson_ratio", "density"}) {
                if (entry.has(key)) {
                    entry.fail(key, "expected no elastic property on a rigid material (rigid = "
                                    "true takes only 'friction'), found one");
                }
            }
        } else {
            ElasticProperties elastic;
            elastic.shearModulus = entry.real("shear_modulus", Interval::positive());
            elastic.poissonRatio = entry.real("poisson_ratio", kPoissonRange);
            elastic.density = entry.real("density", Interval::positive());
            material.elastic = elastic;
        }
        materials.push_back(std::move(material));
    }
    return materials;
}

/// [box].
BoxConfig parseBox(const TomlReader& root, const std::vector<MaterialConfig>& materials) {
    const TomlReader section = root.table("box", {"size", "material"});
    BoxConfig box;
    box.size = section.vec3("size", Interval::positive());
    box.material = materialByName(section, "material", materials);
    return box;
}

/// The clump template of [particles]: either `shape = { radius = r }` or `spheres = [[x, y, z,
/// r], ...]`.
std::vector<Sphere> parseClumpTemplate(const TomlReader& section) {
    const bool hasShape = section.has("shape");
    const bool hasSpheres = section.has("spheres");
    if (hasShape && hasSpheres) {
        section.fail("shape", "expected either 'shape' or 'spheres', found both");
    }
    if (hasShape) {
        const TomlReader shape = section.table("shape", {"radius"});
        return {Sphere{Vec3::Zero(), shape.real("radius", Interval::positive())}};
    }
    if (!hasSpheres) {
        section.fail("spheres", "missing (expected 'spheres' = [[x, y, z, r], ...] or 'shape' = "
                                "{ radius = r })");
    }
    const toml::array& list = section.array("spheres");
    std::vector<Sphere> spheres;
    spheres.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = fmt::format("{}[{}]", section.keyPath("spheres"), i);
        const toml::array& sphere = section.arrayAt(list[i], path, 4);
        Sphere member;
        for (int axis = 0; axis < 3; ++axis) {
            member.centre[axis] = section.realAt(sphere[axis], fmt::format("{}[{}]", path, axis));
        }
        member.radius = section.realAt(sphere[3], fmt::format("{}[3]", path), Interval::positive());
        spheres.push_back(member);
    }
    return spheres;
}

/// [particles].
ParticlesConfig parseParticles(const TomlReader& root,
                               const std::vector<MaterialConfig>& materials) {
    const TomlReader section =
        root.table("particles", {"count", "material", "scale", "shape", "spheres"});
    ParticlesConfig particles;
    particles.count = static_cast<std::int32_t>(
        section.integer("count", 1, std::numeric_limits<std::int32_t>::max()));
    particles.material = materialByName(section, "material", materials);
    if (!materials[particles.material].elastic) {
        section.fail("material",
                     fmt::format("expected a deformable material (with shear_modulus, "
                                 "poisson_ratio and density), found the rigid material '{}'",
                                 materials[particles.material].name));
    }
    const std::vector<Real> scale = section.reals("scale", 2, Interval::positive());
    if (scale[0] > scale[1]) {
        section.fail("scale", fmt::format("expected [min, max] with min <= max, found [{}, {}]",
                                          scale[0], scale[1]));
    }
    particles.scaleMin = scale[0];
    particles.scaleMax = scale[1];
    particles.spheres = parseClumpTemplate(section);
    return particles;
}

/// [simulation]. Needs the particles and materials for the default skin and for the bound on
/// a fixed time step.
SimulationConfig parseSimulation(const TomlReader& root, const ParticlesConfig& particles,
                                 const std::vector<MaterialConfig>& materials) {
    const TomlReader section =
        root.table("simulation", {"duration", "time_step", "safety_factor", "gravity", "damping",
                                  "threads", "skin", "seed"});
    SimulationConfig simulation;
    simulation.duration = section.real("duration", Interval::positive());

    constexpr std::string_view kTimeStepExpected = "\"auto\" or a number > 0";
    const toml::node* step = section.find("time_step");
    if (step == nullptr) {
        section.fail("time_step", fmt::format("missing (expected {})", kTimeStepExpected));
    }
    if (const auto* text = step->as_string(); text != nullptr) {
        if (text->get() != "auto") {
            section.fail("time_step", fmt::format("expected {}, found {}", kTimeStepExpected,
                                                  describeNode(*step)));
        }
        simulation.safetyFactor = section.real("safety_factor", kSafetyRange);
    } else {
        if (!step->is_number()) {
            section.fail("time_step", fmt::format("expected {}, found {}", kTimeStepExpected,
                                                  describeNode(*step)));
        }
        simulation.fixedTimeStep =
            section.realAt(*step, section.keyPath("time_step"), Interval::positive());
        if (section.has("safety_factor")) {
            section.fail("safety_factor", "expected no safety_factor with a fixed time_step (it "
                                          "only scales time_step = \"auto\"), found one");
        }
    }

    simulation.gravity = section.vec3("gravity");
    simulation.damping = section.real("damping", kDampingRange);
    if (const auto threads =
            section.optionalInteger("threads", 1, std::numeric_limits<int>::max())) {
        simulation.threads = static_cast<int>(*threads);
    }
    simulation.seed = static_cast<std::uint64_t>(
        section.optionalInteger("seed", 0).value_or(static_cast<std::int64_t>(kDefaultSeed)));

    const Real smallestRadius = smallestSphereRadius(particles);
    simulation.skin = section.optionalReal("skin", Interval::positive())
                          .value_or(kDefaultSkinFraction * smallestRadius);

    if (simulation.fixedTimeStep) {
        const MaterialConfig& material = materials[particles.material];
        const ElasticProperties& elastic = *material.elastic;
        const Real critical = rayleighTimeStep(smallestRadius, elastic.shearModulus,
                                               elastic.poissonRatio, elastic.density);
        if (*simulation.fixedTimeStep > critical) {
            section.fail("time_step",
                         fmt::format("expected at most {:.3g} s, the Rayleigh critical step of "
                                     "the smallest particle sphere (radius {:.3g} m = smallest "
                                     "member radius x smallest scale, material '{}'), found "
                                     "{:.3g} s",
                                     critical, smallestRadius, material.name,
                                     *simulation.fixedTimeStep));
        }
    }
    return simulation;
}

/// [output].
OutputConfig parseOutput(const TomlReader& root) {
    const TomlReader section = root.table("output", {"directory", "csv_interval", "vtk_interval"});
    OutputConfig output;
    output.directory = section.string("directory");
    output.csvInterval = section.real("csv_interval", Interval::positive());
    const Real vtkInterval = section.real("vtk_interval", Interval::nonNegative());
    if (vtkInterval > 0) {
        output.vtkInterval = vtkInterval;
    }
    return output;
}

} // namespace

ExperimentConfig loadExperiment(const std::filesystem::path& path) {
    const std::string sourceName = path.string();
    std::error_code error;
    if (!std::filesystem::exists(path, error)) {
        throw InputError(fmt::format("{}: cannot read the experiment file: no such file "
                                     "(expected an existing TOML file)",
                                     sourceName));
    }
    if (std::filesystem::is_directory(path, error)) {
        throw InputError(fmt::format("{}: cannot read the experiment file: it is a directory "
                                     "(expected a TOML file)",
                                     sourceName));
    }
    std::ifstream file(path, std::ios::binary);
    if (!file.is_open()) {
        throw InputError(fmt::format("{}: cannot open the experiment file (expected a readable "
                                     "TOML file; check its permissions)",
                                     sourceName));
    }
    const std::string contents{std::istreambuf_iterator<char>(file),
                               std::istreambuf_iterator<char>()};
    if (file.bad()) {
        throw InputError(
            fmt::format("{}: cannot read the experiment file (a read error)", sourceName));
    }
    return parseExperiment(contents, sourceName);
}

ExperimentConfig parseExperiment(std::string_view text, const std::string& sourceName) {
    // Keeps from toml++ the characters it would classify with undefined behaviour.
    checkTomlCharacters(text, sourceName);
    toml::table document;
    try {
        document = toml::parse(text, std::string_view(sourceName));
    } catch (const toml::parse_error& error) {
        throw InputError(fmt::format("{}: invalid TOML: {}",
                                     sourceLocation(sourceName, error.source().begin),
                                     error.description()));
    }
    const TomlReader root(document, "", sourceName,
                          {"simulation", "material", "box", "particles", "output"});
    ExperimentConfig config;
    config.materials = parseMaterials(root);
    config.box = parseBox(root, config.materials);
    config.particles = parseParticles(root, config.materials);
    config.simulation = parseSimulation(root, config.particles, config.materials);
    config.output = parseOutput(root);
    return config;
}

} // namespace abrade
