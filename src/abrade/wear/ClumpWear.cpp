#include "abrade/wear/ClumpWear.hpp"

#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/wear/RemovedRegion.hpp"

#include <cmath>
#include <exception>
#include <numbers>
#include <stdexcept>

namespace abrade {

namespace {

constexpr std::string_view kWearSection = "lab.wear";

Real ballVolume(Real radius) {
    return (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
}

/// A body's mass properties in its own (principal, centroidal) frame.
MassProperties bodyFrameProperties(const Simulation& sim, BodyId body) {
    const BodyStore& b = sim.bodies();
    MassProperties props;
    props.mass = b.mass[std::size_t(body)];
    props.volume = props.mass / sim.bodyDensity(body);
    props.centroid = Vec3::Zero();
    props.inertia = b.principalInertia[std::size_t(body)].asDiagonal();
    props.principalMoments = b.principalInertia[std::size_t(body)];
    props.principalAxes = Mat3::Identity();
    props.voxelSize = 0;
    return props;
}

} // namespace

/// One body's outcome of a wear pass: its members, pending volumes, worn volumes and merge
/// targets (all indexed by member, in the body frame the pass started from) and what changed.
struct ClumpWear::BodyChange {
    BodyId body = -1;
    std::vector<Sphere> members;
    std::vector<Real> pending;
    std::vector<Real> worn;
    std::vector<std::int32_t> mergedInto; ///< member index, or −1
    MassProperties props{};
    bool reshaped = false;
    Real removed = 0, unrealised = 0;
    std::int64_t events = 0, merges = 0;
};

ClumpWear::ClumpWear(Simulation& sim, const WearSettings& settings) : ClumpWear(sim, settings, 0) {
    m_work.assign(m_pending.size(), 0);
    sim.consumeFrictionalWork(m_work);
}

ClumpWear::ClumpWear(const Simulation& sim, const WearSettings& settings, int)
    : m_settings(settings) {
    if (!(settings.coefficient >= 0) || !std::isfinite(settings.coefficient))
        throw std::invalid_argument("wear coefficient must be finite and >= 0");
    if (!(settings.batchFraction > 0 && settings.batchFraction <= 1))
        throw std::invalid_argument("wear batch fraction must be in (0, 1]");
    if (settings.interval < 1) throw std::invalid_argument("wear interval must be >= 1");
    if (settings.realiseInterval < 0 || settings.realiseInterval % settings.interval != 0)
        throw std::invalid_argument(
            "wear realise interval must be >= 0 and a multiple of the wear interval");
    const std::size_t spheres = sim.sphereBodies().size(), bodies = sim.bodies().size();
    m_pending.assign(spheres, 0);
    m_wornVolume.assign(spheres, 0);
    m_mergedInto.assign(spheres, -1);
    m_initialMass = sim.bodies().mass;
    m_bodyEvents.assign(bodies, 0);
    for (Real m : m_initialMass)
        m_initialTotalMass += m;
}

bool ClumpWear::isDue(Real pending, Real radius, bool everything) const {
    if (!(pending > 0)) return false;
    return everything || pending >= m_settings.batchFraction * ballVolume(radius);
}

void ClumpWear::afterStep(Simulation& sim) {
    if (!active()) return;
    if (m_settings.abradeWalls) gatherWallWork(sim);
    if (sim.stepCount() % m_settings.interval != 0) return;
    wearPass(sim, false);
}

bool ClumpWear::realisesAt(BodyId body, std::int64_t step) const {
    const std::int64_t every = m_settings.realiseInterval;
    if (every <= 0) return false;
    const std::int64_t passes = every / m_settings.interval;
    return (step / m_settings.interval + std::int64_t(body)) % passes == 0;
}

void ClumpWear::flush(Simulation& sim) {
    if (active()) wearPass(sim, true);
}

void ClumpWear::gatherWallWork(const Simulation& sim) {
    // Wall contacts hold no persistent work counter for the wear model (mesh contacts are
    // re-made every step), so their Archard volume is taken from each step's outputs.
    const Real k = m_settings.coefficient;
    const auto materials = sim.sphereMaterials();
    auto add = [&](SphereId s, MaterialId wall, const ContactOutput& out) {
        if (!(out.sliding > 0)) return;
        const Real volume =
            0.5 * k * sim.pairFriction(wall, materials[std::size_t(s)]) * out.normalForce *
            out.sliding;
        m_pending[std::size_t(s)] += volume;
        m_totals.requested += volume;
    };
    const ContactSet& planes = sim.wallContacts();
    for (std::size_t c = 0; c < planes.size(); ++c)
        add(planes.first[c], sim.planes()[std::size_t(planes.second[c])].material,
            planes.output[c]);
    const MeshContactList& mesh = sim.meshContacts();
    for (std::int32_t g = 0; g < mesh.groupCount(); ++g)
        for (const MeshWallContact& c : mesh.contacts(g))
            add(mesh.sphere(g), sim.meshes()[std::size_t(mesh.mesh(g))].material, c.output);
}

ClumpWear::BodyChange ClumpWear::wearBody(const Simulation& sim, const SphereStore& spheres,
                                          BodyId body, bool everything) const {
    const BodyStore& b = sim.bodies();
    const SphereId first = b.firstSphere[std::size_t(body)];
    const std::size_t count = std::size_t(b.sphereCount[std::size_t(body)]);
    const Real density = sim.bodyDensity(body);
    BodyChange change;
    change.body = body;
    change.props = bodyFrameProperties(sim, body);
    change.worn.assign(count, 0);
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t s = std::size_t(first) + k;
        change.members.push_back(Sphere{spheres.localPosition[s], spheres.geometry[s].radius});
        change.pending.push_back(m_pending[s]);
        const std::int32_t target = m_mergedInto[s];
        change.mergedInto.push_back(target < 0 ? -1 : target - first);
    }
    // Volume owed by a merged member (work of its old contacts, counted after it merged)
    // goes on to the live member it merged into.
    for (std::size_t k = 0; k < count; ++k) {
        if (change.members[k].radius > 0 || change.pending[k] == 0) continue;
        std::size_t t = std::size_t(change.mergedInto[k]);
        for (std::size_t hops = 0; change.members[t].radius == 0; ++hops) {
            if (hops == count) throw std::logic_error("wear: merge targets form a cycle");
            t = std::size_t(change.mergedInto[t]);
        }
        change.pending[t] += change.pending[k];
        change.pending[k] = 0;
    }
    std::vector<Sphere> live;
    std::vector<std::size_t> liveIndex;
    for (std::size_t k = 0; k < count; ++k) {
        if (change.members[k].radius == 0 ||
            !isDue(change.pending[k], change.members[k].radius, everything))
            continue;
        live.clear();
        liveIndex.clear();
        int index = -1;
        for (std::size_t j = 0; j < count; ++j) {
            if (change.members[j].radius == 0) continue;
            if (j == k) index = int(live.size());
            live.push_back(change.members[j]);
            liveIndex.push_back(j);
        }
        const Real volume = change.pending[k];
        const RecessionResult r = recedeSphere(live, index, volume, m_settings.recession);
        change.pending[k] = 0;
        if (r.merged && live.size() == 1) {
            // A body's last sphere is never worn away: the volume is recorded as unrealised.
            change.unrealised += volume;
            continue;
        }
        change.props = withRegionRemoved(change.props, r.region, density);
        change.removed += r.region.volume;
        change.worn[k] += r.region.volume;
        ++change.events;
        change.reshaped = true;
        if (r.merged) {
            const std::size_t parent = liveIndex[std::size_t(r.parent)];
            change.members[k] = Sphere{change.members[parent].centre, 0};
            change.mergedInto[k] = std::int32_t(parent);
            change.pending[parent] += r.leftoverVolume;
            ++change.merges;
        } else {
            change.members[k] = r.sphere;
        }
    }
    return change;
}

void ClumpWear::wearPass(Simulation& sim, bool everything) {
    const std::size_t nSpheres = m_pending.size();
    if (sim.sphereBodies().size() != nSpheres || sim.bodies().size() != m_initialMass.size())
        throw std::logic_error("ClumpWear used with a simulation it was not made for");
    m_work.assign(nSpheres, 0);
    sim.consumeFrictionalWork(m_work);
    const Real k = m_settings.coefficient;
    for (std::size_t s = 0; s < nSpheres; ++s) {
        if (m_work[s] == 0) continue;
        const Real volume = k * m_work[s];
        m_pending[s] += volume;
        m_totals.requested += volume;
    }
    // The bodies with something to realise, in id order.
    const BodyStore& b = sim.bodies();
    const SphereStore& spheres = sim.spheres();
    std::vector<BodyId> due;
    const std::int64_t step = sim.stepCount();
    for (std::size_t i = 0; i < b.size(); ++i) {
        const bool all = everything || realisesAt(BodyId(i), step);
        const std::size_t first = std::size_t(b.firstSphere[i]);
        for (std::size_t s = first; s < first + std::size_t(b.sphereCount[i]); ++s) {
            const Real r = spheres.geometry[s].radius;
            if ((r == 0 && m_pending[s] > 0) || isDue(m_pending[s], r, all)) {
                due.push_back(BodyId(i));
                break;
            }
        }
    }
    // Bodies wear independently (recedeSphere is thread-safe); the results are applied in
    // id order, so they do not depend on the number of threads.
    std::vector<BodyChange> changes(due.size());
    std::vector<std::exception_ptr> errors(due.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(sim.settings().threads)
    for (std::size_t i = 0; i < due.size(); ++i) {
        try {
            changes[i] = wearBody(sim, spheres, due[i], everything || realisesAt(due[i], step));
        } catch (...) {
            errors[i] = std::current_exception();
        }
    }
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    for (const BodyChange& c : changes) {
        const std::size_t first = std::size_t(b.firstSphere[std::size_t(c.body)]);
        for (std::size_t m = 0; m < c.members.size(); ++m) {
            m_pending[first + m] = c.pending[m];
            m_wornVolume[first + m] += c.worn[m];
            m_mergedInto[first + m] =
                c.mergedInto[m] < 0 ? -1 : std::int32_t(first) + c.mergedInto[m];
        }
        m_totals.removed += c.removed;
        m_totals.unrealised += c.unrealised;
        m_totals.events += c.events;
        m_totals.merges += c.merges;
        m_bodyEvents[std::size_t(c.body)] += c.events;
        if (c.reshaped) sim.reshapeBody(c.body, c.members, c.props);
    }
}

Real ClumpWear::pendingMassPercent(const Simulation& sim) const {
    const auto bodies = sim.sphereBodies();
    Real mass = 0;
    for (std::size_t s = 0; s < m_pending.size(); ++s)
        if (m_pending[s] != 0) mass += m_pending[s] * sim.bodyDensity(bodies[s]);
    return 100 * mass / m_initialTotalMass;
}

Real ClumpWear::massLostPercent(const Simulation& sim) const {
    Real mass = 0;
    for (Real m : sim.bodies().mass)
        mass += m;
    return 100 * (m_initialTotalMass - mass) / m_initialTotalMass + pendingMassPercent(sim);
}

WearTotals ClumpWear::totals() const {
    WearTotals t = m_totals;
    t.pending = 0;
    for (Real p : m_pending)
        t.pending += p;
    return t;
}

void ClumpWear::save(CheckpointWriter& checkpoint) const {
    CheckpointSectionWriter& s = checkpoint.section(kWearSection);
    s.write(m_pending);
    s.write(m_wornVolume);
    s.write(m_mergedInto);
    s.write(m_initialMass);
    s.write(m_bodyEvents);
    s.write(m_totals.requested);
    s.write(m_totals.removed);
    s.write(m_totals.unrealised);
    s.write(m_totals.events);
    s.write(m_totals.merges);
}

ClumpWear ClumpWear::restore(const CheckpointReader& checkpoint, const Simulation& sim,
                             const WearSettings& settings) {
    ClumpWear wear(sim, settings, 0);
    CheckpointSectionReader s = checkpoint.section(kWearSection);
    s.read(wear.m_pending);
    s.read(wear.m_wornVolume);
    s.read(wear.m_mergedInto);
    s.read(wear.m_initialMass);
    s.read(wear.m_bodyEvents);
    s.read(wear.m_totals.requested);
    s.read(wear.m_totals.removed);
    s.read(wear.m_totals.unrealised);
    s.read(wear.m_totals.events);
    s.read(wear.m_totals.merges);
    s.finish();
    const std::size_t spheres = sim.sphereBodies().size(), bodies = sim.bodies().size();
    bool fits = wear.m_pending.size() == spheres && wear.m_wornVolume.size() == spheres &&
                wear.m_mergedInto.size() == spheres && wear.m_initialMass.size() == bodies &&
                wear.m_bodyEvents.size() == bodies;
    // A merge target is a live member of the same body.
    for (std::size_t i = 0; fits && i < spheres; ++i) {
        const std::int32_t t = wear.m_mergedInto[i];
        fits = t < 0 || (std::size_t(t) < spheres &&
                         sim.sphereBodies()[std::size_t(t)] == sim.sphereBodies()[i] &&
                         std::size_t(t) != i);
    }
    if (!fits) s.fail("the wear state does not fit the saved simulation");
    wear.m_initialTotalMass = 0;
    for (Real m : wear.m_initialMass)
        wear.m_initialTotalMass += m;
    return wear;
}

} // namespace abrade
