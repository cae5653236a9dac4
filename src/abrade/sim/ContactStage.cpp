/// The contact stages of a step: narrow phase + law for every candidate pair, scattered
/// into per-partition buffers, then the deterministic reduction onto spheres, bodies and
/// walls (see contact/ForcePartitions.hpp).

#include "abrade/core/ParallelFor.hpp"
#include "abrade/core/RowsToLanes.hpp"
#include "abrade/sim/Simulation.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace abrade {

namespace {

using Accumulator = ForcePartitions::Accumulator;

// Pairs handled per vectorised block of the sphere–sphere loop: at most 64, one bit per lane of
// the scatter's mask.
constexpr int kBlock = 64;

// What every contact law here reads and writes, seen as plain numbers: per sphere geometry
// (x y z r) and motion (v ω), and the columns of the contact set, per contact history (F_s ΣS
// ΣW) and output (F_n S δ), which the laws' vectorised loops read and write as lanes.
struct LawArrays {
    const Real* geometry;
    const Real* motion;
    Real* shearX;
    Real* shearY;
    Real* shearZ;
    Real* slidingDistance;
    Real* frictionalWork;
    Real* normalForce;
    Real* sliding;
    Real* overlap;
    Real dt;
};

// Contact k's law over the step, the same for every law: its spring turned with the contact
// (law::rotateShear), then Hertz–Mindlin with the Coulomb cap (law::hertzMindlin) from its unit
// normal n (A to B), overlap δ, R*, tangential increment du and twist. Its columns keep the
// outcome: a contact that does not touch gets no force and loses its spring, and keeps its ΣS
// and ΣW. Returns the factor of the force and torque, 1 or 0, and in (fx, fy, fz) the force on
// B, already times that factor. Inline, in the laws' vectorised loops: arithmetic and selects.
inline Real contactStep(const LawArrays& arrays, std::int64_t k, bool touches, Real nx, Real ny,
                        Real nz, Real overlap, Real effRadius, Real dux, Real duy, Real duz,
                        Real twist, const PairParams& pair, Real& fx, Real& fy, Real& fz) {
    Real sx = arrays.shearX[k], sy = arrays.shearY[k], sz = arrays.shearZ[k];
    const Real wasSlide = arrays.slidingDistance[k], wasWork = arrays.frictionalWork[k];
    Real slide = wasSlide, work = wasWork;
    law::rotateShear(nx, ny, nz, twist, sx, sy, sz);
    Real fn, sliding, kn, ks;
    law::hertzMindlin(nx, ny, nz, overlap, effRadius, dux, duy, duz, pair, sx, sy, sz, slide, work,
                      fx, fy, fz, fn, sliding, kn, ks);
    const Real keep = touches ? Real(1) : Real(0);
    arrays.shearX[k] = keep * sx, arrays.shearY[k] = keep * sy, arrays.shearZ[k] = keep * sz;
    arrays.slidingDistance[k] = touches ? slide : wasSlide;
    arrays.frictionalWork[k] = touches ? work : wasWork;
    arrays.normalForce[k] = keep * fn, arrays.sliding[k] = keep * sliding;
    arrays.overlap[k] = overlap;
    fx *= keep, fy *= keep, fz *= keep;
    return keep;
}

// The sphere–sphere law's arrays: besides those of every law, each pair's spheres and the
// pair constants.
struct PairArrays : LawArrays {
    const std::int32_t* first;
    const std::int32_t* second;
    const MaterialId* material;
    const PairParams* pairTable;
    std::int32_t nMaterials;
    /// The constants of every pair when all spheres share a material, else null.
    const PairParams* uniformPair;
};

// What the law reads of one sphere of each pair of a block, a lane per pair: x y z r, v, ω.
struct LaneSpheres {
    alignas(64) Real x[kBlock], y[kBlock], z[kBlock], r[kBlock];
    alignas(64) Real vx[kBlock], vy[kBlock], vz[kBlock];
    alignas(64) Real wx[kBlock], wy[kBlock], wz[kBlock];
};

// Lanes [lane, lane + 8) of `lanes` from spheres ids[0 .. 8): x y z r from the geometry G (4
// numbers a sphere), v and ω from the motion M (6), a row per sphere turned into lanes. Read
// through the index inside the law's vectorised loop instead, each number is loaded and inserted
// into its vector on its own: B1d runs 9–11% faster staged (docs/performance.md, session 32).
inline void stageEightSpheres(const Real* G, const Real* M, const std::int32_t (&ids)[8], int lane,
                              LaneSpheres& lanes) {
    Row4 geometry[8], velocity[8];
    Row2 spin[8];
    for (int j = 0; j < 8; ++j) {
        loadRow(G + 4 * std::int64_t(ids[j]), geometry[j]);
        // v and the first component of ω, then the other two of ω.
        loadRow(M + 6 * std::int64_t(ids[j]), velocity[j]);
        loadRow(M + 6 * std::int64_t(ids[j]) + 4, spin[j]);
    }
    rowsToLanes(geometry, lanes.x + lane, lanes.y + lane, lanes.z + lane, lanes.r + lane);
    rowsToLanes(velocity, lanes.vx + lane, lanes.vy + lane, lanes.vz + lane, lanes.wx + lane);
    rowsToLanes(spin, lanes.wy + lane, lanes.wz + lane);
}

// Lanes [0, count) of `lanes` from the spheres ids[start + i], eight at a time. The lanes of the
// last eight past `count` repeat the first sphere; the laws do not read them.
inline void stageSpheres(const Real* G, const Real* M, const std::int32_t* ids, std::int64_t start,
                         int count, LaneSpheres& lanes) {
    for (int lane = 0; lane < count; lane += 8) {
        std::int32_t eight[8];
        for (int j = 0; j < 8; ++j)
            eight[j] = ids[start + (lane + j < count ? lane + j : 0)];
        stageEightSpheres(G, M, eight, lane, lanes);
    }
}

// One block of pairs: what the law hands to the scatter (force on B, n × F and the two arms), and
// the block-local arrays the law stages its spheres and pair constants in, so that its vectorised
// loop reads and writes only contiguous lanes. One struct, so that their placement relative to
// each other is this one and not whatever the compiler's stack layout makes of the rest of the
// translation unit: B1d has run 20% slower with the same code and another placement of separate
// arrays (docs/performance.md).
struct PairBlock {
    alignas(64) Real fx[kBlock], fy[kBlock], fz[kBlock];
    alignas(64) Real tx[kBlock], ty[kBlock], tz[kBlock];
    alignas(64) Real armA[kBlock], armB[kBlock];
    // 1 or 0. Zeroed with the block: laneBits reads all 64 lanes, so a partition's first block,
    // when shorter, must not read indeterminate values beyond its count.
    alignas(64) Real touching[kBlock] = {};
    alignas(64) Real eStar[kBlock], gStar[kBlock], friction[kBlock];
    LaneSpheres a, b; // the pairs' first and second spheres
};

// The law over pairs [start, start + count): plain numbers throughout (no Eigen) and
// selects instead of branches, the form the compiler vectorises. With `Uniform` (all spheres
// of one material, arrays.uniformPair set) the pair constants are loop invariants, neither
// looked up nor staged per pair.
template <bool Uniform>
void lawOverBlock(const PairArrays& arrays, std::int64_t start, int count, PairBlock& block) {
    const std::int32_t* __restrict first = arrays.first;
    const std::int32_t* __restrict second = arrays.second;
    const Real* __restrict G = arrays.geometry;
    const Real* __restrict M = arrays.motion;
    const MaterialId* __restrict material = arrays.material;
    const PairParams* __restrict pairTable = arrays.pairTable;
    const std::int32_t nMaterials = arrays.nMaterials;
    const Real dt = arrays.dt;
    // Spheres and pair constants are staged in the block's arrays first.
    stageSpheres(G, M, first, start, count, block.a);
    stageSpheres(G, M, second, start, count, block.b);
    const LaneSpheres& A = block.a;
    const LaneSpheres& B = block.b;
    Real* __restrict eStar = block.eStar;
    Real* __restrict gStar = block.gStar;
    Real* __restrict friction = block.friction;
    if constexpr (!Uniform)
        for (int i = 0; i < count; ++i) {
            const std::int64_t k = start + i;
            const PairParams& pair =
                pairTable[material[first[k]] * nMaterials + material[second[k]]];
            eStar[i] = pair.eStar, gStar[i] = pair.gStar, friction[i] = pair.friction;
        }
    const PairParams uniform = Uniform ? *arrays.uniformPair : PairParams{};
#pragma omp simd
    for (int i = 0; i < count; ++i) {
        const std::int64_t k = start + i;
        const Real ra = A.r[i], rb = B.r[i];
        const Real dx = B.x[i] - A.x[i], dy = B.y[i] - A.y[i], dz = B.z[i] - A.z[i];
        const Real reach = ra + rb;
        const Real dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        const bool touches = dist < reach;
        const Real inv = 1 / dist;
        const Real nx = dx * inv, ny = dy * inv, nz = dz * inv;
        const Real overlap = touches ? reach - dist : Real(0);
        const Real armA = ra - 0.5 * overlap, armB = rb - 0.5 * overlap;
        // Material-point velocities at p = x_a + armA·n = x_b − armB·n:
        // v_b − armB ω_b × n − (v_a + armA ω_a × n), one cross product.
        const Real wax = A.wx[i], way = A.wy[i], waz = A.wz[i];
        const Real wbx = B.wx[i], wby = B.wy[i], wbz = B.wz[i];
        const Real wx = armB * wbx + armA * wax, wy = armB * wby + armA * way,
                   wz = armB * wbz + armA * waz;
        const Real rx = B.vx[i] - A.vx[i] - (wy * nz - wz * ny);
        const Real ry = B.vy[i] - A.vy[i] - (wz * nx - wx * nz);
        const Real rz = B.vz[i] - A.vz[i] - (wx * ny - wy * nx);
        const Real rn = rx * nx + ry * ny + rz * nz;
        const Real dux = (rx - rn * nx) * dt, duy = (ry - rn * ny) * dt, duz = (rz - rn * nz) * dt;
        const Real twist = 0.5 * dt * (nx * (wax + wbx) + ny * (way + wby) + nz * (waz + wbz));
        Real fxk, fyk, fzk;
        const Real keep = contactStep(
            arrays, k, touches, nx, ny, nz, overlap, ra * rb / reach, dux, duy, duz, twist,
            Uniform ? uniform : PairParams{eStar[i], gStar[i], friction[i]}, fxk, fyk, fzk);
        // Both contact arms lie along n, so each torque is −arm · (n × F).
        block.fx[i] = fxk, block.fy[i] = fyk, block.fz[i] = fzk;
        block.tx[i] = ny * fzk - nz * fyk;
        block.ty[i] = nz * fxk - nx * fzk;
        block.tz[i] = nx * fyk - ny * fxk;
        block.armA[i] = armA, block.armB[i] = armB;
        block.touching[i] = keep;
    }
}

// The lanes [0, count) whose flag (1 or 0) is set, as the bits of a word (lane i, bit i). The
// flags become bytes (a loop the compiler vectorises), then eight bytes at a time one
// multiplication carries each byte's low bit to the top byte (byte j to bit 56 + j; no two
// partial products share a bit, so nothing carries), instead of a test and a shift per lane.
// The lanes from count on hold the previous block's flags and are masked off.
inline std::uint64_t laneBits(const Real (&flags)[kBlock], int count) {
    alignas(64) std::uint8_t bytes[kBlock];
    for (int i = 0; i < kBlock; ++i)
        bytes[i] = flags[i] != 0 ? 1 : 0;
    std::uint64_t bits = 0;
    for (int w = 0; w < kBlock / 8; ++w) {
        std::uint64_t word;
        std::memcpy(&word, bytes + 8 * w, sizeof word);
        bits |= ((word * 0x0102040810204080ULL) >> 56) << (8 * w);
    }
    return count == kBlock ? bits : bits & ((std::uint64_t(1) << count) - 1);
}

// The sphere–plane law's arrays: besides those of every law, each contact's sphere and plane, the
// planes, and each contact's load on its sphere.
struct PlaneArrays : LawArrays {
    const std::int32_t* sphere;
    const std::int32_t* plane;
    const PlaneWall* planes;
    Accumulator* loads;
};

// One block of sphere–plane contacts, staged like a PairBlock: the plane's point, normal and
// velocity and the pair constants of each contact, and what the law hands back.
struct PlaneBlock {
    alignas(64) Real point[3][kBlock], normal[3][kBlock], velocity[3][kBlock];
    alignas(64) Real eStar[kBlock], gStar[kBlock], friction[kBlock];
    alignas(64) Real load[6][kBlock];
    LaneSpheres sphere;
};

// The law over sphere–plane contacts [start, start + count), the plane as body A and the sphere
// as B: the arithmetic of sphereWallStep (law::wallIncrement, law::wallTorque), branch-free like
// lawOverBlock so that it vectorises, each contact stepped by contactStep. `pairOf(plane,
// sphere)` gives the pair constants.
template <class PairOf>
void planeLawOverBlock(const PlaneArrays& arrays, std::int64_t start, int count,
                       const PairOf& pairOf, PlaneBlock& block) {
    const std::int32_t* __restrict sphere = arrays.sphere;
    const Real* __restrict G = arrays.geometry;
    const Real* __restrict M = arrays.motion;
    const Real dt = arrays.dt;
    auto& load = block.load;
    stageSpheres(G, M, sphere, start, count, block.sphere);
    const LaneSpheres& S = block.sphere;
    for (int i = 0; i < count; ++i) {
        const std::int64_t k = start + i;
        const std::int32_t w = arrays.plane[k];
        const PlaneWall& wall = arrays.planes[w];
        for (int c = 0; c < 3; ++c) {
            block.point[c][i] = wall.point[c];
            block.normal[c][i] = wall.normal[c];
            block.velocity[c][i] = wall.velocity[c];
        }
        const PairParams& pair = pairOf(wall.material, sphere[k]);
        block.eStar[i] = pair.eStar, block.gStar[i] = pair.gStar, block.friction[i] = pair.friction;
    }
#pragma omp simd
    for (int i = 0; i < count; ++i) {
        const std::int64_t k = start + i;
        const Real radius = S.r[i];
        const Real nx = block.normal[0][i], ny = block.normal[1][i], nz = block.normal[2][i];
        const Real ox = S.x[i] - block.point[0][i], oy = S.y[i] - block.point[1][i],
                   oz = S.z[i] - block.point[2][i];
        const Real depth = radius - (nx * ox + ny * oy + nz * oz);
        const bool touches = depth > 0;
        const Real overlap = touches ? depth : Real(0);
        const Real arm = radius - 0.5 * overlap;
        Real dux, duy, duz, twist;
        law::wallIncrement(nx, ny, nz, arm, S.vx[i], S.vy[i], S.vz[i], S.wx[i], S.wy[i], S.wz[i],
                           block.velocity[0][i], block.velocity[1][i], block.velocity[2][i], dt,
                           dux, duy, duz, twist);
        Real fx, fy, fz;
        contactStep(arrays, k, touches, nx, ny, nz, overlap, radius, dux, duy, duz, twist,
                    PairParams{block.eStar[i], block.gStar[i], block.friction[i]}, fx, fy, fz);
        load[0][i] = fx, load[1][i] = fy, load[2][i] = fz;
        law::wallTorque(nx, ny, nz, arm, fx, fy, fz, load[3][i], load[4][i], load[5][i]);
    }
    for (int i = 0; i < count; ++i) {
        const std::int64_t k = start + i;
        arrays.loads[k] = Accumulator{Vec3(load[0][i], load[1][i], load[2][i]),
                                      Vec3(load[3][i], load[4][i], load[5][i])};
    }
}

} // namespace

void Simulation::computeContactForces() {
    const Real dt = m_dt;
    const SphereGeometry* geometry = m_spheres.geometry.data();
    const SphereMotion* motion = m_spheres.motion.data();
    const MaterialId* material = m_spheres.material.data();
    // The layouts are pinned by static_asserts; a cast, not a member access, so that empty
    // stores (null data) stay defined.
    const auto lawArrays = [&](ContactSet& contacts) {
        HistoryColumns& h = contacts.history;
        OutputColumns& o = contacts.output;
        return LawArrays{reinterpret_cast<const Real*>(geometry),
                         reinterpret_cast<const Real*>(motion),
                         h.shearX.data(),
                         h.shearY.data(),
                         h.shearZ.data(),
                         h.slidingDistance.data(),
                         h.frictionalWork.data(),
                         o.normalForce.data(),
                         o.sliding.data(),
                         o.overlap.data(),
                         dt};
    };
    const PairArrays arrays{lawArrays(m_sphereContacts),
                            m_sphereContacts.first.data(),
                            m_sphereContacts.second.data(),
                            material,
                            m_pairParams.data(),
                            std::int32_t(m_materials.size()),
                            m_uniformSphereMaterial >= 0
                                ? &pairParams(m_uniformSphereMaterial, m_uniformSphereMaterial)
                                : nullptr};
    // The three kinds of contact in one team: none reads what another writes.
    const auto pairPartition = [&](std::int64_t p) {
        Accumulator* buffer = m_partitions.clearedBuffer(std::int32_t(p));
        PairBlock block;
        const std::int64_t end = m_partitions.endPair(p);
        // The slot of the first sphere of the pairs being scattered, and its sums so far. Pairs
        // are sorted by first sphere, which never comes up again as a second one once its run
        // is over: its sums stay in registers for the run (the same additions in the same
        // order), instead of a store and a load per pair that each wait on the one before.
        std::int32_t slotA = -1;
        Accumulator accA;
        // Read once: the buffer's stores could alias the partitions' arrays, so the compiler
        // would otherwise reload their address for every pair.
        const std::array<std::int32_t, 2>* __restrict pairSlots = m_partitions.pairSlots().data();
        // Blocks of pairs: the law runs branch-free over a block (a loop the compiler
        // vectorises), then the forces of the touching pairs are scattered in order.
        for (std::int64_t start = m_partitions.firstPair(p); start < end; start += kBlock) {
            const int count = int(std::min<std::int64_t>(kBlock, end - start));
            if (arrays.uniformPair)
                lawOverBlock<true>(arrays, start, count, block);
            else
                lawOverBlock<false>(arrays, start, count, block);
            // The touching lanes as bits, visited lowest first: the same pairs in the same order
            // as a test per lane, without that test's branch, which follows the data and which
            // the predictor cannot learn once the list is long (B1d 27 000: +10%,
            // docs/performance.md).
            const std::uint64_t touchingLanes = laneBits(block.touching, count);
            for (std::uint64_t lanes = touchingLanes; lanes != 0; lanes &= lanes - 1) {
                const int i = std::countr_zero(lanes);
                const Vec3 f(block.fx[i], block.fy[i], block.fz[i]);
                const Vec3 nf(block.tx[i], block.ty[i], block.tz[i]);
                const std::array<std::int32_t, 2>& slots = pairSlots[start + i];
                if (slots[0] != slotA) {
                    if (slotA >= 0) buffer[slotA] = accA;
                    slotA = slots[0];
                    accA = buffer[slotA];
                }
                Accumulator& accB = buffer[slots[1]];
                accA.force -= f;
                accA.torque -= block.armA[i] * nf;
                accB.force += f;
                accB.torque -= block.armB[i] * nf;
            }
        }
        if (slotA >= 0) buffer[slotA] = accA;
    };

    // Sphere–plane contacts, in blocks like the pairs: A is the wall, B the sphere; the load is
    // on the sphere.
    const PlaneArrays planeArrays{lawArrays(m_wallContacts), m_wallContacts.first.data(),
                                  m_wallContacts.second.data(), m_planes.data(),
                                  m_wallLoads.data()};
    const auto planePair = [&](MaterialId wall, std::int32_t s) -> const PairParams& {
        return pairParams(wall, material[s]);
    };
    const std::int64_t nWallContacts = std::int64_t(m_wallContacts.size());
    const auto planeBlock = [&](std::int64_t b) {
        PlaneBlock block;
        const std::int64_t start = b * kBlock;
        planeLawOverBlock(planeArrays, start,
                          int(std::min<std::int64_t>(kBlock, nWallContacts - start)), planePair,
                          block);
    };

    beginMeshContacts();
    // A partition of pairs and a chunk of 64 mesh groups are each worth a thread.
    parallelLoops(m_settings.threads, Loop{m_partitions.count(), pairPartition, 2},
                  Loop{(nWallContacts + kBlock - 1) / kBlock, planeBlock, 2},
                  Loop{m_meshContacts.chunkCount(),
                       [this](std::int64_t c) { computeMeshChunk(std::int32_t(c)); }, 2});
}

void Simulation::reduceForces() {
    // Bodies without candidate contacts had their loads zeroed at the last build.
    const std::int64_t nActive = std::int64_t(m_activeBodies.size());
    const Accumulator* wallLoads = m_wallLoads.data();
    // The loads of sphere s: its partitions' slots, then its wall contacts (contiguous: wall
    // keys are sorted by sphere), then its mesh groups.
    const auto sphereLoads = [&](SphereId s) __attribute__((always_inline)) {
        Accumulator acc = m_partitions.gather(s);
        for (std::int32_t k = m_wallStart[s]; k < m_wallStart[s + 1]; ++k) {
            acc.force += wallLoads[k].force;
            acc.torque += wallLoads[k].torque;
        }
        m_meshContacts.addSphereLoads(s, acc);
        return acc;
    };
    const auto bodyLoads = [&](std::int64_t k) {
        const BodyId b = m_activeBodies[k];
        if (m_bodies.isLoneSphere[b]) {
            // Its one member, at its centre: no lever arm.
            const Accumulator acc = sphereLoads(m_bodies.firstSphere[b]);
            m_bodies.contactForce[b] = acc.force;
            m_bodies.contactTorque[b] = acc.torque;
            return;
        }
        const Vec3& centre = m_bodies.position[b];
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        // Only contact members carry loads: the others would add exact zeros.
        for (std::int32_t m = m_memberStart[k]; m < m_memberStart[k + 1]; ++m) {
            const SphereId s = m_contactMembers[std::size_t(m)];
            const Accumulator acc = sphereLoads(s);
            force += acc.force;
            torque += acc.torque + (m_spheres.geometry[s].position - centre).cross(acc.force);
        }
        m_bodies.contactForce[b] = force;
        m_bodies.contactTorque[b] = torque;
    };
    // The bodies' loads and the mesh vertices' in one team: a range of vertices per thread
    // (sumMeshVertexForces), so that sums keep their order for any number of threads.
    const int threads = m_settings.threads;
    const std::int64_t meshParts = m_meshes.empty() ? 0 : threads;
    inTeam(threads, nActive >= kSerialBelow || meshParts >= 2, [&] {
        rangeShareOf(m_activeCuts, bodyLoads);
        shareOf(meshParts, [&](std::int64_t part) { sumMeshVertexForces(part, threads); });
    });

    // Walls: few of them, summed serially in key order.
    for (PlaneWall& w : m_planes)
        w.force.setZero();
    for (std::size_t k = 0; k < m_wallContacts.size(); ++k)
        m_planes[keySecond(m_wallContacts.keys[k])].force -= wallLoads[k].force;
    sumMeshForces();
}

} // namespace abrade
