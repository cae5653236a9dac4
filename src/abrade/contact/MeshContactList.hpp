#pragma once
/// Candidate (sphere, mesh) groups of the contact list, the contacts each group produces at
/// every step, and the rule that hands a contact's history on from step to step
/// (docs/sphere-mesh-contact.md, "Contact history"; docs/engine.md, "Mesh walls").

#include "abrade/contact/ContactSet.hpp"
#include "abrade/contact/ForcePartitions.hpp"
#include "abrade/contact/MeshWall.hpp"
#include "abrade/contact/SphereMeshContacts.hpp"
#include "abrade/core/Types.hpp"
#include "abrade/law/HertzMindlin.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace abrade {

/// A candidate triangle of a sphere, found at a contact-list build.
struct MeshCandidate {
    std::uint64_t key;     ///< pairKey(sphere, mesh)
    std::int32_t triangle; ///< triangle of that mesh
    /// A lower bound, m, of the gap between the sphere's surface and the triangle once the
    /// sphere's body has moved by d_b since its last search and the mesh's vertices by at most
    /// d_m since theirs: the pair cannot touch while d_b + d_m < clearance
    /// (docs/engine.md, "Mesh walls"). −∞ where it is not known: never skipped.
    Real clearance = -std::numeric_limits<Real>::infinity();

    /// By key, then triangle: the order of the groups and of their candidate lists.
    friend bool operator<(const MeshCandidate& x, const MeshCandidate& y) {
        return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
    }
};

/// One sphere–mesh contact of a step: the mesh is body A, the sphere body B.
struct MeshWallContact {
    Vec3 normal;          ///< unit, from the mesh surface towards the sphere centre
    Vec3 barycentric;     ///< weights of the triangle's corners 0, 1, 2 at the contact point
    Vec3 force;           ///< on the sphere, N (the mesh receives −force)
    ShearHistory history; ///< after this step; the next step's contacts inherit it
    ContactOutput output; ///< F_n, S and δ of this step (δ > 0: only touching contacts exist)
    std::int32_t triangle = 0; ///< triangle that owns the contact point
};

/// Smallest cosine between the normals of a contact of the previous step and one of this
/// step for the new contact to inherit the old one's history: 30°. Within one step a
/// contact's normal turns by (relative tangential displacement)/(distance to the turning
/// axis), orders of magnitude less; a larger jump is a different contact (another face of a
/// corner), which must start with no spring.
inline constexpr Real kMeshHistoryMinCosine = 0.86602540378443865; // cos 30°

/// The history rule. For the contacts `current` of one (sphere, mesh) pair, sets source[j] to
/// the index in `previous` (that pair's contacts of the previous step) whose history contact
/// j inherits, or −1 for a new contact. Pairs (previous i, current j) are taken in order of
/// decreasing n_i·n_j (ties: smaller j, then smaller i), each old and each new contact at most
/// once, and only while n_i·n_j ≥ kMeshHistoryMinCosine: a contact splitting in two (a sphere
/// entering a concave crease) keeps its spring on the closer one, and the other starts fresh.
/// Allocates nothing once `source` has grown to the largest count.
void matchContactHistory(std::span<const MeshWallContact> previous,
                         std::span<const MeshContact> current, std::vector<std::int32_t>& source);

/// The (sphere, mesh) groups of the contact list, sorted by key (sphere-major), each with its
/// candidate triangles, and the contacts they produced at the last step. Groups are cut into
/// chunks of kGroupsPerChunk, a number that does not depend on the thread count; a chunk is
/// worked on by one thread, which appends the contacts of its groups in group order to the
/// chunk's own storage, so the result is the same for any number of threads.
class MeshContactList {
public:
    /// Force and torque (about the sphere centre) on a sphere.
    using Accumulator = ForcePartitions::Accumulator;

    /// Groups per chunk of work.
    static constexpr std::int32_t kGroupsPerChunk = 64;

    /// Replaces the groups by those of `sortedCandidates` (ascending, no repeats) over the
    /// spheres whose bodies are `sphereBodies` (one per sphere). A group whose key was already
    /// present keeps its last contacts (and so their history): the history survives rebuilds.
    void rebuild(std::span<const MeshCandidate> sortedCandidates,
                 std::span<const BodyId> sphereBodies);

    /// Number of (sphere, mesh) groups.
    std::int32_t groupCount() const { return std::int32_t(m_keys.size()); }
    /// pairKey(sphere, mesh) of every group, ascending.
    const std::vector<std::uint64_t>& groupKeys() const { return m_keys; }
    /// The sphere of group g.
    SphereId sphere(std::int32_t g) const { return keyFirst(m_keys[std::size_t(g)]); }
    /// The mesh of group g.
    MeshId mesh(std::int32_t g) const { return keySecond(m_keys[std::size_t(g)]); }
    /// The body of group g's sphere. Kept in group order, so that the contact loop reads it
    /// in sequence: looked up by sphere, among 120 000, it missed the cache at every group.
    BodyId body(std::int32_t g) const { return m_body[std::size_t(g)]; }
    /// Candidate triangles of group g, ascending.
    std::span<const std::int32_t> candidates(std::int32_t g) const;
    /// The least clearance of group g's candidates (MeshCandidate::clearance): while its
    /// sphere's body and its mesh have moved less than this in all since their searches, the
    /// group has no contact and its narrow phase can be skipped.
    Real clearance(std::int32_t g) const { return m_clearance[std::size_t(g)]; }
    /// Appends group g's candidates to `out`, each with the group's clearance, so that a
    /// rebuild from them keeps the group as it is.
    void appendCandidates(std::int32_t g, std::vector<MeshCandidate>& out) const;
    /// The groups of sphere s are [firstGroup(s), endGroup(s)).
    std::int32_t firstGroup(SphereId s) const { return m_sphereStart[std::size_t(s)]; }
    /// See firstGroup.
    std::int32_t endGroup(SphereId s) const { return m_sphereStart[std::size_t(s) + 1]; }
    /// Adds this step's mesh loads of sphere s to `acc`, in group order. Inline: the force
    /// reduction calls it for every contact member at every step, most of them in no group.
    void addSphereLoads(SphereId s, Accumulator& acc) const {
        for (std::int32_t g = firstGroup(s); g < endGroup(s); ++g) {
            acc.force += m_loads[std::size_t(g)].force;
            acc.torque += m_loads[std::size_t(g)].torque;
        }
    }

    /// Number of chunks of groups.
    std::int32_t chunkCount() const { return std::int32_t(m_chunks.size()); }
    /// Groups of chunk c are [chunkBegin(c), chunkEnd(c)).
    std::int32_t chunkBegin(std::int32_t c) const { return c * kGroupsPerChunk; }
    /// See chunkBegin.
    std::int32_t chunkEnd(std::int32_t c) const;

    /// Starts a step: the contacts of the last step become the previous ones, and every group
    /// is empty until its chunk writes it. Serial.
    void beginStep();
    /// The previous step's contacts of group g (valid between beginStep and the next one).
    /// Inline, like the appends: the mesh contact loop asks it of every group it looks at.
    std::span<const MeshWallContact> previousContacts(std::int32_t g) const {
        const std::vector<MeshWallContact>& storage =
            m_chunks[std::size_t(g / kGroupsPerChunk)].previous;
        const std::int32_t begin = beginOffset(m_previousEnd, g);
        return {storage.data() + begin, std::size_t(m_previousEnd[std::size_t(g)] - begin)};
    }
    /// Appends a contact to group g. Within a chunk, groups are written in increasing order
    /// by one thread, each finished by closeGroup.
    void appendContact(std::int32_t g, const MeshWallContact& contact) {
        m_chunks[std::size_t(g / kGroupsPerChunk)].current.push_back(contact);
    }
    /// Ends group g of this step, with its total load on the sphere.
    void closeGroup(std::int32_t g, const Accumulator& load) {
        m_end[std::size_t(g)] =
            std::int32_t(m_chunks[std::size_t(g / kGroupsPerChunk)].current.size());
        m_loads[std::size_t(g)] = load;
    }
    /// Records the lowest and highest vertex id (of any mesh) among the corners of the
    /// triangles of chunk c's contacts this step, so that a pass over the vertices in ranges
    /// can leave out the chunks that touch none of its range. By the chunk's thread, after its
    /// last group; a chunk without a record touches no vertex.
    void setChunkVertices(std::int32_t c, std::int32_t lowest, std::int32_t highest) {
        m_chunks[std::size_t(c)].vertices = {lowest, highest};
    }
    /// The lowest and highest vertex id of chunk c's contacts this step (setChunkVertices);
    /// highest < lowest when it has none.
    std::array<std::int32_t, 2> chunkVertices(std::int32_t c) const {
        return m_chunks[std::size_t(c)].vertices;
    }
    /// Scratch of chunk c for the narrow phase (reused every step: no allocation).
    std::vector<MeshContact>& geometryScratch(std::int32_t c) {
        return m_chunks[std::size_t(c)].geometry;
    }
    /// Scratch of chunk c for matchContactHistory.
    std::vector<std::int32_t>& sourceScratch(std::int32_t c) {
        return m_chunks[std::size_t(c)].source;
    }

    /// This step's contacts of group g, in the order sphereMeshContacts gave them. Inline:
    /// the force reduction and the membrane servo ask it of every group at every step.
    std::span<const MeshWallContact> contacts(std::int32_t g) const {
        const std::vector<MeshWallContact>& storage =
            m_chunks[std::size_t(g / kGroupsPerChunk)].current;
        const std::int32_t begin = beginOffset(m_end, g);
        return {storage.data() + begin, std::size_t(m_end[std::size_t(g)] - begin)};
    }
    /// This step's load of group g on its sphere.
    const Accumulator& load(std::int32_t g) const { return m_loads[std::size_t(g)]; }
    /// Number of contacts of this step, all touching.
    std::size_t contactCount() const;
    /// Adds the number of contacts of this step to n and their |F| = √(F_n² + |F_s|²) to
    /// forceSum, in group order (for SimulationStats).
    void countTouching(std::size_t& n, Real& forceSum) const;

private:
    struct Chunk {
        std::vector<MeshWallContact> current;  ///< contacts of its groups, this step
        std::vector<MeshWallContact> previous; ///< the same, last step
        std::vector<MeshContact> geometry;
        std::vector<std::int32_t> source;
        std::array<std::int32_t, 2> vertices{0, -1}; ///< setChunkVertices; none by default
    };
    std::int32_t beginOffset(const std::vector<std::int32_t>& ends, std::int32_t g) const {
        return g % kGroupsPerChunk == 0 ? 0 : ends[std::size_t(g) - 1];
    }

    std::vector<std::uint64_t> m_keys;
    std::vector<BodyId> m_body; ///< per group: its sphere's body
    /// CSR: candidates of group g are m_candidates[m_candidateStart[g] .. [g + 1]).
    std::vector<std::int32_t> m_candidateStart{0};
    std::vector<std::int32_t> m_candidates;
    std::vector<Real> m_clearance;              ///< per group
    std::vector<std::int32_t> m_sphereStart{0}; ///< CSR over spheres: their groups
    std::vector<Accumulator> m_loads;           ///< per group, this step
    std::vector<Chunk> m_chunks;
    /// Per group: end of its contacts in its chunk's storage (this step, previous step); the
    /// begin is the end of the group before it in the chunk.
    std::vector<std::int32_t> m_end, m_previousEnd;
};

} // namespace abrade
