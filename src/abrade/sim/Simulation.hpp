#pragma once
/// The simulation: owns the stores, the walls and the contact sets, and advances them
/// one time step at a time (step() reads as the list of stages of DESIGN.md).

#include "abrade/contact/BodyGrid.hpp"
#include "abrade/contact/ContactSet.hpp"
#include "abrade/contact/ForcePartitions.hpp"
#include "abrade/contact/MeshContactList.hpp"
#include "abrade/contact/MeshWall.hpp"
#include "abrade/contact/PlaneWall.hpp"
#include "abrade/core/LargestTwo.hpp"
#include "abrade/law/Material.hpp"
#include "abrade/shape/Sphere.hpp"
#include "abrade/shape/TriangleMesh.hpp"
#include "abrade/shape/UnionMassProperties.hpp"
#include "abrade/sim/SimulationSettings.hpp"
#include "abrade/state/BodyStore.hpp"
#include "abrade/state/SphereStore.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace abrade {

class TriangleGrid;

/// Everything needed to add a rigid body; mass properties come from shape/ (voxels).
struct BodyDescription {
    std::vector<Sphere> members;          ///< body frame, origin at the centroid
    Real mass = 0;                        ///< kg
    Vec3 principalInertia = Vec3::Zero(); ///< kg m², body axes
    Vec3 position = Vec3::Zero();         ///< centroid, world
    Quat orientation = Quat::Identity();  ///< body → world
    Vec3 velocity = Vec3::Zero();
    Vec3 angularVelocity = Vec3::Zero(); ///< world frame
    MaterialId material = 0;
};

/// Index of a plane wall.
using PlaneId = std::int32_t;

class CheckpointWriter;
class CheckpointReader;

class Simulation {
public:
    explicit Simulation(const SimulationSettings& settings);

    /// Adds a material; walls and bodies refer to it by the returned id.
    MaterialId addMaterial(const Material& material);
    /// Changes the friction coefficient of a material (e.g. reduced friction while a sample
    /// settles); the pair table is re-mixed, contact histories are kept and capped by the new
    /// value at the next step. Throws std::invalid_argument for a bad id or value.
    void setFriction(MaterialId material, Real friction);
    /// Changes the gravitational acceleration, m/s² (gravity on while a sample settles, off
    /// in the triaxial stages: physics.md §2).
    void setGravity(const Vec3& gravity);
    /// Sets SimulationSettings::dampGravity (sample preparation damps gravity so that the
    /// deposited sample can come to rest).
    void setDampGravity(bool damped);
    /// Turns on or off the measurement of the energy the local damping removes each step
    /// (dampingWorkOfLastStep); off by default, where it costs a test per body. An output
    /// choice, not state: a restored simulation has it off.
    void trackDampingWork(bool on);
    /// The energy the local damping took from the free bodies in the last step, J: each
    /// degree of freedom's damping load against the mean of its velocities before and after
    /// the kick, times Δt (≥ 0 but where a velocity changes sign within the step); 0 when not
    /// tracked. Summed in body order, so it does not depend on the number of threads.
    Real dampingWorkOfLastStep() const;
    /// Sets the Verlet skin, m (SimulationSettings::skin), and rebuilds the contact list with it
    /// (the time step is kept). Throws std::invalid_argument unless skin > 0 and finite.
    void setSkin(Real skin);
    /// Sets the fraction of the critical step used (SimulationSettings::safetyFactor) and, once
    /// the first step has estimated it, takes the automatic step again with a new one (the
    /// factor in use changes nothing, so a restored state keeps its step). Throws
    /// std::invalid_argument unless 0 < factor <= 1.
    void setSafetyFactor(Real factor);
    /// The median radius of the spheres (those of radius > 0), m; 0 without any.
    Real medianSphereRadius() const;
    /// Adds a rigid body (a clump of member spheres) and returns its id.
    BodyId addBody(const BodyDescription& body);
    /// Adds a lone sphere body of the material's density.
    BodyId addSphere(const Vec3& centre, Real radius, MaterialId material,
                     const Vec3& velocity = Vec3::Zero());
    /// Adds an infinite plane wall (particles on the side the normal points to).
    PlaneId addPlane(const Vec3& point, const Vec3& normal, MaterialId material);
    /// Adds a triangulated wall (two-sided, vertices at rest) and returns its id; the
    /// simulation owns the mesh from then on. Throws InputError for a malformed mesh (see
    /// MeshTopology), std::invalid_argument for an unknown material, no triangles or a
    /// non-finite vertex.
    MeshId addMesh(TriangleMesh mesh, MaterialId material);

    /// Sets how a body moves; for Prescribed, it moves at (velocity, angularVelocity).
    void setMotion(BodyId body, Motion motion, const Vec3& velocity = Vec3::Zero(),
                   const Vec3& angularVelocity = Vec3::Zero());
    /// Sets a constant external force and torque on a body (damped like contact forces).
    void setAppliedLoad(BodyId body, const Vec3& force, const Vec3& torque = Vec3::Zero());
    /// Sets the translation velocity of a plane wall.
    void setPlaneVelocity(PlaneId plane, const Vec3& velocity);
    /// Sets the velocity of every vertex of a mesh wall (m/s, in vertex order, one per
    /// vertex); each step moves vertex v by velocities[v]·Δt. Kept until set again.
    void setMeshVertexVelocities(MeshId mesh, std::span<const Vec3> velocities);
    /// The vertex velocities of a mesh wall to write in place, as setMeshVertexVelocities
    /// would copy them, for a servo that sets every vertex each step (in its own threads,
    /// without a copy). Valid until a mesh is added.
    std::span<Vec3> meshVertexVelocitiesToSet(MeshId mesh);

    /// Adds to perSphere[s] (one entry per sphere) the frictional work W = Σ μ F_n S done at
    /// the sphere–sphere contacts of sphere s since the last call, J: half of each contact's
    /// work goes to each of its two spheres (paper Eq. 2, the wear model's share rule). The
    /// work of contacts dropped from the list since then is included; the counters restart
    /// at zero. Contacts with walls are not counted. Throws std::invalid_argument if perSphere
    /// has the wrong size.
    void consumeFrictionalWork(std::span<Real> perSphere);
    /// Gives a clump new member spheres and mass properties after wear (wear/ClumpWear):
    /// `members` are the body's spheres in order, in its current body frame (a radius of 0
    /// takes the sphere out of every contact: a member merged into its parent), and `props`
    /// their union's mass properties in that frame. The body frame moves to the new centroid
    /// and principal axes; the other members keep their world positions, the body keeps the
    /// velocity of its material points and its angular velocity (the worn dust takes its own
    /// momentum away), and its angular momentum follows from the new inertia. The contact
    /// list is kept, the member's move counted against the skin (it is rebuilt before the
    /// next forces if that uses the skin up or a member merged); the new mass enters the time
    /// step at its next periodic estimate. Throws std::invalid_argument for a bad id, a wrong
    /// member count, a negative or non-finite radius, no member left, or a non-positive mass or
    /// inertia.
    void reshapeBody(BodyId body, std::span<const Sphere> members, const MassProperties& props);

    /// Advances the state by one time step.
    void step();
    /// Advances by n steps.
    void run(std::int64_t steps);

    Real time() const { return m_time; }
    std::int64_t stepCount() const { return m_stepCount; }
    /// The time step in use (s); estimated on the first step when automatic.
    Real timeStep();
    /// The time step of the last step taken (s); 0 before the first.
    Real currentTimeStep() const { return m_dt; }
    /// The critical time step estimate of the current state (before the safety factor), s.
    Real criticalTimeStep() const;
    /// Current whole-simulation figures.
    SimulationStats stats() const;

    const BodyStore& bodies() const { return m_bodies; }
    /// The member spheres, all placed at the current body positions.
    const SphereStore& spheres();
    /// The body of every sphere (no need to place the members for this).
    std::span<const BodyId> sphereBodies() const { return m_spheres.body; }
    /// The material of every sphere.
    std::span<const MaterialId> sphereMaterials() const { return m_spheres.material; }
    const std::vector<PlaneWall>& planes() const { return m_planes; }
    /// The mesh walls (vertices, velocities, the forces of the last step).
    const std::vector<MeshWall>& meshes() const { return m_meshes; }
    /// Current vertex positions of a mesh wall, m.
    std::span<const Vec3> meshVertices(MeshId mesh) const;
    /// Force the particles exerted on each vertex of a mesh wall at the last step, N
    /// (contact forces shared by barycentric weights: MeshWall::vertexForces).
    std::span<const Vec3> meshVertexForces(MeshId mesh) const;
    /// The (sphere, mesh) candidate groups and the mesh contacts of the last step.
    const MeshContactList& meshContacts() const { return m_meshContacts; }
    const std::vector<Material>& materials() const { return m_materials; }
    /// The density of body b's material, kg/m³ (a body is of one material). The id must be
    /// valid.
    Real bodyDensity(BodyId b) const {
        return m_materials[std::size_t(m_spheres.material[std::size_t(
                               m_bodies.firstSphere[std::size_t(b)])])]
            .density;
    }
    /// The friction coefficient μ of contacts between materials a and b (mixed as the law
    /// uses it). Ids must be valid.
    Real pairFriction(MaterialId a, MaterialId b) const { return pairParams(a, b).friction; }
    const ContactSet& sphereContacts() const { return m_sphereContacts; }
    const ContactSet& wallContacts() const { return m_wallContacts; }
    /// Number of full contact-list builds so far.
    std::int64_t buildCount() const { return m_buildCount; }
    /// Number of partial rebuilds (the lists of a few fast bodies, the walls' lists, or both;
    /// sim/PartialRebuild.cpp) by this process: a statistic, not part of the state (a
    /// restored run counts from 0).
    std::int64_t partialBuildCount() const { return m_partialBuildCount; }
    const SimulationSettings& settings() const { return m_settings; }

    /// Adds the whole engine state to `checkpoint` as sections "sim.*"
    /// (docs/checkpoint-format.md), so that restore() continues bit for bit like this run.
    void save(CheckpointWriter& checkpoint) const;
    /// The simulation saved in `checkpoint`, run with `threads` OpenMP threads (results do
    /// not depend on it). Throws InputError naming the file for a missing, damaged or
    /// inconsistent section, std::invalid_argument for threads < 1.
    static Simulation restore(const CheckpointReader& checkpoint, int threads);

private:
    friend struct SimulationCheckpoint; ///< the field lists of save() and restore()

    // The stages of one step, in order.
    void computeContactForces();
    void reduceForces();
    /// What moveBodies found: whether a body failed the state check (sim/StateCheck.hpp), and
    /// the largest and second largest travel of a body since its search, m.
    struct MotionOutcome {
        bool bodiesFailed, meshesFailed;
        Real largestTravel, secondTravel;
    };
    /// Every body integrated over the step and the walls moved, then the contact members
    /// placed and each body's travel since its search measured (m_squaredTravel).
    MotionOutcome moveBodies();
    /// Measures the travels, then rebuildIfSkinUsed.
    void rebuildContactsIfNeeded();
    /// Rebuilds the contact lists (in part if that suffices) if the bodies' travels, the two
    /// largest given, and the walls' have used up the skin.
    void rebuildIfSkinUsed(Real largestTravel, Real secondTravel);

    /// Fills m_pairParams from m_materials.
    void mixPairParams();
    void placeMembers(std::int64_t body);
    /// Places the contact members of active body m_activeBodies[k].
    void placeContactMembers(std::int64_t k);
    void placeAllMembers();
    void prepare();
    void buildContacts();
    /// From the candidate keys: the reduction layout and the active body lists.
    void indexContacts();
    /// The square of the largest displacement of body i's members since its lists were last
    /// built, m² (docs/engine.md, "Verlet skin").
    Real squaredDisplacementSinceBuild(std::int64_t i) const;
    /// Body i's squaredDisplacementSinceBuild, also stored in m_squaredTravel (sized by the
    /// caller), which the mesh contacts' clearance test reads.
    Real recordSquaredTravel(std::int64_t i);
    /// Measures every body's squaredDisplacementSinceBuild into m_squaredTravel and returns
    /// the largest and the second largest displacement, m.
    std::pair<Real, Real> measureTravelSinceSearch();
    /// The largest travel of a plane or mesh vertex since the last full build, m.
    Real wallTravelSinceBuild() const;
    /// Rebuilds the lists of the few bodies that moved far more than the others, or the
    /// walls' lists, or both, if that leaves the others enough skin; returns false when a
    /// full build is needed instead (sim/PartialRebuild.cpp).
    bool rebuildPartly(Real walls);
    /// The sphere pairs of `fastBodies` (ascending; isFast[i] flags them) searched anew, with
    /// body j's margin skin + moved[j]; the other pairs kept.
    void rebuildFastBodyPairs(std::span<const std::int32_t> fastBodies,
                              std::span<const std::uint8_t> isFast, std::span<const Real> moved);
    /// The plane and mesh candidates of `fastBodies` searched anew with margin skin + walls
    /// (the walls' travel since their search); the other bodies' kept.
    void rebuildFastBodyWallCandidates(std::span<const std::int32_t> fastBodies,
                                       std::span<const std::uint8_t> isFast, Real walls);
    /// Scratch of appendMemberPairs: a flag per member for the vectorised first filter
    /// (membersNear), the members of each body near the other, and those of the second body
    /// as plain arrays of centre and radius with a flag per member, for the vectorised pair
    /// test.
    struct MemberScratch {
        std::vector<std::int64_t> flags;
        std::vector<SphereId> nearA, nearB;
        std::vector<Real> bx, by, bz, br;
        std::vector<std::uint8_t> touches;
    };
    /// Measures m_memberBoxes from the members' body-frame positions and radii: before every
    /// search, as wear may have reshaped a body since the last.
    void measureMemberBoxes();
    /// Appends the keys of the member pairs of bodies i < j closer than `margin` (their
    /// bounding spheres, grown by it, must overlap). Members must be placed and
    /// m_memberBoxes measured.
    void appendMemberPairs(std::int32_t i, std::int32_t j, Real margin, MemberScratch& scratch,
                           std::vector<std::uint64_t>& out) const;
    /// Appends the (sphere, plane) keys of body i's members closer than `margin` to a plane.
    void appendPlaneCandidates(std::size_t i, Real margin, std::vector<std::uint64_t>& out) const;
    /// The plane and mesh candidates of every body, margins as for buildMeshContacts; the
    /// walls' travel counts from now.
    void rebuildWallContacts(std::span<const Real> moved);
    /// Keeps the frictional work of a sphere pair dropped from the list (m_droppedWork).
    void keepFrictionalWork(std::uint64_t key, const ShearHistory& history);
    void updateTimeStep();
    // Mesh walls (sim/MeshWallStage.cpp).
    /// The mesh candidates of every body, body i's searched with margin skin + moved[i] (the
    /// skin alone if `moved` is empty); the meshes' travel counts from now.
    void buildMeshContacts(std::span<const Real> moved);
    /// Scratch of appendMeshCandidates: the triangles near a body, their bounding spheres
    /// and normals as plain arrays, and which of them are near the member at hand.
    struct MeshScratch {
        std::vector<std::int32_t> triangles;
        std::vector<Real> cx, cy, cz, radius, nx, ny, nz;
        std::array<std::vector<Real>, 3> sx, sy, sz, sh; ///< side planes, by edge
        /// Whether each triangle passed the filters, as wide as the numbers: with bytes GCC
        /// vectorised the filters 64 triangles at a time, and ran the 40 of a body in its
        /// scalar tail.
        std::vector<std::int64_t> near;
        void resize(std::size_t n) {
            for (std::vector<Real>* a : {&cx, &cy, &cz, &radius, &nx, &ny, &nz})
                a->resize(n);
            for (std::size_t e = 0; e < 3; ++e)
                for (std::vector<Real>* a : {&sx[e], &sy[e], &sz[e], &sh[e]})
                    a->resize(n);
            near.resize(n);
        }
    };
    /// Appends the candidate triangles of body i's members closer than `margin` to mesh
    /// `mesh`, whose triangles `grid` holds.
    void appendMeshCandidates(std::size_t mesh, const TriangleGrid& grid, std::int64_t body,
                              Real margin, MeshScratch& scratch,
                              std::vector<MeshCandidate>& out) const;
    /// Starts the mesh contacts of a step (serial): the last step's contacts become the
    /// previous ones, and the chunks' forces are cleared.
    void beginMeshContacts();
    /// The mesh contacts of one chunk of (sphere, mesh) groups: narrow phase and law.
    void computeMeshChunk(std::int32_t chunk);
    /// Asks the cache for what group g's narrow phase and law read: its sphere's geometry and
    /// motion (spheres near the membrane are a few among 120 000, and their loads missed the
    /// cache: a fifth of the contact loop's samples; perf, session 27), and the positions and
    /// velocities of its first candidate triangle's corners.
    void prefetchGroup(std::int32_t g) const;
    /// The mesh totals (serial) and the loads on the mesh vertices, one range of vertices of
    /// every mesh per part of `parts`.
    void sumMeshForces();
    void sumMeshVertexForces(std::int64_t part, std::int64_t parts);
    /// x += v Δt for vertex v of `wall`, and its squared travel since the wall's search,
    /// stored and returned (not finite if the vertex is not).
    Real moveMeshVertex(MeshWall& wall, std::size_t v);
    Real maxMeshDisplacementSinceBuild() const;
    void addMeshContactStiffness(std::vector<Real>& stiffness, std::vector<Real>& rotational) const;
    /// Adds one contact's k_n + k_s to its body's translational stiffness and
    /// k_s|r|² + k_n|r × n|² to its rotational stiffness (r: centroid → contact point).
    void addContactStiffness(std::vector<Real>& stiffness, std::vector<Real>& rotational,
                             SphereId sphere, Real contactRadius, const PairParams& pair,
                             const Vec3& point, const Vec3& normal) const;

    const PairParams& pairParams(MaterialId a, MaterialId b) const {
        return m_pairParams[std::size_t(a) * m_materials.size() + std::size_t(b)];
    }

    // Checkpoint: every member below is saved or rebuilt by sim/SimulationCheckpoint.cpp. A
    // new member must be added there too (a static_assert on sizeof(Simulation) there fails
    // until it is), and to the bit-for-bit resume test (tests/verification/CheckpointResume).
    SimulationSettings m_settings;
    std::vector<Material> m_materials;
    std::vector<PairParams> m_pairParams; ///< materials × materials, row-major
    /// The material of every sphere when they all share one (−1 when they do not, or none yet):
    /// the sphere–sphere loop then skips the per-pair material lookup.
    MaterialId m_uniformSphereMaterial = -1;
    BodyStore m_bodies;
    SphereStore m_spheres;
    std::vector<PlaneWall> m_planes;
    std::vector<MeshWall> m_meshes;

    ContactSet m_sphereContacts;  ///< keys (sphere a, sphere b), a < b, different bodies
    ContactSet m_wallContacts;    ///< keys (sphere, plane)
    ForcePartitions m_partitions; ///< reduction buffers of the sphere–sphere pairs
    std::vector<ForcePartitions::Accumulator> m_wallLoads; ///< per wall contact, on the sphere
    /// Wall contacts of sphere s are [m_wallStart[s], m_wallStart[s+1]) (keys sorted by sphere).
    std::vector<std::int32_t> m_wallStart;
    /// Frictional work of sphere–sphere contacts dropped from the list since the last
    /// consumeFrictionalWork, per sphere (half of each contact's work to each sphere), J.
    std::vector<Real> m_droppedWork;
    std::vector<BodyId> m_activeBodies; ///< bodies with candidate contacts (their loads reduced)
    /// The contact members: spheres in some candidate contact (sphere, plane or mesh), in id
    /// order; those of active body m_activeBodies[k] are [m_memberStart[k], m_memberStart[k+1]).
    /// Only they are placed and reduced every step.
    std::vector<SphereId> m_contactMembers;
    std::vector<std::int32_t> m_memberStart;
    /// The active bodies cut into one part per thread of about equal cost (members + 2 per
    /// body: weightedCuts), for their placement and load sums, whose cost follows the
    /// members: parts of equal body count left one thread waiting 8 µs of a 60 µs reduction
    /// in the paper's shear step (docs/performance.md).
    std::vector<std::int64_t> m_activeCuts;
    /// The contact members' centres in their bodies' frames, in m_contactMembers' order: the
    /// placement of every step reads them in sequence, where the spheres' own store, read at
    /// the members' scattered ids, missed the cache on most of them (perf of the paper's
    /// shear step: 70% of the placement on that load). Copied by indexContacts, and for a
    /// reshaped body by reshapeBody.
    std::vector<Vec3> m_contactMemberLocal;
    bool m_hasIdleMembers = false;  ///< some clump member is not a contact member
    bool m_spheresStale = false;    ///< members that are not contact members lag their bodies
    MeshContactList m_meshContacts; ///< (sphere, mesh) groups, sorted by sphere
    /// Per chunk of mesh groups and per mesh, the force of the chunk's contacts on the mesh
    /// this step (chunk-major), so that each mesh's total is summed in chunk order.
    std::vector<Vec3> m_meshChunkForces;
    BodyGrid m_grid;
    /// Per body: half extents of the box about its centroid, in its frame, that holds its
    /// members (measureMemberBoxes); the member-pair search's second bound.
    std::vector<Vec3> m_memberBoxes;
    std::vector<Vec3> m_boundCentres; ///< scratch for the grid
    std::vector<Real> m_boundRadii;

    Real m_dt = 0;
    Real m_time = 0;
    std::int64_t m_stepCount = 0;
    std::int64_t m_buildCount = 0;
    std::int64_t m_partialBuildCount = 0;
    /// Per body, squaredDisplacementSinceBuild as of the last Verlet test (or 0 since its
    /// search), m², for the mesh stage and partial rebuilds: derived, measured by restore.
    std::vector<Real> m_squaredTravel;
    /// Per mesh, its vertices' largest squared travel since its search (the first of each):
    /// scratch of moveBodies, where each thread measures the vertices it moves.
    std::vector<LargestTwo> m_meshTravel;
    bool m_prepared = false;
    bool m_bodiesReshaped = false; ///< by wear since the last step: the skin is checked first
    /// Per body, the damping work of the last step (trackDampingWork; empty when off), J:
    /// scratch, overwritten every step, and not saved (the tracking is not state).
    std::vector<Real> m_bodyDampingWork;
    bool m_trackDampingWork = false;
};

} // namespace abrade
