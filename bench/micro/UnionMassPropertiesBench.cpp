// Run time of the voxel mass properties of a clump of 200 random overlapping spheres at the
// default tolerance (docs/mass-properties.md). Figures are printed, never asserted.

#include "abrade/shape/UnionMassProperties.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using abrade::Real;
using abrade::Sphere;
using abrade::Vec3;

/// n spheres of radius 5-15 mm with centres uniform in a cube sized so that they overlap
/// into one ballast-like lump (a portable LCG, so the clump is the same everywhere).
std::vector<Sphere> randomClump(int n) {
    std::uint32_t state = 2024u;
    const auto uniform = [&state]() {
        state = state * 1664525u + 1013904223u;
        return (static_cast<Real>(state >> 8) + 0.5) / 16777216.0;
    };
    const Real side = 0.02 * std::cbrt(static_cast<Real>(n));
    std::vector<Sphere> spheres;
    for (int i = 0; i < n; ++i) {
        const Vec3 centre(uniform(), uniform(), uniform());
        spheres.push_back({side * centre, 0.005 + 0.01 * uniform()});
    }
    return spheres;
}

void unionOfRandomSpheres(benchmark::State& state) {
    const std::vector<Sphere> spheres = randomClump(static_cast<int>(state.range(0)));
    Real voxelSize = 0.0;
    for (auto _ : state) {
        const abrade::MassProperties props = abrade::unionMassProperties(spheres, 2650.0);
        benchmark::DoNotOptimize(props.inertia);
        voxelSize = props.voxelSize;
    }
    state.counters["voxel_mm"] = 1e3 * voxelSize;
}

BENCHMARK(unionOfRandomSpheres)->Arg(20)->Arg(200)->Unit(benchmark::kMillisecond);

} // namespace
