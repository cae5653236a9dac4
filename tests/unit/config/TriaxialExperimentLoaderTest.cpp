// The triaxial experiment file: defaults of the paper's cell, the grading table, stages and
// tests resolved by name, and each defect reported at its key.

#include "abrade/config/TriaxialExperimentLoader.hpp"

#include "support/InputErrorMessage.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

namespace abrade {
namespace triaxial_experiment_loader_test {

using test::inputErrorMessage;

const std::string kMinimal = R"(
[[material]]
name = "ballast"
shear_modulus = 28e9
poisson_ratio = 0.25
friction = 0.5
density = 2650

[[material]]
name = "latex"
friction = 0.0
rigid = true

[particles]
template = "ballast.clump.txt"
material = "ballast"
count = 700

[sample]

[output]
directory = "out/t"
)";

TriaxialExperimentConfig parse(const std::string& text) {
    return parseTriaxialExperiment(text, "t.toml", "/data/experiments");
}

TEST(TriaxialExperimentLoader, DefaultsAreThePapersCell) {
    const TriaxialExperimentConfig c = parse(kMinimal);
    EXPECT_EQ(c.particles.templateFile,
              std::filesystem::path("/data/experiments/ballast.clump.txt"));
    EXPECT_EQ(c.particles.count.value(), 700);
    EXPECT_FALSE(c.particles.mass);
    EXPECT_EQ(c.particles.grading.name, en13450Ballast31_5to50A().name);
    EXPECT_EQ(c.sample.diameter, 0.3);
    EXPECT_EQ(c.sample.height, 0.45);
    EXPECT_EQ(c.cell.membraneAround * c.cell.membraneRows * 2, 4320);
    EXPECT_EQ(c.cell.platenMaterial, 0);
    EXPECT_FALSE(c.cell.skin);
    EXPECT_EQ(c.cell.membraneWrapSpeed, 0.02);
    EXPECT_EQ(c.cell.membraneContactSpeed, 0.1);
    // The membrane: the particles' elastic properties without friction, as a material of its
    // own after the file's.
    ASSERT_EQ(c.materials.size(), 3u);
    EXPECT_EQ(c.cell.membraneMaterial, 2);
    EXPECT_EQ(c.materials[2].friction, 0);
    EXPECT_GT(c.materials[0].friction, 0);
    EXPECT_EQ(c.materials[2].elastic->shearModulus, c.materials[0].elastic->shearModulus);
    EXPECT_EQ(c.run.damping, 0.7);
    EXPECT_EQ(c.sample.depositionTrials, 8);
    EXPECT_TRUE(c.stages.empty());
    EXPECT_TRUE(c.tests.empty());
    std::string trials = kMinimal;
    trials.replace(trials.find("[sample]"), 8, "[sample]\ndeposition_trials = 128");
    EXPECT_EQ(parse(trials).sample.depositionTrials, 128);
    EXPECT_FALSE(c.sample.restSpeed);
    std::string speed = kMinimal;
    speed.replace(speed.find("[sample]"), 8, "[sample]\nrest_speed = 0.01");
    EXPECT_EQ(parse(speed).sample.restSpeed, 0.01);
}

TEST(TriaxialExperimentLoader, ReadsStagesTestsAndACustomGrading) {
    const TriaxialExperimentConfig c = parse(kMinimal + R"(
[cell]
membrane_material = "latex"
skin = 1e-4
membrane_wrap_speed = 0.03
membrane_contact_speed = 0.2

[[stage]]
name = "iso30"
type = "isotropic"
pressure = 30e3

[[stage]]
name = "iso60"
type = "isotropic"
pressure = 60e3

[[test]]
name = "shear60"
from = "iso60"
stress_controlled_ratio = 0.8
deviator_rate = 1e5
final_axial_strain = 0.05
)");
    ASSERT_EQ(c.stages.size(), 2u);
    EXPECT_EQ(c.stages[1].pressure, 60e3);
    ASSERT_EQ(c.tests.size(), 1u);
    EXPECT_EQ(c.tests[0].fromStage, 1u);
    EXPECT_EQ(c.tests[0].stressControlledRatio, 0.8);
    EXPECT_EQ(c.tests[0].finalAxialStrain, 0.05);
    EXPECT_EQ(c.tests[0].axialStrainRate, 0.05);
    EXPECT_EQ(c.cell.membraneMaterial, 1);
    EXPECT_EQ(c.cell.skin, 1e-4);
    EXPECT_EQ(c.cell.membraneWrapSpeed, 0.03);
    EXPECT_EQ(c.cell.membraneContactSpeed, 0.2);

    std::string custom = kMinimal;
    custom.replace(custom.find("count = 700"), 11,
                   "mass = 50\ngrading = { name = \"mine\", sieves = [[20, 0, 5], [40, 40, 60], "
                   "[60, 100, 100]] }");
    const TriaxialExperimentConfig g = parse(custom);
    EXPECT_EQ(g.particles.mass.value(), 50);
    ASSERT_EQ(g.particles.grading.sieves.size(), 3u);
    EXPECT_DOUBLE_EQ(g.particles.grading.sieves[1].aperture, 0.04);
}

struct Defect {
    std::string from, to, expected;
};

TEST(TriaxialExperimentLoader, ReadsTheWearSeriesAndDefaultsToNoWear) {
    EXPECT_EQ(parse(kMinimal).wear.coefficients, std::vector<Real>{0.0});
    const TriaxialExperimentConfig c = parse(kMinimal + R"(
[wear]
coefficients = [0, 1e-8, 1e-7]
batch_fraction = 0.005
interval = 50
abrade_walls = true
)");
    EXPECT_EQ(c.wear.coefficients, (std::vector<Real>{0.0, 1e-8, 1e-7}));
    EXPECT_EQ(c.wear.batchFraction, 0.005);
    EXPECT_EQ(c.wear.interval, 50);
    EXPECT_TRUE(c.wear.abradeWalls);
    EXPECT_EQ(c.wear.volumeTolerance, 0.01);
}

// A test may run in some series only: a slower repeat of one test checks the rate.
TEST(TriaxialExperimentLoader, ATestRunsInTheSeriesItNames) {
    const TriaxialExperimentConfig c = parse(kMinimal + R"(
[[stage]]
name = "iso60"
type = "isotropic"
pressure = 60e3

[[test]]
name = "p60"
from = "iso60"

[[test]]
name = "p60-half-rate"
from = "iso60"
axial_strain_rate = 0.025
wear_coefficients = [0]

[wear]
coefficients = [0, 1e-7]
)");
    ASSERT_EQ(c.tests.size(), 2u);
    EXPECT_TRUE(c.tests[0].runsInSeries(0.0));
    EXPECT_TRUE(c.tests[0].runsInSeries(1e-7));
    EXPECT_EQ(c.tests[1].wearCoefficients, std::vector<Real>{0.0});
    EXPECT_TRUE(c.tests[1].runsInSeries(0.0));
    EXPECT_FALSE(c.tests[1].runsInSeries(1e-7));
    EXPECT_FALSE(c.tests[0].onRequest);
    EXPECT_FALSE(c.tests[1].onRequest);
}

// The experiment of docs/results/quasi-static loads, and makes the sample and the stages as
// the paper's does (its results were sheared from a paper run's states, linked into its run
// folder): the tests without wear at 0.04 /s at each pressure, the matrix's deviator rates
// scaled with the strain rate, and repeats at rates changed by 1e-6.
TEST(TriaxialExperimentLoader, TheQuasiStaticExperimentMakesThePapersStates) {
    const std::filesystem::path source(ABRADE_SOURCE_DIR);
    const TriaxialExperimentConfig paper =
        loadTriaxialExperiment(source / "examples" / "paper.toml");
    const TriaxialExperimentConfig slow =
        loadTriaxialExperiment(source / "docs" / "results" / "quasi-static" / "experiment.toml");
    // The members named, equal in the two.
    const auto expectSame = [](const auto& a, const auto& b, auto... members) {
        const auto same = [&](auto member) { EXPECT_EQ(a.*member, b.*member); };
        (same(members), ...);
    };
    expectSame(slow.run, paper.run, &RunConfig::safetyFactor, &RunConfig::damping,
               &RunConfig::seed);
    ASSERT_EQ(slow.materials.size(), paper.materials.size());
    for (std::size_t m = 0; m < paper.materials.size(); ++m) {
        EXPECT_EQ(slow.materials[m].friction, paper.materials[m].friction);
        ASSERT_EQ(slow.materials[m].elastic.has_value(), paper.materials[m].elastic.has_value());
        if (!paper.materials[m].elastic) continue;
        expectSame(*slow.materials[m].elastic, *paper.materials[m].elastic,
                   &ElasticProperties::shearModulus, &ElasticProperties::poissonRatio,
                   &ElasticProperties::density);
    }
    EXPECT_EQ(std::filesystem::weakly_canonical(slow.particles.templateFile),
              std::filesystem::weakly_canonical(paper.particles.templateFile));
    EXPECT_EQ(slow.particles.grading.name, paper.particles.grading.name);
    EXPECT_EQ(slow.particles.count, paper.particles.count);
    expectSame(slow.sample, paper.sample, &SampleConfig::diameter, &SampleConfig::height,
               &SampleConfig::depositionTrials, &SampleConfig::gravity,
               &SampleConfig::depositionFriction, &SampleConfig::platenSpeed,
               &SampleConfig::seatingStress, &SampleConfig::restRatio, &SampleConfig::restSpeed,
               &SampleConfig::maxSettleTime);
    expectSame(slow.cell, paper.cell, &CellConfig::membraneAround, &CellConfig::membraneRows,
               &CellConfig::membraneWrapSpeed, &CellConfig::membraneContactSpeed,
               &CellConfig::servoRelaxation, &CellConfig::platenMaxSpeed, &CellConfig::skin);
    ASSERT_EQ(slow.stages.size(), paper.stages.size());
    for (std::size_t i = 0; i < paper.stages.size(); ++i)
        expectSame(slow.stages[i], paper.stages[i], &IsotropicStageConfig::name,
                   &IsotropicStageConfig::pressure, &IsotropicStageConfig::stressTolerance,
                   &IsotropicStageConfig::restRatio, &IsotropicStageConfig::maxTime);
    EXPECT_EQ(slow.wear.coefficients, std::vector<Real>{0.0});
    ASSERT_EQ(slow.tests.size(), 15u);
    for (const ShearTestConfig& test : slow.tests) {
        const ShearTestConfig& matrix = paper.tests[test.fromStage]; // p30, p60, p120
        // A repeat differs in its rates alone, by a few 1e-6 of them.
        const Real change = test.name.ends_with("-r2")   ? 1e-6
                            : test.name.ends_with("-r3") ? -1e-6
                            : test.name.ends_with("-r4") ? 2e-6
                            : test.name.ends_with("-r5") ? -2e-6
                                                         : 0;
        EXPECT_NEAR(test.axialStrainRate / 0.04 - 1, change, 1e-12) << test.name;
        EXPECT_NEAR(test.deviatorRate / (matrix.deviatorRate * 0.04 / matrix.axialStrainRate) - 1,
                    change, 1e-12)
            << test.name;
        EXPECT_EQ(test.stressControlledRatio, matrix.stressControlledRatio) << test.name;
        EXPECT_EQ(test.finalAxialStrain, 0.10) << test.name;
        EXPECT_FALSE(test.onRequest) << test.name;
    }
}

// The shipped experiment files load, and the paper's is the matrix of issue 6: three
// pressures, a test from each, three wear coefficients, 600 clumps of the default template,
// and the quasi-static check of issue 4 and the repeats of the tests without wear, which run
// on request only (the matrix is nine tests).
TEST(TriaxialExperimentLoader, TheExamplesLoad) {
    const std::filesystem::path examples = std::filesystem::path(ABRADE_SOURCE_DIR) / "examples";
    const TriaxialExperimentConfig paper = loadTriaxialExperiment(examples / "paper.toml");
    ASSERT_EQ(paper.stages.size(), 3u);
    EXPECT_EQ(paper.stages[0].pressure, 30e3);
    EXPECT_EQ(paper.stages[1].pressure, 60e3);
    EXPECT_EQ(paper.stages[2].pressure, 120e3);
    ASSERT_EQ(paper.tests.size(), 25u);
    for (std::size_t t = 0; t < 3; ++t) {
        EXPECT_EQ(paper.tests[t].fromStage, t);
        EXPECT_EQ(paper.tests[t].finalAxialStrain, 0.10);
        EXPECT_TRUE(paper.tests[t].wearCoefficients.empty());
        EXPECT_FALSE(paper.tests[t].onRequest);
    }
    // The rate checks: the 30 kPa test at half its rates and at half of those, without wear
    // only.
    for (std::size_t t = 3; t < 5; ++t) {
        const ShearTestConfig& slower = paper.tests[t];
        const ShearTestConfig& faster = paper.tests[t == 3 ? 0 : 3];
        EXPECT_EQ(slower.fromStage, 0u);
        EXPECT_EQ(slower.axialStrainRate, faster.axialStrainRate / 2);
        EXPECT_EQ(slower.deviatorRate, faster.deviatorRate / 2);
        EXPECT_EQ(slower.finalAxialStrain, 0.05);
        EXPECT_EQ(slower.wearCoefficients, std::vector<Real>{0.0});
        EXPECT_TRUE(slower.onRequest);
    }
    // Repeats of the tests without wear, on request: NAME-rN has the rates of NAME changed by
    // +1e-6 (r2), -1e-6 (r3), +2e-6 (r4), -2e-6 (r5): a different trajectory, the same
    // physics (tools/abrade_plot.py averages them).
    for (std::size_t r = 5; r < paper.tests.size(); ++r) {
        const ShearTestConfig& repeat = paper.tests[r];
        const std::size_t dash = repeat.name.rfind("-r");
        ASSERT_NE(dash, std::string::npos) << repeat.name;
        const int number = std::stoi(repeat.name.substr(dash + 2));
        ASSERT_TRUE(number >= 2 && number <= 5) << repeat.name;
        const auto original =
            std::ranges::find(paper.tests, repeat.name.substr(0, dash), &ShearTestConfig::name);
        ASSERT_NE(original, paper.tests.end()) << repeat.name;
        const Real change = (number % 2 == 0 ? 1 : -1) * (number <= 3 ? 1e-6 : 2e-6);
        EXPECT_EQ(repeat.fromStage, original->fromStage);
        EXPECT_EQ(repeat.finalAxialStrain, original->finalAxialStrain);
        EXPECT_EQ(repeat.stressControlledRatio, original->stressControlledRatio);
        EXPECT_NEAR(repeat.axialStrainRate / original->axialStrainRate - 1, change, 1e-12);
        EXPECT_NEAR(repeat.deviatorRate / original->deviatorRate - 1, change, 1e-12);
        EXPECT_EQ(repeat.wearCoefficients, std::vector<Real>{0.0});
        EXPECT_TRUE(repeat.onRequest);
    }
    EXPECT_EQ(paper.wear.coefficients, (std::vector<Real>{0.0, 1e-8, 1e-7}));
    EXPECT_EQ(paper.particles.count.value(), 600);
    EXPECT_EQ(paper.particles.templateFile, examples / "ballast.clump.txt");
    // The membrane is the frictionless default.
    EXPECT_EQ(paper.materials[std::size_t(paper.cell.membraneMaterial)].friction, 0);

    const TriaxialExperimentConfig quick = loadTriaxialExperiment(examples / "quick.toml");
    EXPECT_EQ(quick.stages.size(), 2u);
    EXPECT_EQ(quick.wear.coefficients, (std::vector<Real>{0.0, 1e-7}));
    EXPECT_NO_THROW(loadTriaxialExperiment(examples / "sample-small.toml"));
}

TEST(TriaxialExperimentLoader, EachDefectIsReportedAtItsKey) {
    const Defect defects[] = {
        {"count = 700", "count = 700\nmass = 3", "key 'particles.mass': expected exactly one"},
        {"count = 700", "", "key 'particles.count': expected exactly one"},
        {"material = \"ballast\"\ncount", "material = \"latex\"\ncount",
         "key 'particles.material': expected a deformable material"},
        {"[sample]", "[sample]\ndiameter = -1", "key 'sample.diameter'"},
        {"[sample]", "[sample]\nrest_ratio = 1", "key 'sample.rest_ratio'"},
        {"[sample]", "[sample]\ndeposition_trials = 0", "key 'sample.deposition_trials'"},
        {"[sample]", "[sample]\nrest_speed = 0", "key 'sample.rest_speed'"},
        {"[sample]", "[sample]\nheigth = 0.4", "heigth"},
        {"count = 700", "count = 700\ngrading = \"EN 13450\"", "key 'particles.grading'"},
        {"count = 700",
         "count = 700\ngrading = { name = \"x\", sieves = [[40, 50, 60], [20, 0, 5]] }",
         "key 'particles.grading.sieves': expected a valid grading table"},
        {"[sample]",
         "[[stage]]\nname = \"a\"\ntype = \"isotropic\"\npressure = 1e3\n"
         "[[stage]]\nname = \"a\"\ntype = \"isotropic\"\npressure = 2e3\n[sample]",
         "key 'stage[1].name': expected a name no other [[stage]] has"},
        {"[sample]", "[[stage]]\nname = \"a\"\ntype = \"shear\"\npressure = 1e3\n[sample]",
         "key 'stage[0].type': expected \"isotropic\""},
        {"[sample]", "[[test]]\nname = \"t\"\nfrom = \"nowhere\"\n[sample]",
         "key 'test[0].from': expected the name of a [[stage]], found 'nowhere'"},
        {"[sample]",
         "[[stage]]\nname = \"a\"\ntype = \"isotropic\"\npressure = 1e3\n"
         "[[test]]\nname = \"t\"\nfrom = \"a\"\nstress_controlled_ratio = 0.5\n[sample]",
         "key 'test[0].deviator_rate': missing"},
        {"[sample]",
         "[[stage]]\nname = \"a\"\ntype = \"isotropic\"\npressure = 1e3\n"
         "[[test]]\nname = \"t\"\nfrom = \"a\"\nwear_coefficients = [1e-8]\n[sample]",
         "key 'test[0].wear_coefficients': expected coefficients of [wear] (0), found 1e-08"},
        {"[sample]",
         "[[stage]]\nname = \"a\"\ntype = \"isotropic\"\npressure = 1e3\n"
         "[[test]]\nname = \"t\"\nfrom = \"a\"\nwear_coefficients = [0, 0]\n[sample]",
         "key 'test[0].wear_coefficients[1]': expected a coefficient not given before"},
        {"[sample]",
         "[[stage]]\nname = \"a\"\ntype = \"isotropic\"\npressure = 1e3\n"
         "[[test]]\nname = \"t\"\nfrom = \"a\"\non_request = 1\n[sample]",
         "key 'test[0].on_request': expected true or false"},
        {"[sample]", "[cell]\nskin = 0\n[sample]", "key 'cell.skin': expected a number > 0"},
        {"[sample]", "[cell]\nmembrane_contact_speed = -1\n[sample]",
         "key 'cell.membrane_contact_speed': expected a number > 0"},
        {"[sample]", "[cell]\nplaten_material = \"steel\"\n[sample]",
         "key 'cell.platen_material': expected the name of a [[material]]"},
        {"[sample]", "[wear]\ncoefficients = [0, -1e-8]\n[sample]",
         "key 'wear.coefficients[1]': expected a number >= 0"},
        {"[sample]", "[wear]\ncoefficients = [1e-8, 1e-8]\n[sample]", "key 'wear.coefficients[1]'"},
        {"[sample]", "[wear]\ncoefficients = []\n[sample]", "key 'wear.coefficients'"},
        {"[sample]", "[wear]\nbatch_fraction = 0\n[sample]", "key 'wear.batch_fraction'"},
        {"[sample]", "[wear]\ninterval = 0\n[sample]", "key 'wear.interval'"},
        {"[sample]", "[wear]\nrealise_interval = 150\n[sample]",
         "key 'wear.realise_interval': expected a multiple of wear.interval"},
        {"[sample]", "[wear]\nvolume_tolerance = 0.5\n[sample]", "key 'wear.volume_tolerance'"},
        {"[sample]", "[wear]\nk = 1e-8\n[sample]", "key 'wear.k': unknown key"},
        {"directory = \"out/t\"", "directory = \"out/t\"\nvtk_interval = 0",
         "key 'output.vtk_interval'"},
    };
    for (const Defect& d : defects) {
        std::string text = kMinimal;
        const std::size_t at = text.find(d.from);
        ASSERT_NE(at, std::string::npos) << d.from;
        text.replace(at, d.from.size(), d.to);
        const std::string message = inputErrorMessage([&] { parse(text); });
        EXPECT_NE(message.find("t.toml:"), std::string::npos) << message;
        EXPECT_NE(message.find(d.expected), std::string::npos)
            << "expected '" << d.expected << "' in: " << message;
    }
}

} // namespace triaxial_experiment_loader_test
} // namespace abrade
