#pragma once
/// The validated contents of a triaxial experiment file (a graded sample of clumps in the
/// paper's triaxial cell), in SI units. Produced only by loadTriaxialExperiment(); the format
/// and the choices behind its defaults are described in docs/triaxial-experiment-file.md.

#include "abrade/config/Experiment.hpp"
#include "abrade/lab/Grading.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace abrade {

/// [run]: numerical settings shared by every stage.
struct RunConfig {
    /// Fraction of the critical step used (the step is automatic, physics.md §4), in (0, 1].
    Real safetyFactor = 0.2;
    /// Local damping coefficient alpha (physics.md §2), in [0, 1).
    Real damping = 0.7;
    /// Worker threads per process, >= 1. std::nullopt: all cores (OpenMP decides).
    std::optional<int> threads;
    /// Verlet skin (m), > 0; std::nullopt: 0.1 x the smallest sphere radius.
    std::optional<Real> skin;
    /// Seed of the random number generator (scales, placement, orientations).
    std::uint64_t seed = 1;
};

/// [particles]: one clump template scaled to a grading.
struct GradedParticlesConfig {
    /// The clump template file (docs/clump-template-format.md), resolved against the folder of
    /// the experiment file.
    std::filesystem::path templateFile;
    /// Material of every clump; never a rigid one.
    MaterialId material = 0;
    /// The grading envelope the scales are drawn to (default: EN 13450 31.5/50 A).
    GradingTable grading;
    /// Number of clumps, >= 1; exactly one of count and mass is given.
    std::optional<std::int32_t> count;
    /// Total particle mass (kg), > 0: the count follows from the grading.
    std::optional<Real> mass;
};

/// [sample]: how the sample is made (lab/SamplePreparation.hpp).
struct SampleConfig {
    /// Inner diameter of the cell (m), > 0.
    Real diameter = 0.3;
    /// Target height of the sample between the platens (m), > 0.
    Real height = 0.45;
    /// Random poses tried per clump when it is deposited (DepositionOptions::trials), >= 1;
    /// more give a denser, lower deposit and a shorter settling.
    int depositionTrials = 8;
    /// Gravitational acceleration during deposition (m/s², along −z), > 0.
    Real gravity = 9.81;
    /// Friction coefficient of the particles while they settle under gravity (reduced
    /// friction is a common way to densify, at the cost of a longer settling); the
    /// material's own friction is restored before compaction ends. >= 0; std::nullopt: the
    /// particles' own friction throughout.
    std::optional<Real> depositionFriction;
    /// Speed of the top platen while it compacts the sample (m/s), > 0.
    Real platenSpeed = 0.05;
    /// The compaction stops early when the top platen carries this stress (Pa), > 0.
    Real seatingStress = 10e3;
    /// A settling phase ends when every clump's unbalanced force is below this fraction of
    /// its weight, in (0, 1)...
    Real restRatio = 0.05;
    /// ... or, if set, when the clumps' kinetic speed √(2 E_k / M) (E_k translational and
    /// rotational, M their mass) falls below this (m/s), > 0, once the phase has lasted the
    /// time the largest clump takes to fall its own size. Stiff rock chatters: its contact
    /// forces swing by more than a weight at speeds of millimetres per second
    /// (docs/sample-preparation.md).
    std::optional<Real> restSpeed;
    /// Longest simulated time allowed for each settling phase (s), > 0; a sample that does
    /// not come to rest by then is an error, not a silent result.
    Real maxSettleTime = 3.0;
};

/// An isotropic compression stage ([[stage]] with type = "isotropic").
struct IsotropicStageConfig {
    /// Name, unique among stages; its checkpoint is OUT/<name>.ckpt.
    std::string name;
    /// Target confining pressure (Pa), > 0, on membrane and platens.
    Real pressure = 0;
    /// The stage ends when the platen and membrane stresses are within this fraction of the
    /// target, in (0, 0.5).
    Real stressTolerance = 0.01;
    /// ... and the mean unbalanced-force ratio is below this, in (0, 1).
    Real restRatio = 0.01;
    /// Longest simulated time allowed (s), > 0.
    Real maxTime = 2.0;
};

/// A triaxial shear test ([[test]]) started from the checkpoint of an isotropic stage.
struct ShearTestConfig {
    /// Name, unique among tests; its output goes to OUT/<name>/.
    std::string name;
    /// Index of the isotropic stage it starts from (in TriaxialExperimentConfig::stages).
    std::size_t fromStage = 0;
    /// Stress-controlled part: the deviator is raised at deviatorRate (Pa/s) until q/p'
    /// reaches this (>= 0; 0: no stress-controlled part).
    Real stressControlledRatio = 0;
    /// Rate of the deviator in the stress-controlled part (Pa/s), > 0.
    Real deviatorRate = 0;
    /// Axial strain rate of the strain-controlled part (1/s), > 0.
    Real axialStrainRate = 0.05;
    /// The test ends at this axial strain (fraction), > 0.
    Real finalAxialStrain = 0.10;
    /// A measurement row every this much axial strain (fraction), > 0.
    Real outputInterval = 5e-4;
    /// The series that run it, by their wear coefficients (each one of [wear]'s); empty:
    /// every series. A test at half the rate in one series checks that the shear is
    /// quasi-static without running it in all (physics.md §7).
    std::vector<Real> wearCoefficients;
    /// Run only when named by `abrade run --job SERIES/TEST`, not by a run of the whole
    /// file: a check that reuses the states of a finished run without adding to its time.
    bool onRequest = false;

    /// Whether the series of wear coefficient `k` runs this test.
    bool runsInSeries(Real k) const {
        return wearCoefficients.empty() ||
               std::find(wearCoefficients.begin(), wearCoefficients.end(), k) !=
                   wearCoefficients.end();
    }
};

/// [cell]: the triaxial cell (physics.md §7).
struct CellConfig {
    /// Membrane facets: `around` vertices per ring, `rows` rows of quads (2 triangles each).
    int membraneAround = 48;
    /// See membraneAround; 48 × 45 × 2 = 4320 facets as in the paper.
    int membraneRows = 45;
    /// Material of the platens (default: the particles').
    MaterialId platenMaterial = 0;
    /// Material of the membrane. The file's default is a frictionless copy of the particles'
    /// material that the loader appends to the materials (docs/triaxial-cell.md).
    MaterialId membraneMaterial = 0;
    /// Fraction of its force error a servo corrects per step, in (0, 1) (docs/triaxial-cell.md).
    Real servoRelaxation = 0.2;
    /// Inward speed of a membrane vertex without contacts (wrapping into the sample's
    /// surface) and largest inward speed of one with contacts, m/s; outward the servo is not
    /// capped (ServoSettings).
    Real membraneWrapSpeed = 0.02, membraneContactSpeed = 0.1;
    /// Largest speed of a servo-controlled platen, m/s.
    Real platenMaxSpeed = 0.02;
    /// Verlet skin (m) of the isotropic stages and the shear tests, > 0; std::nullopt:
    /// kStageSkinOfMedianRadius × the median sphere radius (docs/engine.md, "Verlet skin").
    std::optional<Real> skin;
};

/// The default skin of the triaxial stages over the median sphere radius: their motion is a
/// small fraction of the deposition's, so the thinner list pays for its more frequent builds
/// (0.05 mm for the paper's sample; measured against 0.03-0.2 mm in docs/engine.md).
inline constexpr Real kStageSkinOfMedianRadius = 0.01;

/// [wear]: the paper's abrasion (paper §3, physics.md §9; docs/wear.md).
struct WearConfig {
    /// Archard coefficients k (m²/N), each >= 0, distinct: the isotropic stages and the tests
    /// run once per value, from the same sample, as a series of its own (OUT/k<value>/).
    /// Default: one series without wear.
    std::vector<Real> coefficients{0.0};
    /// A sphere recedes once its pending volume reaches this fraction of its ball volume,
    /// in (0, 1].
    Real batchFraction = 0.001;
    /// Steps between two wear passes, >= 1.
    int interval = 100;
    /// Steps between two passes that realise every pending volume, a multiple of interval;
    /// 0: only at the end of a test.
    std::int64_t realiseInterval = 100000;
    /// Whether platen and membrane contacts abrade the particles too.
    bool abradeWalls = false;
    /// Accuracy of each recession event's removed volume (fraction), in (0, 0.1].
    Real volumeTolerance = 0.01;
};

/// [output] of a triaxial experiment.
struct TriaxialOutputConfig {
    /// Output folder as written in the file (relative to the working directory).
    std::filesystem::path directory;
    /// Whether VTK frames of particles and walls are written at the end of every stage.
    bool vtk = true;
    /// During a test, a VTK frame every this much axial strain (fraction), > 0; std::nullopt:
    /// none (only the end frame, when vtk is on).
    std::optional<Real> vtkInterval;
    /// Steps between two checkpoints of a running shear test (SERIES/<test>/test.ckpt, from
    /// which --resume continues), >= 1.
    std::int64_t checkpointInterval = 100000;
};

/// A whole triaxial experiment file.
struct TriaxialExperimentConfig {
    /// [run].
    RunConfig run;
    /// [[material]] entries in file order; MaterialId indexes this vector.
    std::vector<MaterialConfig> materials;
    /// [particles].
    GradedParticlesConfig particles;
    /// [sample].
    SampleConfig sample;
    /// [cell].
    CellConfig cell;
    /// [[stage]] in file order: the sample goes through them one after another.
    std::vector<IsotropicStageConfig> stages;
    /// [[test]]: each starts from the checkpoint of its stage (may be empty).
    std::vector<ShearTestConfig> tests;
    /// [wear].
    WearConfig wear;
    /// [output].
    TriaxialOutputConfig output;
};

} // namespace abrade
