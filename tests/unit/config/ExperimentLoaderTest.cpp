#include "abrade/config/ExperimentLoader.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

namespace abrade {
namespace experiment_loader_test {

constexpr const char* kSource = "demo.toml";

/// The demo experiment of the issue: clumps dropped into a box.
const std::string kValid = R"([simulation]
duration = 0.3
time_step = "auto"
safety_factor = 0.2
gravity = [0.0, 0.0, -9.81]
damping = 0.7
threads = 2
skin = 0.001
seed = 1

[[material]]
name = "granite"
shear_modulus = 28e9
poisson_ratio = 0.25
friction = 0.5
density = 2650

[[material]]
name = "steel"
rigid = true
friction = 0.3

[box]
size = [0.2, 0.2, 0.6]
material = "granite"

[particles]
count = 300
material = "granite"
scale = [0.8, 1.2]
spheres = [[0.0, 0.0, 0.0, 0.01], [0.012, 0.0, 0.0, 0.008], [0.0, 0.01, 0.0, 0.007]]

[output]
directory = "out/demo"
csv_interval = 1e-3
vtk_interval = 0.01
)";

/// `text` with its only occurrence of `from` replaced by `to`.
std::string replaced(const std::string& text, std::string_view from, std::string_view to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the test file";
    EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' is ambiguous";
    std::string result = text;
    if (at != std::string::npos) {
        result.replace(at, from.size(), to);
    }
    return result;
}

/// Line (from 1) of the first occurrence of `needle` in `text`, counted here independently of
/// toml++.
int lineOf(const std::string& text, std::string_view needle) {
    const std::size_t at = text.find(needle);
    EXPECT_NE(at, std::string::npos) << "'" << needle << "' is not in the test file";
    int line = 1;
    for (std::size_t i = 0; i < at && i < text.size(); ++i) {
        line += text[i] == '\n' ? 1 : 0;
    }
    return line;
}

/// The message of the InputError that parsing `text` throws ("" and a failure if none).
std::string errorOf(const std::string& text) {
    try {
        parseExperiment(text, kSource);
    } catch (const InputError& error) {
        return error.what();
    }
    ADD_FAILURE() << "no InputError for:\n" << text;
    return "";
}

/// Checks that parsing `text` fails with a message that starts at `demo.toml:LINE:` (LINE the
/// line of `lineNeedle`, or no line at all when it is empty), names `key` and contains `detail`.
void expectError(const std::string& text, std::string_view lineNeedle, std::string_view key,
                 std::string_view detail) {
    const std::string message = errorOf(text);
    const std::string where = lineNeedle.empty()
                                  ? fmt::format("{}: ", kSource)
                                  : fmt::format("{}:{}:", kSource, lineOf(text, lineNeedle));
    EXPECT_EQ(message.rfind(where, 0), 0u) << message;
    EXPECT_NE(message.find(fmt::format("key '{}'", key)), std::string::npos) << message;
    EXPECT_NE(message.find(detail), std::string::npos) << message;
}

TEST(ExperimentLoader, ParsesTheDemoFileToTheExactValues) {
    const ExperimentConfig config = parseExperiment(kValid, kSource);

    const SimulationConfig& simulation = config.simulation;
    EXPECT_EQ(simulation.duration, 0.3);
    EXPECT_FALSE(simulation.fixedTimeStep.has_value());
    EXPECT_EQ(simulation.safetyFactor, 0.2);
    EXPECT_EQ(simulation.gravity, Vec3(0.0, 0.0, -9.81));
    EXPECT_EQ(simulation.damping, 0.7);
    EXPECT_EQ(simulation.threads, 2);
    EXPECT_EQ(simulation.skin, 0.001);
    EXPECT_EQ(simulation.seed, 1u);

    ASSERT_EQ(config.materials.size(), 2u);
    const MaterialConfig& granite = config.materials[0];
    EXPECT_EQ(granite.name, "granite");
    EXPECT_EQ(granite.friction, 0.5);
    ASSERT_TRUE(granite.elastic.has_value());
    EXPECT_EQ(granite.elastic->shearModulus, 28e9);
    EXPECT_EQ(granite.elastic->poissonRatio, 0.25);
    EXPECT_EQ(granite.elastic->density, 2650.0); // an integer in the file
    const MaterialConfig& steel = config.materials[1];
    EXPECT_EQ(steel.name, "steel");
    EXPECT_EQ(steel.friction, 0.3);
    EXPECT_FALSE(steel.elastic.has_value());

    EXPECT_EQ(config.box.size, Vec3(0.2, 0.2, 0.6));
    EXPECT_EQ(config.box.material, 0);

    const ParticlesConfig& particles = config.particles;
    EXPECT_EQ(particles.count, 300);
    EXPECT_EQ(particles.material, 0);
    EXPECT_EQ(particles.scaleMin, 0.8);
    EXPECT_EQ(particles.scaleMax, 1.2);
    ASSERT_EQ(particles.spheres.size(), 3u);
    EXPECT_EQ(particles.spheres[0].centre, Vec3(0.0, 0.0, 0.0));
    EXPECT_EQ(particles.spheres[0].radius, 0.01);
    EXPECT_EQ(particles.spheres[1].centre, Vec3(0.012, 0.0, 0.0));
    EXPECT_EQ(particles.spheres[1].radius, 0.008);
    EXPECT_EQ(particles.spheres[2].centre, Vec3(0.0, 0.01, 0.0));
    EXPECT_EQ(particles.spheres[2].radius, 0.007);

    EXPECT_EQ(config.output.directory, std::filesystem::path("out/demo"));
    EXPECT_EQ(config.output.csvInterval, 1e-3);
    EXPECT_EQ(config.output.vtkInterval, 0.01);
}

TEST(ExperimentLoader, FillsTheDefaultsOfOptionalKeys) {
    std::string text = replaced(kValid, "threads = 2\n", "");
    text = replaced(text, "skin = 0.001\n", "");
    text = replaced(text, "seed = 1\n", "");
    const ExperimentConfig config = parseExperiment(text, kSource);
    EXPECT_FALSE(config.simulation.threads.has_value());
    EXPECT_EQ(config.simulation.seed, 1u);
    // 0.1 x smallest member radius (0.007 m) x smallest scale (0.8).
    EXPECT_NEAR(config.simulation.skin, 0.1 * 0.007 * 0.8, 1e-18);
    EXPECT_NEAR(smallestSphereRadius(config.particles), 0.0056, 1e-17);
}

TEST(ExperimentLoader, ReadsALoneSphereShape) {
    const std::string text =
        replaced(kValid,
                 "spheres = [[0.0, 0.0, 0.0, 0.01], [0.012, 0.0, 0.0, 0.008], [0.0, 0.01, 0.0, "
                 "0.007]]",
                 "shape = { radius = 0.01 }");
    const ExperimentConfig config = parseExperiment(text, kSource);
    ASSERT_EQ(config.particles.spheres.size(), 1u);
    EXPECT_EQ(config.particles.spheres[0].centre, Vec3::Zero());
    EXPECT_EQ(config.particles.spheres[0].radius, 0.01);
}

TEST(ExperimentLoader, ZeroVtkIntervalMeansNoVtk) {
    const std::string text = replaced(kValid, "vtk_interval = 0.01", "vtk_interval = 0");
    EXPECT_FALSE(parseExperiment(text, kSource).output.vtkInterval.has_value());
}

TEST(ExperimentLoader, AcceptsAFixedTimeStepBelowTheRayleighStep) {
    // Smallest sphere 0.007 m x 0.8 = 5.6 mm; Rayleigh step pi r sqrt(rho/G) / (0.1631 nu +
    // 0.8766) = 5.8998e-6 s for granite (computed by hand).
    std::string text = replaced(kValid, "time_step = \"auto\"", "time_step = 5.8e-6");
    text = replaced(text, "safety_factor = 0.2\n", "");
    const ExperimentConfig config = parseExperiment(text, kSource);
    EXPECT_EQ(config.simulation.fixedTimeStep, 5.8e-6);
    EXPECT_EQ(config.simulation.safetyFactor, 0.0);
}

TEST(ExperimentLoader, RejectsAFixedTimeStepAboveTheRayleighStep) {
    std::string text = replaced(kValid, "time_step = \"auto\"", "time_step = 6.0e-6");
    text = replaced(text, "safety_factor = 0.2\n", "");
    expectError(text, "time_step", "simulation.time_step", "expected at most 5.9e-06 s");
    EXPECT_NE(errorOf(text).find("found 6e-06 s"), std::string::npos) << errorOf(text);
}

TEST(ExperimentLoader, RejectsAMissingFile) {
    const std::filesystem::path path = "/nonexistent/abrade/experiment.toml";
    try {
        loadExperiment(path);
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
        EXPECT_NE(message.find("no such file"), std::string::npos) << message;
    }
}

TEST(ExperimentLoader, RejectsADirectory) {
    try {
        loadExperiment(ABRADE_SOURCE_DIR);
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("is a directory"), std::string::npos)
            << error.what();
    }
}

TEST(ExperimentLoader, RejectsInvalidTomlAtItsPosition) {
    const std::string text = replaced(kValid, "[box]", "[box");
    const std::string message = errorOf(text);
    EXPECT_EQ(message.rfind(fmt::format("{}:{}:", kSource, lineOf(text, "[box")), 0), 0u)
        << message;
    EXPECT_NE(message.find("invalid TOML"), std::string::npos) << message;
}

// Found by fuzzing: toml++ 3.3.0 classifies a non-ASCII character outside strings with
// undefined behaviour (UBSan: unreachable); abrade refuses it first (TomlCharacters).
TEST(ExperimentLoader, RejectsNonAsciiOutsideStringsAsInvalidToml) {
    const std::string texts[] = {"\xc3\xa9", "[simulation]\xef\xbb\xaf\n",
                                 replaced(kValid, "seed = 1", "seed = 1 \xc2\xa7")};
    for (const std::string& text : texts) {
        const std::string message = errorOf(text);
        EXPECT_NE(message.find("invalid TOML: expected ASCII outside strings and comments"),
                  std::string::npos)
            << message;
    }
}

TEST(ExperimentLoader, AcceptsNonAsciiInStringsCommentsAndAByteOrderMark) {
    const std::string text =
        "\xef\xbb\xbf" +
        replaced(kValid, "name = \"steel\"", "name = \"acier tr\xc3\xa8s dur\" # \xc2\xa7");
    const ExperimentConfig config = parseExperiment(text, kSource);
    ASSERT_EQ(config.materials.size(), 2u);
    EXPECT_EQ(config.materials[1].name, "acier tr\xc3\xa8s dur");
}

// Found by fuzzing: inputs on which toml++ 3.3.0 breaks one of its own internal assertions
// (off in the library the build links); the parser must still report them as errors.
TEST(ExperimentLoader, RejectsMalformedHeadersAndArraysAsInvalidToml) {
    for (const char* text : {"[(1 ", "[[[1]]]", "[ [x]]", "y=[}"}) {
        const std::string message = errorOf(text);
        EXPECT_EQ(message.rfind(fmt::format("{}:1:", kSource), 0), 0u) << message;
        EXPECT_NE(message.find("invalid TOML"), std::string::npos) << message;
    }
}

TEST(ExperimentLoader, RejectsAnUnknownKeyAndSuggestsTheKnownOne) {
    const std::string text = replaced(kValid, "damping = 0.7", "dampin = 0.7");
    expectError(text, "dampin", "simulation.dampin", "did you mean 'damping'?");
    // Column of the key itself.
    EXPECT_EQ(errorOf(text).rfind(fmt::format("{}:{}:1:", kSource, lineOf(text, "dampin")), 0), 0u);
}

TEST(ExperimentLoader, RejectsAnUnknownSection) {
    const std::string text = replaced(kValid, "[box]", "[bxo]");
    expectError(text, "[bxo]", "bxo", "unknown section");
}

TEST(ExperimentLoader, RejectsAnUnknownKeyInAMaterial) {
    const std::string text = replaced(kValid, "rigid = true", "rigid = true\ncolour = \"grey\"");
    expectError(text, "colour", "material[1].colour", "unknown key");
}

TEST(ExperimentLoader, RejectsAnUnknownKeyInAnInlineTable) {
    const std::string text =
        replaced(kValid,
                 "spheres = [[0.0, 0.0, 0.0, 0.01], [0.012, 0.0, 0.0, 0.008], [0.0, 0.01, 0.0, "
                 "0.007]]",
                 "shape = { radius = 0.01, radii = 2 }");
    expectError(text, "shape", "particles.shape.radii", "unknown key");
}

TEST(ExperimentLoader, ReportsTheFirstUnknownKeyInFileOrder) {
    // toml++ iterates keys alphabetically; the message must point at the one the user wrote
    // first.
    std::string text = replaced(kValid, "duration = 0.3", "zduration = 0.3");
    text = replaced(text, "seed = 1", "aseed = 1");
    expectError(text, "zduration", "simulation.zduration", "unknown key");
}

TEST(ExperimentLoader, RejectsAStringWhereANumberIsExpected) {
    const std::string text = replaced(kValid, "duration = 0.3", "duration = \"0.3\"");
    expectError(text, "duration", "simulation.duration",
                "expected a number > 0, found the string \"0.3\"");
}

TEST(ExperimentLoader, RejectsARealWhereAnIntegerIsExpected) {
    const std::string text = replaced(kValid, "count = 300", "count = 300.0");
    expectError(text, "count", "particles.count",
                "expected an integer >= 1, found the number 300.0");
}

TEST(ExperimentLoader, RejectsANonFiniteNumber) {
    const std::string text = replaced(kValid, "duration = 0.3", "duration = inf");
    expectError(text, "duration", "simulation.duration", "expected a finite number > 0");
}

TEST(ExperimentLoader, RejectsAMissingRequiredKey) {
    const std::string text = replaced(kValid, "density = 2650\n", "");
    // Located at the header of the material that lacks it.
    expectError(text, "[[material]]", "material[0].density", "missing (expected a number > 0)");
}

TEST(ExperimentLoader, RejectsAMissingSection) {
    const std::string text =
        replaced(kValid, "[box]\nsize = [0.2, 0.2, 0.6]\nmaterial = \"granite\"\n", "");
    expectError(text, "", "box", "missing (expected a section [box])");
}

TEST(ExperimentLoader, RejectsASectionOfTheWrongKind) {
    // A single [material] table where an array of tables [[material]] is expected.
    std::string text =
        replaced(kValid, "[[material]]\nname = \"steel\"\nrigid = true\nfriction = 0.3\n", "");
    text = replaced(text, "[[material]]", "[material]");
    expectError(text, "[material]", "material",
                "expected one or more sections [[material]], found a table");
}

TEST(ExperimentLoader, RejectsZeroOrNegativeRadii) {
    expectError(replaced(kValid, "0.008]", "-0.008]"), "spheres", "particles.spheres[1][3]",
                "expected a number > 0, found -0.008");
    const std::string lone =
        replaced(kValid,
                 "spheres = [[0.0, 0.0, 0.0, 0.01], [0.012, 0.0, 0.0, 0.008], [0.0, 0.01, 0.0, "
                 "0.007]]",
                 "shape = { radius = 0 }");
    expectError(lone, "shape", "particles.shape.radius", "expected a number > 0, found 0");
}

TEST(ExperimentLoader, RejectsANonPositiveShearModulus) {
    expectError(replaced(kValid, "shear_modulus = 28e9", "shear_modulus = -28e9"), "shear_modulus",
                "material[0].shear_modulus", "expected a number > 0, found -2.8e+10");
}

TEST(ExperimentLoader, RejectsANonPositiveDensity) {
    expectError(replaced(kValid, "density = 2650", "density = 0"), "density", "material[0].density",
                "expected a number > 0, found 0");
}

TEST(ExperimentLoader, RejectsANonPositiveBoxSize) {
    expectError(replaced(kValid, "size = [0.2, 0.2, 0.6]", "size = [0.2, 0.2, -0.6]"), "size",
                "box.size[2]", "expected a number > 0, found -0.6");
}

TEST(ExperimentLoader, RejectsAZeroCount) {
    expectError(replaced(kValid, "count = 300", "count = 0"), "count", "particles.count",
                "expected an integer >= 1, found 0");
}

TEST(ExperimentLoader, RejectsNonPositiveIntervals) {
    expectError(replaced(kValid, "csv_interval = 1e-3", "csv_interval = 0"), "csv_interval",
                "output.csv_interval", "expected a number > 0, found 0");
    expectError(replaced(kValid, "vtk_interval = 0.01", "vtk_interval = -0.01"), "vtk_interval",
                "output.vtk_interval", "expected a number >= 0, found -0.01");
    expectError(replaced(kValid, "duration = 0.3", "duration = 0.0"), "duration",
                "simulation.duration", "expected a number > 0, found 0.0");
}

TEST(ExperimentLoader, RejectsNegativeFriction) {
    expectError(replaced(kValid, "friction = 0.3", "friction = -0.3"), "friction = -0.3",
                "material[1].friction", "expected a number >= 0, found -0.3");
}

TEST(ExperimentLoader, RejectsDampingOutsideZeroToOne) {
    expectError(replaced(kValid, "damping = 0.7", "damping = 1"), "damping", "simulation.damping",
                "expected a number in [0, 1), found 1");
    expectError(replaced(kValid, "damping = 0.7", "damping = -0.1"), "damping",
                "simulation.damping", "expected a number in [0, 1), found -0.1");
    EXPECT_EQ(parseExperiment(replaced(kValid, "damping = 0.7", "damping = 0"), kSource)
                  .simulation.damping,
              0.0);
}

TEST(ExperimentLoader, RejectsAPoissonRatioOutOfRange) {
    expectError(replaced(kValid, "poisson_ratio = 0.25", "poisson_ratio = 0.5"), "poisson_ratio",
                "material[0].poisson_ratio", "expected a number in (-1, 0.5), found 0.5");
    expectError(replaced(kValid, "poisson_ratio = 0.25", "poisson_ratio = -1"), "poisson_ratio",
                "material[0].poisson_ratio", "expected a number in (-1, 0.5), found -1");
}

TEST(ExperimentLoader, RejectsAnUnknownMaterialName) {
    expectError(replaced(kValid, "[box]\nsize = [0.2, 0.2, 0.6]\nmaterial = \"granite\"",
                         "[box]\nsize = [0.2, 0.2, 0.6]\nmaterial = \"basalt\""),
                "basalt", "box.material",
                "expected the name of a [[material]] (one of: 'granite', 'steel'), found 'basalt'");
}

TEST(ExperimentLoader, RejectsElasticKeysOnARigidMaterial) {
    expectError(replaced(kValid, "rigid = true", "rigid = true\ndensity = 7800"), "7800",
                "material[1].density", "expected no elastic property on a rigid material");
}

TEST(ExperimentLoader, RejectsParticlesOfARigidMaterial) {
    expectError(replaced(kValid, "count = 300\nmaterial = \"granite\"",
                         "count = 300\nmaterial = \"steel\""),
                "material = \"steel\"", "particles.material", "found the rigid material 'steel'");
}

TEST(ExperimentLoader, RejectsADuplicateMaterialName) {
    expectError(replaced(kValid, "name = \"steel\"", "name = \"granite\""),
                "name = \"granite\"\nrigid", "material[1].name",
                fmt::format("already the name of material[0] (line {})",
                            lineOf(kValid, "name = \"granite\"")));
}

TEST(ExperimentLoader, RejectsBothAShapeAndSpheres) {
    expectError(replaced(kValid, "spheres = [[", "shape = { radius = 0.01 }\nspheres = [["),
                "shape", "particles.shape", "expected either 'shape' or 'spheres', found both");
}

TEST(ExperimentLoader, RejectsNeitherAShapeNorSpheres) {
    expectError(replaced(kValid,
                         "spheres = [[0.0, 0.0, 0.0, 0.01], [0.012, 0.0, 0.0, 0.008], [0.0, "
                         "0.01, 0.0, 0.007]]\n",
                         ""),
                "[particles]", "particles.spheres", "missing (expected 'spheres'");
}

TEST(ExperimentLoader, RejectsMalformedSpheres) {
    expectError(replaced(kValid, "[0.012, 0.0, 0.0, 0.008]", "[0.012, 0.0, 0.008]"), "spheres",
                "particles.spheres[1]", "expected an array of 4 elements, found an array of 3");
    expectError(replaced(kValid, "[0.012, 0.0, 0.0, 0.008]", "[0.012, \"0\", 0.0, 0.008]"),
                "spheres", "particles.spheres[1][1]", "found the string \"0\"");
    expectError(replaced(kValid,
                         "spheres = [[0.0, 0.0, 0.0, 0.01], [0.012, 0.0, 0.0, 0.008], "
                         "[0.0, 0.01, 0.0, 0.007]]",
                         "spheres = []"),
                "spheres", "particles.spheres", "expected a non-empty array");
}

TEST(ExperimentLoader, RejectsAnInvertedOrNonPositiveScale) {
    expectError(replaced(kValid, "scale = [0.8, 1.2]", "scale = [1.2, 0.8]"), "scale",
                "particles.scale", "expected [min, max] with min <= max, found [1.2, 0.8]");
    expectError(replaced(kValid, "scale = [0.8, 1.2]", "scale = [0, 1.2]"), "scale",
                "particles.scale[0]", "expected a number > 0, found 0");
}

TEST(ExperimentLoader, RejectsAWrongGravityVector) {
    expectError(replaced(kValid, "gravity = [0.0, 0.0, -9.81]", "gravity = -9.81"), "gravity",
                "simulation.gravity", "expected an array of 3 elements, found the number -9.81");
}

TEST(ExperimentLoader, RejectsATimeStepThatIsNeitherAutoNorANumber) {
    expectError(replaced(kValid, "time_step = \"auto\"", "time_step = \"Auto\""), "time_step",
                "simulation.time_step", "expected \"auto\" or a number > 0, found the string");
    expectError(replaced(kValid, "time_step = \"auto\"", "time_step = true"), "time_step",
                "simulation.time_step", "found the boolean true");
    expectError(replaced(kValid, "time_step = \"auto\"", "time_step = -1e-6"), "time_step",
                "simulation.time_step", "expected a number > 0, found -1e-06");
}

TEST(ExperimentLoader, RejectsABadSafetyFactor) {
    expectError(replaced(kValid, "safety_factor = 0.2", "safety_factor = 0"), "safety_factor",
                "simulation.safety_factor", "expected a number in (0, 1], found 0");
    expectError(replaced(kValid, "safety_factor = 0.2\n", ""), "[simulation]",
                "simulation.safety_factor", "missing");
    // With a fixed step the factor would be ignored: refused rather than silently dropped.
    expectError(replaced(kValid, "time_step = \"auto\"", "time_step = 1e-6"), "safety_factor",
                "simulation.safety_factor", "expected no safety_factor with a fixed time_step");
}

TEST(ExperimentLoader, RejectsBadThreadsSeedAndSkin) {
    expectError(replaced(kValid, "threads = 2", "threads = 0"), "threads", "simulation.threads",
                "expected an integer >= 1, found 0");
    expectError(replaced(kValid, "seed = 1", "seed = -3"), "seed", "simulation.seed",
                "expected an integer >= 0, found -3");
    expectError(replaced(kValid, "skin = 0.001", "skin = 0"), "skin", "simulation.skin",
                "expected a number > 0, found 0");
}

TEST(ExperimentLoader, RejectsAnEmptyDirectory) {
    expectError(replaced(kValid, "directory = \"out/demo\"", "directory = \"\""), "directory",
                "output.directory", "expected a non-empty string, found the string \"\"");
}

} // namespace experiment_loader_test
} // namespace abrade
