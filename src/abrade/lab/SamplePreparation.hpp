#pragma once
/// Making a graded sample of clumps in the triaxial cell: deposition, settling under gravity,
/// compaction by the top platen (docs/sample-preparation.md).

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/lab/Grading.hpp"
#include "abrade/lab/TriaxialCell.hpp"
#include "abrade/shape/ClumpTemplate.hpp"
#include "abrade/sim/Simulation.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace abrade {

/// What a prepared sample is, for the report.
struct SampleReport {
    /// Number of clumps.
    std::size_t count = 0;
    /// Total particle mass, kg.
    Real mass = 0;
    /// Sieve size of the template at scale 1, m.
    Real unitSieveSize = 0;
    /// Height of the packing placed by deposition before it settled, m.
    Real depositedHeight = 0;
    /// Distance between the platens at the end, m.
    Real height = 0;
    /// 1 − (solid volume)/(volume inside membrane and platens).
    Real porosity = 0;
    /// Mean number of clump–clump contacts per clump.
    Real coordination = 0;
    /// Axial stress on the top platen at the end, Pa.
    Real topStress = 0;
    /// Largest unbalanced force of a clump over its weight at the end (under gravity).
    Real unbalancedRatio = 0;
    /// The drawn grading against its envelope.
    GradingCheck grading;
    /// Simulated time and steps of the whole preparation.
    Real simulatedTime = 0;
    std::int64_t steps = 0;
    /// Wall-clock time of the whole preparation, s.
    double wallSeconds = 0;
};

/// A sample in its cell: the simulation (gravity off, the particles' own friction, platens
/// at rest), the ids of the cell's walls, and the report.
struct PreparedSample {
    std::unique_ptr<Simulation> sim;
    TriaxialCell cell;
    SampleReport report;
};

/// The folder of the sample's files inside an experiment's output folder.
inline constexpr std::string_view kSampleFolder = "sample";

/// Receives one line of progress text at a time (for stderr or a log).
using ProgressSink = std::function<void(const std::string&)>;

/// Where an interrupted sample preparation is saved and continued from.
struct PreparationCheckpoint {
    /// The checkpoint file; empty: none.
    std::filesystem::path file;
    /// Steps between two checkpoints, >= 1.
    std::int64_t interval = 100000;
    /// Continue from `file` when it exists.
    bool resume = false;
};

/// The SimulationSettings of an experiment's [run] section (threads: all cores when unset).
SimulationSettings runSettings(const RunConfig& run);

/// Makes the sample of `config`: loads the template, draws the scales to the grading (count
/// or mass), deposits the clumps in a cylinder of the sample's diameter (depositInCylinder),
/// adds the cell (platens and membrane, rigid while the sample is made), lets the clumps
/// settle under `sample.gravity` with `sample.depositionFriction`, lowers the top platen at
/// `sample.platenSpeed` until the sample is `sample.height` tall or the platen carries
/// `sample.seatingStress`, restores the particles' friction, switches gravity off and lets
/// the sample come to rest. Throws InputError for a bad template or grading, NumericalError
/// if a phase does not reach rest within `sample.maxSettleTime`, and a StageFault naming the
/// phase, with the sample, for a NumericalFault (lab/StageFault.hpp).
///
/// With `checkpoint.file` set, the preparation writes its state there every
/// `checkpoint.interval` steps (engine, cell and section "lab.preparation": the phase and the
/// simulated time it began; its time limit counts from there), and with `checkpoint.resume` it
/// continues from that file when there is one, bit for bit as if it had not stopped. The file is
/// removed once the sample is made.
PreparedSample prepareSample(const TriaxialExperimentConfig& config, const ProgressSink& progress,
                             const PreparationCheckpoint& checkpoint = {});

/// The largest |net force| / weight of a free body (gravity must be on): 0 when every clump
/// rests, 1 for one in free fall.
Real largestUnbalancedOverWeight(const Simulation& sim);

/// The bodies' kinetic speed √(2 E_k / M), m/s: E_k their kinetic energy (translation and
/// rotation), M their total mass; 0 without bodies.
Real kineticSpeed(const Simulation& sim);

/// √(2 D / g): the time the largest clump (D twice its bounding radius) takes to fall its own
/// size from rest under gravity g (m/s²), s.
Real fallTime(const Simulation& sim, Real gravity);

/// The particles' contacts as the touching sphere pairs make them. Walls are not counted.
struct ParticleContacts {
    /// Mean number of contacts per clump: 2 × (pairs of clumps with at least one
    /// overlapping sphere pair) / (number of bodies).
    Real coordination = 0;
    /// Overlapping sphere pairs per touching pair of clumps (1 for a single-point contact;
    /// more where two clumps touch at several members, as worn faces do).
    Real spherePairsPerContact = 0;
};
ParticleContacts particleContacts(const Simulation& sim);

/// Total volume of the particles, m³ (mass / density of each body's material).
Real solidVolume(const Simulation& sim);

/// The report as Markdown (what `abrade sample` writes to sample.md).
std::string formatSampleReport(const SampleReport& report, const std::string& gradingName);

} // namespace abrade
