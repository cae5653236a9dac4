#include "abrade/lab/SamplePreparation.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/ClumpTemplateFile.hpp"
#include "abrade/lab/DepositionPacking.hpp"
#include "abrade/lab/MaterialConversion.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "abrade/lab/StageFault.hpp"
#include "abrade/lab/StateSettings.hpp"
#include "abrade/shape/ParticleShape.hpp"
#include "abrade/sim/ClumpPlacement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>
#include <thread>

namespace abrade {

namespace {

using Clock = std::chrono::steady_clock;

/// Steps between two looks at the state while a phase runs (the stats cost O(bodies)).
constexpr std::int64_t kStepsBetweenLooks = 200;
/// Gap between the deposited packing and the top platen at the start, m.
constexpr Real kPlatenGap = 2e-3;
/// The platen approaches the sample this many times faster than it compacts it.
constexpr Real kApproachFactor = 10;
/// Seconds between two progress lines.
constexpr auto kProgressEvery = std::chrono::seconds(5);

constexpr std::string_view kPreparationSection = "lab.preparation";

/// The phases of the preparation, in order.
enum Phase : std::int32_t { kDeposition = 0, kCompaction = 1, kFullFriction = 2, kDone = 3 };

/// Where the preparation is: the phase, when it began in simulated time (its time limit is
/// counted from there, so a preparation resumed with a raised sample.max_settle_time gets the
/// new limit), whether the platen has touched the sample (compaction), and the report's
/// figures of the placement.
struct PreparationState {
    std::int32_t phase = kDeposition;
    Real phaseStart = -1; ///< s; < 0: the phase has not started
    bool touching = false;
    Real mass = 0, depositedHeight = 0, wallSeconds = 0;
    std::uint64_t count = 0;
};

template <class Archive, class State> void preparationFields(Archive& a, State& p) {
    a(p.phase);
    a(p.phaseStart);
    a(p.touching);
    a(p.mass);
    a(p.depositedHeight);
    a(p.wallSeconds);
    a(p.count);
}

/// Runs the settling phases, reports progress and writes the preparation's checkpoints; each
/// phase has its own name in messages.
class PhaseRunner {
public:
    /// `settings`: what the checkpoints record as the settings of the state
    /// (lab/StateSettings.hpp).
    PhaseRunner(PreparedSample& sample, PreparationState& state,
                const PreparationCheckpoint& checkpoint, std::string settings,
                Clock::time_point start, const ProgressSink& progress)
        : m_sample(sample), m_sim(*sample.sim), m_cell(sample.cell), m_state(state),
          m_checkpoint(checkpoint), m_settings(std::move(settings)), m_start(start),
          m_progress(progress),
          m_nextCheckpoint((m_sim.stepCount() / checkpoint.interval + 1) * checkpoint.interval) {}

    /// Steps until the sample is at rest under gravity: every clump's unbalanced force below
    /// `sample.restRatio` × its weight, or the clumps' kinetic speed below `sample.restSpeed`
    /// if that is set. (The mean ratio to the mean contact force is not enough: a seated
    /// platen loads the contacts so much that a clump still falling hardly counts.)
    /// NumericalError after `sample.maxSettleTime` of simulated time. Nothing if `phase` is
    /// already done.
    void settle(Phase index, const std::string& phase, const SampleConfig& sample) {
        if (!begin(index)) return;
        inPhase(phase, [&] {
            const Real end = m_state.phaseStart + sample.maxSettleTime;
            // Clumps start a phase slow without being at rest (a deposit starts its fall from
            // rest): the speed counts once the largest clump could have fallen its own size.
            const Real speedCountsFrom = m_state.phaseStart + fallTime(m_sim, sample.gravity);
            while (true) {
                m_sim.run(kStepsBetweenLooks);
                const Real ratio = largestUnbalancedOverWeight(m_sim);
                // A pass over bodies and contacts: taken only when the speed is a criterion.
                const std::optional<Real> speed =
                    sample.restSpeed ? std::optional<Real>(kineticSpeed(m_sim)) : std::nullopt;
                const auto criterion = [&] {
                    std::string text =
                        fmt::format(", largest unbalanced {:.3g} of a weight", ratio);
                    if (speed) text += fmt::format(", kinetic speed {:.3g} m/s", *speed);
                    text += fmt::format(" (rest below {:.3g}", sample.restRatio);
                    if (speed) text += fmt::format(" or {:.3g} m/s", *sample.restSpeed);
                    return text + ")";
                };
                report(phase, criterion);
                if (ratio < sample.restRatio ||
                    (speed && m_sim.time() >= speedCountsFrom && *speed < *sample.restSpeed))
                    return finish(index);
                maybeCheckpoint();
                if (m_sim.time() > end)
                    throw NumericalError(fmt::format(
                        "sample preparation, {}: the sample did not come to rest within {:.3g} s "
                        "of simulated time{}; raise sample.max_settle_time, sample.rest_ratio "
                        "or sample.rest_speed",
                        phase, sample.maxSettleTime, criterion()));
            }
        });
    }

    /// Lowers the top platen onto the sample, then on until the sample is `height` tall or
    /// the platen carries `seatingStress`; it approaches at kApproachFactor × speed until it
    /// first touches, so a sample already shorter than `height` is still seated.
    void compact(Real height, Real speed, Real seatingStress, Real maxTime) {
        const bool fresh = m_state.phase == kCompaction && m_state.phaseStart < 0;
        if (!begin(kCompaction)) return;
        inPhase("compaction", [&] {
            const Real end = m_state.phaseStart + maxTime;
            bool& touching = m_state.touching;
            if (fresh) setCellMotion(m_sim, m_cell, -kApproachFactor * speed, {});
            while (true) {
                m_sim.run(kStepsBetweenLooks / 10);
                const Real stress = platenStresses(m_sim, m_cell).second;
                if (!touching && stress > 0) {
                    touching = true;
                    setCellMotion(m_sim, m_cell, -speed, {});
                }
                if (touching && (cellHeight(m_sim, m_cell) <= height || stress >= seatingStress))
                    break;
                report("compaction", [] { return std::string(); });
                maybeCheckpoint();
                if (m_sim.time() > end)
                    throw NumericalError(fmt::format(
                        "sample preparation, compaction: the top platen did not reach the height "
                        "{:.4g} m or the seating stress {:.4g} Pa within {:.3g} s (height "
                        "{:.4g} m)",
                        height, seatingStress, maxTime, cellHeight(m_sim, m_cell)));
            }
            setCellMotion(m_sim, m_cell, 0, {});
            finish(kCompaction);
        });
    }

    /// Writes the preparation's checkpoint (engine, cell, state) to checkpoint.file.
    void save() {
        m_state.wallSeconds = std::chrono::duration<double>(Clock::now() - m_start).count();
        CheckpointWriter writer =
            sampleCheckpoint(m_sim, m_cell, nullptr, nullptr, nullptr, m_settings);
        CheckpointSectionWriter& section = writer.section(kPreparationSection);
        auto write = [&](const auto& value) { section.write(value); };
        preparationFields(write, m_state);
        std::filesystem::create_directories(m_checkpoint.file.parent_path());
        writer.write(m_checkpoint.file);
    }

private:
    // Whether phase `index` is to run (not done yet); starts its clock when it is new.
    bool begin(Phase index) {
        if (m_state.phase > index) return false;
        if (m_state.phaseStart < 0) m_state.phaseStart = m_sim.time();
        return true;
    }
    void finish(Phase index) {
        m_state.phase = index + 1;
        m_state.phaseStart = -1;
        m_state.touching = false;
    }
    // Every checkpoint.interval steps, at a check (where a resumed preparation goes on).
    void maybeCheckpoint() {
        if (m_checkpoint.file.empty() || m_sim.stepCount() < m_nextCheckpoint) return;
        save();
        m_nextCheckpoint = (m_sim.stepCount() / m_checkpoint.interval + 1) * m_checkpoint.interval;
    }

    // A NumericalFault in a phase names it and keeps the sample for the diagnostic files.
    template <class Work> void inPhase(const std::string& phase, const Work& work) {
        runStage("sample preparation, " + phase, std::string(kSampleFolder), m_sample, work);
    }

    // The stats cost a pass over bodies and contacts: taken only when a line is printed.
    // `suffix()` ends the line with what ends the phase; it is formatted only then too.
    template <class Suffix> void report(const std::string& phase, const Suffix& suffix) {
        const auto now = Clock::now();
        if (now - m_last < kProgressEvery) return;
        m_last = now;
        const SimulationStats stats = m_sim.stats();
        m_progress(fmt::format("[sample] {}: t = {:.4f} s, step {} (dt {:.3g} s), mean unbalanced "
                               "{:.3g} of the mean contact force, kinetic {:.3g} J, height {:.4f} "
                               "m, top stress {:.3g} Pa{}",
                               phase, m_sim.time(), m_sim.stepCount(), m_sim.currentTimeStep(),
                               stats.meanUnbalancedRatio, stats.kineticEnergy,
                               cellHeight(m_sim, m_cell), platenStresses(m_sim, m_cell).second,
                               suffix()));
    }

    PreparedSample& m_sample;
    Simulation& m_sim;
    const TriaxialCell& m_cell;
    PreparationState& m_state;
    const PreparationCheckpoint& m_checkpoint;
    std::string m_settings;
    Clock::time_point m_start;
    const ProgressSink& m_progress;
    Clock::time_point m_last = Clock::now();
    std::int64_t m_nextCheckpoint;
};

/// The preparation saved in `file`, and its state; InputError if it was made with other
/// settings than `settings`.
PreparedSample resumePreparation(const std::filesystem::path& file, int threads,
                                 const std::string& settings, PreparationState& state) {
    const CheckpointReader reader(file);
    checkStateSettings(file, recordedSettings(reader), settings);
    PreparedSample sample = readSampleCheckpoint(reader, threads);
    CheckpointSectionReader section = reader.section(kPreparationSection);
    auto read = [&](auto& value) { section.read(value); };
    preparationFields(read, state);
    section.finish();
    if (!(state.phase >= kDeposition && state.phase < kDone &&
          state.count == sample.sim->bodies().size()))
        section.fail("the preparation state does not fit the saved simulation");
    return sample;
}

/// Deposits the clumps of `scales` in the cylinder and adds the cell: the simulation at the
/// start of the deposition, with the placement's figures in `state`.
PreparedSample placeClumps(const TriaxialExperimentConfig& config, const ClumpTemplate& unit,
                           const std::vector<Real>& scales, PreparationState& state,
                           const ProgressSink& progress) {
    const auto start = Clock::now();
    const GradedParticlesConfig& particles = config.particles;
    const SampleConfig& sample = config.sample;
    const Real density = config.materials[particles.material].elastic->density;
    std::vector<ClumpTemplate> shapes;
    shapes.reserve(scales.size());
    for (const Real s : scales)
        shapes.push_back(scaled(unit, s));

    // Placement draws from its own stream so that it does not shift when the scale draw
    // changes its use of random numbers.
    SeededRandom random(config.run.seed ^ 0x9E3779B97F4A7C15ull);
    const Real radius = 0.5 * sample.diameter;
    const std::vector<ClumpPose> poses = depositInCylinder(
        shapes, radius, random, DepositionOptions{.trials = sample.depositionTrials});
    progress(fmt::format("[sample] {} clumps deposited in the cylinder ({:.1f} s)", poses.size(),
                         std::chrono::duration<double>(Clock::now() - start).count()));

    PreparedSample result;
    result.sim = std::make_unique<Simulation>(runSettings(config.run));
    Simulation& sim = *result.sim;
    for (const MaterialConfig& m : config.materials)
        sim.addMaterial(toMaterial(m));
    for (std::size_t i = 0; i < shapes.size(); ++i) {
        sim.addBody(placeClump(shapes[i], density, poses[i].position, poses[i].orientation,
                               particles.material));
        state.mass += density * shapes[i].volume;
        for (const Sphere& s : shapes[i].spheres) {
            const Real top = (poses[i].position + poses[i].orientation * s.centre).z() + s.radius;
            state.depositedHeight = std::max(state.depositedHeight, top);
        }
    }
    state.count = shapes.size();
    result.cell = addTriaxialCell(sim, radius, state.depositedHeight + kPlatenGap,
                                  config.cell.membraneAround, config.cell.membraneRows,
                                  config.cell.platenMaterial, config.cell.membraneMaterial);
    progress(fmt::format("[sample] {} spheres, time step {:.3g} s, deposited height {:.4f} m",
                         sim.spheres().size(), sim.timeStep(), state.depositedHeight));

    return result;
}

} // namespace

SimulationSettings runSettings(const RunConfig& run) {
    SimulationSettings s;
    s.damping = run.damping;
    s.safetyFactor = run.safetyFactor;
    s.skin = run.skin.value_or(0);
    s.threads = run.threads ? *run.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    return s;
}

Real largestUnbalancedOverWeight(const Simulation& sim) {
    const BodyStore& b = sim.bodies();
    const Vec3 g = sim.settings().gravity;
    Real largest = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        if (b.motion[i] != Motion::Free) continue;
        const Vec3 net = b.contactForce[i] + b.appliedForce[i] + b.mass[i] * g;
        largest = std::max(largest, net.norm() / (b.mass[i] * g.norm()));
    }
    return largest;
}

Real kineticSpeed(const Simulation& sim) {
    const Real mass = std::accumulate(sim.bodies().mass.begin(), sim.bodies().mass.end(), Real(0));
    return mass > 0 ? std::sqrt(2 * sim.stats().kineticEnergy / mass) : 0;
}

Real fallTime(const Simulation& sim, Real gravity) {
    const std::vector<Real>& radii = sim.bodies().boundingRadius;
    const Real largest = radii.empty() ? 0 : *std::max_element(radii.begin(), radii.end());
    return std::sqrt(2 * 2 * largest / gravity);
}

ParticleContacts particleContacts(const Simulation& sim) {
    const ContactSet& contacts = sim.sphereContacts();
    const std::span<const BodyId> body = sim.sphereBodies();
    std::vector<std::uint64_t> pairs;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        if (contacts.output[k].overlap <= 0) continue;
        const auto a = std::uint32_t(body[contacts.first[k]]);
        const auto b = std::uint32_t(body[contacts.second[k]]);
        pairs.push_back(std::uint64_t(std::min(a, b)) << 32 | std::max(a, b));
    }
    const std::size_t touchingSpheres = pairs.size();
    std::sort(pairs.begin(), pairs.end());
    const auto distinct = std::size_t(std::unique(pairs.begin(), pairs.end()) - pairs.begin());
    ParticleContacts c;
    if (sim.bodies().size() > 0) c.coordination = 2.0 * Real(distinct) / Real(sim.bodies().size());
    if (distinct > 0) c.spherePairsPerContact = Real(touchingSpheres) / Real(distinct);
    return c;
}

Real solidVolume(const Simulation& sim) {
    const BodyStore& bodies = sim.bodies();
    Real volume = 0;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
        volume += bodies.mass[b] / sim.bodyDensity(BodyId(b));
    }
    return volume;
}

PreparedSample prepareSample(const TriaxialExperimentConfig& config, const ProgressSink& progress,
                             const PreparationCheckpoint& checkpoint) {
    if (checkpoint.interval < 1)
        throw std::invalid_argument("the preparation checkpoint interval must be >= 1");
    const auto start = Clock::now();
    const GradedParticlesConfig& particles = config.particles;
    const SampleConfig& sample = config.sample;
    const ClumpTemplate unit = loadClumpTemplate(particles.templateFile);
    const Real density = config.materials[particles.material].elastic->density;

    SampleReport report;
    report.unitSieveSize = measureShape(unit.spheres).sieveSize;
    const std::vector<Real> scales =
        particles.count
            ? drawGradingScales(particles.grading, report.unitSieveSize,
                                std::size_t(*particles.count), config.run.seed)
            : drawGradingScalesForMass(particles.grading, report.unitSieveSize, unit.volume,
                                       density, *particles.mass, config.run.seed);
    report.grading = checkGrading(particles.grading, report.unitSieveSize, scales);

    PreparationState state;
    PreparedSample result;
    const bool resumed =
        checkpoint.resume && !checkpoint.file.empty() && std::filesystem::exists(checkpoint.file);
    if (resumed) {
        result = resumePreparation(checkpoint.file, runSettings(config.run).threads,
                                   sampleSettings(config, PhaseEnd::Open), state);
        progress(fmt::format("[sample] resumed from {} (step {}, t = {:.4f} s)",
                             checkpoint.file.string(), result.sim->stepCount(),
                             result.sim->time()));
    } else {
        result = placeClumps(config, unit, scales, state, progress);
    }
    Simulation& sim = *result.sim;
    report.mass = state.mass;
    report.count = state.count;
    report.depositedHeight = state.depositedHeight;

    // Wall time counts the runs before a resume too.
    const Clock::time_point origin = start - std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(state.wallSeconds));
    PhaseRunner phases(result, state, checkpoint, sampleSettings(config, PhaseEnd::Open), origin,
                       progress);
    const Real friction = config.materials[particles.material].friction;
    if (!resumed) {
        sim.setGravity(Vec3(0, 0, -sample.gravity));
        // Undamped gravity keeps a resting clump chattering at ±α·mg, so the sample would
        // never come to rest; damped, the deposit settles exactly (docs/sample-preparation.md).
        sim.setDampGravity(true);
        sim.setFriction(particles.material, sample.depositionFriction.value_or(friction));
    }
    phases.settle(kDeposition, "deposition", sample);
    // The particles' own friction comes back once compaction is over (a resumed preparation
    // past it has it in its checkpoint).
    const bool compacted = state.phase > kCompaction;
    phases.compact(sample.height, sample.platenSpeed, sample.seatingStress, sample.maxSettleTime);
    if (!compacted) sim.setFriction(particles.material, friction);
    phases.settle(kFullFriction, "settling at full friction", sample);
    report.height = cellHeight(sim, result.cell);
    report.porosity = 1 - solidVolume(sim) / enclosedVolume(sim, result.cell);
    report.coordination = particleContacts(sim).coordination;
    report.topStress = platenStresses(sim, result.cell).second;
    report.unbalancedRatio = largestUnbalancedOverWeight(sim);
    // The triaxial stages run without gravity (physics.md §2). Without it the sample has no
    // load but what the seated platen holds, so there is no rest to wait for: the isotropic
    // stage brings it to equilibrium under the confining pressure.
    sim.setGravity(Vec3::Zero());
    sim.setDampGravity(false);
    report.simulatedTime = sim.time();
    report.steps = sim.stepCount();
    report.wallSeconds = std::chrono::duration<double>(Clock::now() - origin).count();
    result.report = report;
    if (!checkpoint.file.empty()) std::filesystem::remove(checkpoint.file);
    return result;
}

std::string formatSampleReport(const SampleReport& r, const std::string& gradingName) {
    std::string text = fmt::format(
        "# Sample\n\n"
        "| quantity | value |\n|---|---|\n"
        "| particles | {} |\n| mass | {:.3f} kg |\n| template sieve size at scale 1 | {:.4g} mm |\n"
        "| deposited height | {:.1f} mm |\n| height between platens | {:.1f} mm |\n"
        "| porosity | {:.4f} |\n| coordination number | {:.3f} |\n"
        "| top platen stress | {:.3g} Pa |\n| largest unbalanced force / weight | {:.3g} |\n"
        "| simulated time | {:.4f} s ({} steps) |\n| wall time | {:.1f} s |\n\n"
        "## Grading ({}): {}\n\n| sieve (mm) | passing (%) | limits (%) | |\n|---|---|---|---|\n",
        r.count, r.mass, r.unitSieveSize * 1e3, r.depositedHeight * 1e3, r.height * 1e3, r.porosity,
        r.coordination, r.topStress, r.unbalancedRatio, r.simulatedTime, r.steps, r.wallSeconds,
        gradingName, r.grading.ok() ? "inside the envelope" : "OUTSIDE the envelope");
    for (const SieveCheck& s : r.grading.sieves)
        text += fmt::format("| {:.1f} | {:.1f} | {:.0f}–{:.0f} | {} |\n", s.aperture * 1e3,
                            s.passing, s.minPassing, s.maxPassing, s.ok ? "ok" : "out");
    for (const BandCheck& b : r.grading.bands)
        text += fmt::format("\nBetween {:.1f} and {:.1f} mm: {:.1f}% (at least {:.0f}%) {}\n",
                            b.band.lowerAperture * 1e3, b.band.upperAperture * 1e3, b.percent,
                            b.band.minPercent, b.ok ? "ok" : "out");
    return text;
}

} // namespace abrade
