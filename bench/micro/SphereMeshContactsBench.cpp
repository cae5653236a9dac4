// Cost of the sphere–mesh narrow phase on a membrane-like mesh: the paper's triangulated
// cylinder (48 around × 45 rows × 2 = 4320 facets, 0.3 m × 0.45 m) and spheres pressed
// against its inside, each with the candidate triangles a broad phase with a skin would give.

#include "abrade/contact/SphereMeshContacts.hpp"
#include "abrade/shape/CylinderMesh.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <numbers>
#include <random>

namespace {

using namespace abrade;

struct Workload {
    TriangleMesh mesh;
    MeshTopology topology;
    std::vector<Vec3> centres;
    std::vector<std::vector<std::int32_t>> candidates;
    Real radius;
};

// `count` spheres of radius r, each centred r − δ (δ/r = 1e-3) inside a random point of a
// facet, with as candidates every triangle whose bounding sphere comes within r + skin of the
// centre.
Workload makeWorkload(int count, Real r, Real skin) {
    constexpr int kAround = 48;
    const Real radius = 0.15;
    Workload w{cylinderMesh(radius, 0.45, kAround, 45), {}, {}, {}, r};
    w.topology = MeshTopology(w.mesh);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<Real> unit(0, 1);
    for (int s = 0; s < count; ++s) {
        const int i = static_cast<int>(unit(rng) * kAround);
        const Real phi0 = 2 * std::numbers::pi * i / kAround;
        const Real phi1 = 2 * std::numbers::pi * (i + 1) / kAround;
        const Real along = unit(rng);
        const Vec3 foot = radius * ((1 - along) * Vec3(std::cos(phi0), std::sin(phi0), 0) +
                                    along * Vec3(std::cos(phi1), std::sin(phi1), 0)) +
                          Vec3(0, 0, 0.05 + 0.35 * unit(rng));
        const Real mid = 0.5 * (phi0 + phi1);
        w.centres.push_back(foot - (r - 1e-3 * r) * Vec3(std::cos(mid), std::sin(mid), 0));
        std::vector<std::int32_t> near;
        for (std::size_t t = 0; t < w.mesh.triangles.size(); ++t) {
            const auto& tri = w.mesh.triangles[t];
            const Vec3 mid =
                (w.mesh.vertices[tri[0]] + w.mesh.vertices[tri[1]] + w.mesh.vertices[tri[2]]) / 3;
            Real bound = 0;
            for (const auto v : tri)
                bound = std::max(bound, (w.mesh.vertices[v] - mid).norm());
            if ((w.centres.back() - mid).norm() < r + skin + bound)
                near.push_back(static_cast<std::int32_t>(t));
        }
        w.candidates.push_back(std::move(near));
    }
    return w;
}

void sphereMeshContactsOnMembrane(benchmark::State& state) {
    const Real r = 1e-3 * static_cast<Real>(state.range(0));
    const Workload w = makeWorkload(2000, r, 0.2 * r);
    std::vector<MeshContact> out;
    std::size_t candidates = 0;
    for (const auto& c : w.candidates)
        candidates += c.size();
    for (auto _ : state) {
        out.clear();
        for (std::size_t s = 0; s < w.centres.size(); ++s)
            sphereMeshContacts(w.mesh, w.topology, w.centres[s], w.radius, w.candidates[s], out);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.centres.size()));
    state.counters["candidates/sphere"] = static_cast<double>(candidates) / w.centres.size();
    state.counters["contacts/sphere"] = static_cast<double>(out.size()) / w.centres.size();
}

} // namespace

// Sphere radius in mm: small, medium and large member spheres of a ballast clump.
BENCHMARK(sphereMeshContactsOnMembrane)->Arg(5)->Arg(10)->Arg(20);
