#pragma once
/// Test support: a small triaxial experiment of 25 coarse, soft clumps that prepares in about
/// a second (shared by the sample and stage tests).

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/io/ClumpTemplateFile.hpp"
#include "abrade/lab/CellServo.hpp"
#include "abrade/lab/IsotropicCompression.hpp"
#include "abrade/lab/SamplePreparation.hpp"

#include <filesystem>

namespace abrade::test {

/// The experiment, with its clump template written into `folder`.
inline TriaxialExperimentConfig smallSample(const std::filesystem::path& folder) {
    // An elongated four-sphere clump, about 2 units long.
    const std::vector<Sphere> spheres{{Vec3(-0.6, 0, 0), 0.45},
                                      {Vec3(0, 0.1, 0), 0.5},
                                      {Vec3(0.6, 0, 0.05), 0.45},
                                      {Vec3(0.1, -0.3, 0.2), 0.35}};
    std::filesystem::create_directories(folder);
    saveClumpTemplate(folder / "coarse.clump.txt", makeClumpTemplate(spheres).shape);

    TriaxialExperimentConfig c;
    // A soft rock (G = 0.1 GPa): the time step, ∝ √(ρ/G), is 17 times that of granite, so
    // the test runs in seconds; the procedure does not depend on the stiffness.
    c.materials.push_back(MaterialConfig{"rock", 0.5, ElasticProperties{1e8, 0.25, 2650}});
    // The membrane frictionless, as an experiment file's default.
    c.materials.push_back(MaterialConfig{"membrane", 0, c.materials[0].elastic});
    c.cell.membraneMaterial = 1;
    c.particles.templateFile = folder / "coarse.clump.txt";
    c.particles.material = 0;
    c.particles.count = 25;
    // A wide envelope of 10–25 mm stones.
    c.particles.grading = GradingTable{
        "test", {{8e-3, 0, 5}, {12.5e-3, 20, 50}, {16e-3, 50, 80}, {25e-3, 100, 100}}, {}};
    c.sample.diameter = 0.08;
    c.sample.height = 0.05;
    c.sample.seatingStress = 2e3;
    c.cell.membraneAround = 24;
    c.cell.membraneRows = 8;
    c.run.threads = 1;
    return c;
}

/// The servo settings for the soft test rock: its overlaps are 40 times those of granite, so
/// the wrapping and platen caps may be 5 times the default. The contact cap is the wrapping
/// speed: at 0.5 m/s the membrane in the fast-platen shear test read 3.1% above p on average,
/// against 2.5% at 0.1 m/s (docs/triaxial-cell.md).
inline ServoSettings smallSampleServo() {
    return ServoSettings{0.2, 0.1, 0.1, 0.1};
}

/// An isotropic stage to 5 kPa.
inline IsotropicStageConfig smallSampleStage() {
    IsotropicStageConfig stage;
    stage.name = "iso";
    stage.pressure = 5e3;
    return stage;
}

/// The small sample prepared in ABRADE_TEST_OUTPUT_DIR/`name` (its template written there).
inline PreparedSample preparedSmallSample(const std::string& name) {
    return prepareSample(smallSample(std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / name),
                         [](const std::string&) {});
}

/// `sample` compressed to smallSampleStage() by the small sample's servo, wearing with `wear`:
/// the state the shear tests start from.
inline void compressSmallSample(PreparedSample& sample, ClumpWear& wear) {
    compressIsotropically(*sample.sim, sample.cell, smallSampleStage(), smallSampleServo(), wear,
                          [](const std::string&) {});
}

/// The small sample prepared in `name` and compressed without wear (`noWear`, which the
/// shear tests without wear go on with).
struct CompressedSmallSample {
    explicit CompressedSmallSample(const std::string& name)
        : sample(preparedSmallSample(name)), noWear(*sample.sim, WearSettings{}) {
        compressSmallSample(sample, noWear);
    }
    PreparedSample sample;
    ClumpWear noWear;
};

/// A short shear test: stress-controlled to q/p' = `ratio` at 50 kPa/s (none when 0), then at
/// 0.2 /s to `finalStrain`, a row every 0.1%.
inline ShearTestConfig shortShear(Real ratio, Real finalStrain) {
    ShearTestConfig test;
    test.name = "shear";
    test.stressControlledRatio = ratio;
    test.deviatorRate = 5e4;
    test.axialStrainRate = 0.2;
    test.finalAxialStrain = finalStrain;
    test.outputInterval = 1e-3;
    return test;
}

} // namespace abrade::test
