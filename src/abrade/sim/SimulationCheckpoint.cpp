/// Saving and restoring the engine state (Simulation::save and Simulation::restore): one
/// list of sections, each with one list of fields run in both directions, so that what is
/// written and what is read cannot disagree. docs/checkpoint-format.md lists the sections.

#include "abrade/core/Error.hpp"
#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/sim/Simulation.hpp"

#include <fmt/format.h>

#include <string_view>
#include <type_traits>

namespace abrade {

// Structs of plain numbers (layouts pinned where they are declared) stored as their bytes.
template <> inline constexpr bool kCheckpointBytes<SphereGeometry> = true;
template <> inline constexpr bool kCheckpointBytes<SphereMotion> = true;
template <> inline constexpr bool kCheckpointBytes<ShearHistory> = true;
template <> inline constexpr bool kCheckpointBytes<ForcePartitions::Accumulator> = true;

// Tripwires for an incomplete checkpoint: a member added to one of these types changes its
// size. Add the member to the field lists below (or say there why it is derived), extend
// docs/checkpoint-format.md, bump kCheckpointVersion, then update the figure here.
static_assert(sizeof(BodyStore) == 22 * sizeof(std::vector<Real>), "BodyStore changed");
static_assert(sizeof(SphereStore) == 5 * sizeof(std::vector<Real>), "SphereStore changed");
static_assert(sizeof(ContactSet) == 11 * sizeof(std::vector<Real>), "ContactSet changed");
// MeshContactList's clearances are not saved: refill leaves them unknown (no group skipped
// until the next search), which changes the cost of the steps after a resume, not their results.
// Nor are its groups' bodies, which refill takes from the spheres'.
static_assert(sizeof(MeshContactList) == 10 * sizeof(std::vector<Real>), "MeshContactList changed");
#if defined(__GLIBCXX__) && defined(__x86_64__)
static_assert(sizeof(SimulationSettings) == 88, "SimulationSettings changed");
static_assert(sizeof(Material) == 72, "Material changed");
static_assert(sizeof(PlaneWall) == 112, "PlaneWall changed");
static_assert(sizeof(MeshWall) == 360, "MeshWall changed");
static_assert(sizeof(MeshWallContact) == 144, "MeshWallContact changed");
// Not saved: the damping-work tracking (an output choice) and its per-body scratch, the
// member boxes, measured before every search, the mesh chunks' forces and the meshes'
// largest travels, written and read within a step, and the contact members' body-frame
// centres and the active bodies' thread cuts, made by indexContacts.
static_assert(sizeof(Simulation) == 2336, "Simulation changed");
#endif

namespace {

// A contact set's history and output columns are stored as the rows they hold (ShearHistory,
// ContactOutput), each row's numbers together: the layout of the checkpoints written before
// the columns, which therefore still restore.
template <class Row, class Columns> std::vector<Row> rowsOf(const Columns& columns) {
    std::vector<Row> rows(columns.size());
    for (std::size_t k = 0; k < rows.size(); ++k)
        rows[k] = columns[k];
    return rows;
}
template <class Row, class Columns>
void fillColumns(Columns& columns, const std::vector<Row>& rows) {
    columns.assignEmpty(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k)
        columns.set(k, rows[k]);
}

// The two directions of a field list: Saving writes each field, Restoring reads it back.
struct Saving {
    CheckpointSectionWriter& out;
    template <class T> void operator()(const T& value) { out.write(value); }
    void operator()(const HistoryColumns& columns) { out.write(rowsOf<ShearHistory>(columns)); }
    void operator()(const OutputColumns& columns) { out.write(rowsOf<ContactOutput>(columns)); }
    /// The length of a list whose items follow, field by field.
    template <class T> void items(const std::vector<T>& list, std::size_t /*itemBytes*/) {
        out.write(std::uint64_t(list.size()));
    }
};

struct Restoring {
    CheckpointSectionReader& in;
    template <class T> void operator()(T& value) { in.read(value); }
    void operator()(HistoryColumns& columns) { readColumns<ShearHistory>(columns); }
    void operator()(OutputColumns& columns) { readColumns<ContactOutput>(columns); }
    template <class Row, class Columns> void readColumns(Columns& columns) {
        std::vector<Row> rows;
        in.read(rows);
        fillColumns(columns, rows);
    }
    /// itemBytes: the fewest bytes an item takes in the file, to refuse a count the rest of
    /// the section cannot hold before allocating.
    template <class T> void items(std::vector<T>& list, std::size_t itemBytes) {
        list.resize(in.readCount(itemBytes));
    }
};

// Smallest items: a string or vector is at least its u64 count.
constexpr std::size_t kMaterialBytes = 8 + 4 * 8 + 1;
constexpr std::size_t kPlaneBytes = 4 * sizeof(Vec3) + 4 + 8;
constexpr std::size_t kMeshBytes = 5 * 8 + 4 + sizeof(Vec3) + 8;

template <class A, class S> void settingsFields(A& a, S& s) {
    // Not threads: results do not depend on it, and restore() takes it as an argument. Not
    // maxStepTravel: a limit of the state check, not state (a restored run has the default).
    a(s.gravity);
    a(s.damping);
    a(s.dampGravity);
    a(s.skin);
    a(s.fixedTimeStep);
    a(s.safetyFactor);
    a(s.timeStepRecheckInterval);
}

template <class A, class M> void materialFields(A& a, M& m) {
    a(m.name);
    a(m.shearModulus);
    a(m.poisson);
    a(m.friction);
    a(m.density);
    a(m.rigid);
}

template <class A, class B> void bodyFields(A& a, B& b) {
    a(b.position);
    a(b.orientation);
    a(b.velocity);
    a(b.angularVelocity);
    a(b.angularMomentum);
    a(b.mass);
    a(b.inverseMass);
    a(b.principalInertia);
    a(b.inverseInertia);
    a(b.isLoneSphere);
    a(b.contactForce);
    a(b.contactTorque);
    a(b.appliedForce);
    a(b.appliedTorque);
    a(b.motion);
    a(b.firstSphere);
    a(b.sphereCount);
    a(b.memberReach);
    a(b.boundingRadius);
    a(b.positionAtBuild);
    a(b.orientationAtBuild);
    a(b.reshapeSinceBuild);
}

template <class A, class S> void sphereFields(A& a, S& s) {
    a(s.geometry);
    a(s.motion);
    a(s.body);
    a(s.material);
    a(s.localPosition);
}

template <class A, class P> void planeFields(A& a, P& p) {
    a(p.point);
    a(p.normal);
    a(p.material);
    a(p.velocity);
    a(p.force);
    a(p.travelSinceBuild);
}

template <class A, class W> void meshFields(A& a, W& w) {
    // The topology is a function of the triangles: restore() builds it again.
    a(w.mesh.vertices);
    a(w.mesh.triangles);
    a(w.material);
    a(w.vertexVelocities);
    a(w.vertexForces);
    a(w.force);
    a(w.verticesAtBuild);
    a(w.displacementSinceBuild);
}

template <class A, class C> void contactSetFields(A& a, C& c) {
    // first and second are the halves of the keys: restore() splits them again.
    a(c.keys);
    a(c.history);
    a(c.output);
}

/// The mesh contact list as plain arrays: its state is private to MeshContactList, so it is
/// read through its accessors and refilled through the calls a build and a step make.
struct MeshContactArrays {
    std::vector<std::uint64_t> keys;              ///< per group
    std::vector<std::int32_t> candidateCount;     ///< per group
    std::vector<std::int32_t> candidates;         ///< of every group, in group order
    std::vector<std::int32_t> contactCount;       ///< per group, this step
    std::vector<Vec3> normal, barycentric, force; ///< per contact, in group order
    std::vector<ShearHistory> history;
    std::vector<ContactOutput> output;
    std::vector<std::int32_t> triangle;
    std::vector<MeshContactList::Accumulator> load; ///< per group
};

template <class A, class M> void meshContactFields(A& a, M& m) {
    a(m.keys);
    a(m.candidateCount);
    a(m.candidates);
    a(m.contactCount);
    a(m.normal);
    a(m.barycentric);
    a(m.force);
    a(m.history);
    a(m.output);
    a(m.triangle);
    a(m.load);
}

MeshContactArrays arraysOf(const MeshContactList& list) {
    MeshContactArrays m;
    for (std::int32_t g = 0; g < list.groupCount(); ++g) {
        m.keys.push_back(list.groupKeys()[std::size_t(g)]);
        const std::span<const std::int32_t> candidates = list.candidates(g);
        m.candidateCount.push_back(std::int32_t(candidates.size()));
        m.candidates.insert(m.candidates.end(), candidates.begin(), candidates.end());
        m.contactCount.push_back(std::int32_t(list.contacts(g).size()));
        for (const MeshWallContact& c : list.contacts(g)) {
            m.normal.push_back(c.normal);
            m.barycentric.push_back(c.barycentric);
            m.force.push_back(c.force);
            m.history.push_back(c.history);
            m.output.push_back(c.output);
            m.triangle.push_back(c.triangle);
        }
        m.load.push_back(list.load(g));
    }
    return m;
}

/// Refills a list that has had no build yet (so rebuild carries nothing into it). The
/// groups and candidates come out as the build made them (rebuild of the same sorted
/// candidates); the contacts and loads as the last step left them (the calls that step made,
/// in group order), and the rest is scratch the next step overwrites before reading.
void refill(MeshContactList& list, const MeshContactArrays& m,
            std::span<const BodyId> sphereBodies) {
    std::vector<MeshCandidate> sorted;
    std::size_t next = 0;
    for (std::size_t g = 0; g < m.keys.size(); ++g)
        for (std::int32_t k = 0; k < m.candidateCount[g]; ++k)
            sorted.push_back({m.keys[g], m.candidates[next++]});
    list.rebuild(sorted, sphereBodies);
    next = 0;
    for (std::size_t g = 0; g < m.keys.size(); ++g) {
        for (std::int32_t k = 0; k < m.contactCount[g]; ++k, ++next)
            list.appendContact(std::int32_t(g),
                               MeshWallContact{m.normal[next], m.barycentric[next], m.force[next],
                                               m.history[next], m.output[next], m.triangle[next]});
        list.closeGroup(std::int32_t(g), m.load[g]);
    }
}

/// Whether every array a field list visits has n elements.
struct SameLength {
    std::size_t n;
    bool ok = true;
    template <class T> void operator()(const std::vector<T>& v) { ok = ok && v.size() == n; }
    // Columns restored from rows all have the rows' count.
    void operator()(const HistoryColumns& c) { ok = ok && c.size() == n; }
    void operator()(const OutputColumns& c) { ok = ok && c.size() == n; }
};

/// Whether `counts` are all >= 0 and add up to `total`.
bool addUpTo(const std::vector<std::int32_t>& counts, std::size_t total) {
    std::int64_t s = 0;
    for (std::int32_t c : counts) {
        if (c < 0) return false;
        s += c;
    }
    return std::size_t(s) == total;
}

} // namespace

/// The sections of the engine state and the checks a restored state must pass. A friend of
/// Simulation: the field lists reach its private members.
struct SimulationCheckpoint {
    /// Calls visit(name, fields) for every section in file order; fields(archive) runs the
    /// archive over that section's members of `sim` (const when saving). The mesh contact
    /// list goes through `meshArrays`, filled before saving, consumed after restoring.
    template <class Sim, class Arrays, class Visit>
    static void sections(Sim& sim, Arrays& meshArrays, Visit&& visit) {
        visit("sim.settings", [&](auto& a) { settingsFields(a, sim.m_settings); });
        visit("sim.materials", [&](auto& a) {
            a.items(sim.m_materials, kMaterialBytes);
            for (auto& m : sim.m_materials)
                materialFields(a, m);
            a(sim.m_pairParams);
            a(sim.m_uniformSphereMaterial);
        });
        visit("sim.bodies", [&](auto& a) { bodyFields(a, sim.m_bodies); });
        visit("sim.spheres", [&](auto& a) { sphereFields(a, sim.m_spheres); });
        visit("sim.planes", [&](auto& a) {
            a.items(sim.m_planes, kPlaneBytes);
            for (auto& p : sim.m_planes)
                planeFields(a, p);
        });
        visit("sim.meshes", [&](auto& a) {
            a.items(sim.m_meshes, kMeshBytes);
            for (auto& w : sim.m_meshes)
                meshFields(a, w);
        });
        visit("sim.contacts", [&](auto& a) {
            contactSetFields(a, sim.m_sphereContacts);
            contactSetFields(a, sim.m_wallContacts);
            a(sim.m_droppedWork);
        });
        visit("sim.mesh-contacts", [&](auto& a) { meshContactFields(a, meshArrays); });
        // The rest is derived from the above by indexContacts() and the rebuilds in
        // restore(), or is scratch that a build or a step overwrites before reading it
        // (grid, bound arrays, partition buffers, wall loads), or the count of this
        // process's fast-body rebuilds (a statistic).
        visit("sim.clock", [&](auto& a) {
            a(sim.m_dt);
            a(sim.m_time);
            a(sim.m_stepCount);
            a(sim.m_buildCount);
            a(sim.m_prepared);
            a(sim.m_bodiesReshaped);
            a(sim.m_spheresStale);
        });
    }

    /// Throws InputError naming the file and section if the restored state does not hold
    /// together (array lengths, ids in range, keys sorted): only a file assembled by hand
    /// passes the checksum and fails here, but it must not be read out of bounds.
    static void check(const Simulation& sim, const MeshContactArrays& mesh,
                      const CheckpointReader& file);
};

void SimulationCheckpoint::check(const Simulation& sim, const MeshContactArrays& mesh,
                                 const CheckpointReader& file) {
    auto require = [&](bool ok, std::string_view section, std::string_view what) {
        if (!ok) file.section(section).fail(what);
    };
    const SimulationSettings& settings = sim.m_settings;
    require(settings.damping >= 0 && settings.damping < 1, "sim.settings",
            "damping outside [0, 1)");
    require(settings.timeStepRecheckInterval >= 1, "sim.settings",
            "time-step recheck interval below 1");

    const std::size_t nMaterials = sim.m_materials.size();
    auto isMaterial = [&](MaterialId m) { return m >= 0 && std::size_t(m) < nMaterials; };
    require(sim.m_pairParams.size() == nMaterials * nMaterials, "sim.materials",
            "the pair table is not materials × materials");
    require(sim.m_uniformSphereMaterial == -1 || isMaterial(sim.m_uniformSphereMaterial),
            "sim.materials", "unknown uniform sphere material");

    const BodyStore& b = sim.m_bodies;
    const SphereStore& s = sim.m_spheres;
    SameLength bodies{b.size()}, spheres{s.size()};
    bodyFields(bodies, b);
    sphereFields(spheres, s);
    require(bodies.ok, "sim.bodies", "arrays of different lengths");
    require(spheres.ok, "sim.spheres", "arrays of different lengths");
    std::size_t members = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        // Messages are formatted only on failure: these loops run over every body and sphere.
        if (!(b.motion[i] <= Motion::Prescribed && b.isLoneSphere[i] <= 1))
            require(false, "sim.bodies", fmt::format("body {}: unknown motion or lone flag", i));
        if (!(std::size_t(b.firstSphere[i]) == members && b.sphereCount[i] >= 1 &&
              std::size_t(b.sphereCount[i]) <= s.size() - members))
            require(false, "sim.bodies", fmt::format("body {}: member spheres out of range", i));
        for (std::size_t m = members; m < members + std::size_t(b.sphereCount[i]); ++m)
            if (!(std::size_t(s.body[m]) == i && isMaterial(s.material[m])))
                require(false, "sim.spheres",
                        fmt::format("sphere {}: wrong body or unknown material", m));
        members += std::size_t(b.sphereCount[i]);
    }
    require(members == s.size(), "sim.spheres", "spheres that belong to no body");

    for (const PlaneWall& p : sim.m_planes)
        require(isMaterial(p.material), "sim.planes", "unknown material");
    for (const MeshWall& w : sim.m_meshes) {
        const std::size_t n = w.mesh.vertices.size();
        require(isMaterial(w.material) && w.vertexVelocities.size() == n &&
                    w.vertexForces.size() == n && w.verticesAtBuild.size() == n,
                "sim.meshes", "unknown material or vertex arrays of different lengths");
    }

    auto keysValid = [&](const ContactSet& set, std::size_t nSecond, bool ordered) {
        SameLength same{set.keys.size()};
        contactSetFields(same, set);
        for (std::size_t k = 0; same.ok && k < set.size(); ++k) {
            const std::int64_t first = keyFirst(set.keys[k]), second = keySecond(set.keys[k]);
            same.ok = (k == 0 || set.keys[k - 1] < set.keys[k]) && first >= 0 &&
                      std::size_t(first) < s.size() && second >= 0 &&
                      std::size_t(second) < nSecond && (!ordered || first < second);
        }
        return same.ok;
    };
    require(keysValid(sim.m_sphereContacts, s.size(), true) &&
                keysValid(sim.m_wallContacts, sim.m_planes.size(), false),
            "sim.contacts", "keys unsorted, out of range, or arrays of different lengths");
    require(sim.m_droppedWork.size() <= s.size(), "sim.contacts",
            "dropped frictional work for more spheres than there are");

    const std::size_t groups = mesh.keys.size(), contacts = mesh.normal.size();
    bool ok = mesh.candidateCount.size() == groups && mesh.contactCount.size() == groups &&
              mesh.load.size() == groups && addUpTo(mesh.candidateCount, mesh.candidates.size()) &&
              addUpTo(mesh.contactCount, contacts) && mesh.barycentric.size() == contacts &&
              mesh.force.size() == contacts && mesh.history.size() == contacts &&
              mesh.output.size() == contacts && mesh.triangle.size() == contacts;
    std::size_t candidate = 0, contact = 0;
    for (std::size_t g = 0; ok && g < groups; ++g) {
        const std::int64_t sphere = keyFirst(mesh.keys[g]), wall = keySecond(mesh.keys[g]);
        ok = (g == 0 || mesh.keys[g - 1] < mesh.keys[g]) && sphere >= 0 &&
             std::size_t(sphere) < s.size() && wall >= 0 &&
             std::size_t(wall) < sim.m_meshes.size() && mesh.candidateCount[g] >= 1;
        if (!ok) break;
        const std::size_t triangles = sim.m_meshes[std::size_t(wall)].mesh.triangles.size();
        auto isTriangle = [&](std::int32_t t) { return t >= 0 && std::size_t(t) < triangles; };
        for (std::int32_t k = 0; ok && k < mesh.candidateCount[g]; ++k, ++candidate)
            ok = isTriangle(mesh.candidates[candidate]) &&
                 (k == 0 || mesh.candidates[candidate - 1] < mesh.candidates[candidate]);
        for (std::int32_t k = 0; ok && k < mesh.contactCount[g]; ++k, ++contact)
            ok = isTriangle(mesh.triangle[contact]);
    }
    require(ok, "sim.mesh-contacts",
            "groups unsorted, ids out of range, or arrays of different lengths");
}

void Simulation::save(CheckpointWriter& checkpoint) const {
    const MeshContactArrays meshArrays = arraysOf(m_meshContacts);
    SimulationCheckpoint::sections(*this, meshArrays, [&](std::string_view name, auto&& fields) {
        Saving archive{checkpoint.section(name)};
        fields(archive);
    });
}

Simulation Simulation::restore(const CheckpointReader& checkpoint, int threads) {
    SimulationSettings start;
    start.threads = threads; // checked by the constructor; the rest is read below
    Simulation sim(start);
    MeshContactArrays meshArrays;
    SimulationCheckpoint::sections(sim, meshArrays, [&](std::string_view name, auto&& fields) {
        CheckpointSectionReader section = checkpoint.section(name);
        Restoring archive{section};
        fields(archive);
        section.finish();
    });
    SimulationCheckpoint::check(sim, meshArrays, checkpoint);

    for (MeshWall& wall : sim.m_meshes) {
        try {
            wall.topology = MeshTopology(wall.mesh);
        } catch (const InputError& error) {
            checkpoint.section("sim.meshes").fail(error.what());
        }
        wall.squaredTravelSinceBuild.resize(wall.mesh.vertices.size());
        for (std::size_t v = 0; v < wall.mesh.vertices.size(); ++v)
            wall.squaredTravelSinceBuild[v] =
                (wall.mesh.vertices[v] - wall.verticesAtBuild[v]).squaredNorm();
    }
    // A set rebuilt from its own keys carries every history and output (a sorted merge with
    // itself) and splits the keys into first and second, as the build did.
    for (ContactSet* set : {&sim.m_sphereContacts, &sim.m_wallContacts})
        set->rebuild(std::vector<std::uint64_t>(set->keys));
    refill(sim.m_meshContacts, meshArrays, sim.m_spheres.body);
    sim.indexContacts();
    sim.measureTravelSinceSearch(); // as the Verlet test at the end of the saved step did
    return sim;
}

} // namespace abrade
