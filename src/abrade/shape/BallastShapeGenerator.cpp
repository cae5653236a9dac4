#include "abrade/shape/BallastShapeGenerator.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/core/SeededRandom.hpp"
#include "abrade/shape/ConvexPolytope.hpp"
#include "abrade/shape/MeshRefinement.hpp"
#include "abrade/shape/ParticleShape.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace abrade {

namespace {

// Irregularity at 1: up to kMaxChips chips, each kChipDepth deep (fraction of the radius
// from the centroid) at most, and a face waviness of kWaviness at most.
constexpr int kMaxChips = 6;
constexpr Real kChipDepthMin = 0.03, kChipDepthMax = 0.06;
// Chip radii in units of the stone thickness T.
constexpr Real kChipRadiusMin = 0.25, kChipRadiusMax = 0.5;
constexpr Real kWaviness = 0.01;
constexpr int kWaves = 3;
// Wavelengths of the waviness in units of T.
constexpr Real kWavelengthMin = 0.6, kWavelengthMax = 1.2;
// Jitter of the fracture normals about their Fibonacci-lattice positions, in lattice spacings.
constexpr Real kNormalJitter = 0.4;

template <class T> void requireRange(const char* name, T value, T low, T high) {
    if (!(value >= low && value <= high)) {
        throw InputError(fmt::format("ballast shape: {} = {}; expected a value in [{}, {}]", name,
                                     value, low, high));
    }
}

// Support distance of the ellipsoid with half axes h along unit n: √(Σ h_k² n_k²).
Real ellipsoidSupport(const Vec3& h, const Vec3& n) {
    return h.cwiseProduct(n).norm();
}

// A rotation uniformly distributed over SO(3): a normalised 4-vector of normal deviates.
Quat randomRotation(SeededRandom& random) {
    const Real w = random.normal(), x = random.normal(), y = random.normal(), z = random.normal();
    return Quat(w, x, y, z).normalized();
}

// The convex stone: half-spaces touching (or cutting into) the ellipsoid with half axes h,
// their normals a randomly turned and jittered Fibonacci lattice so that every direction is
// cut and the result is bounded well inside the starting box.
TriangleMesh fracturedPolytope(const BallastShapeParams& p, const Vec3& h, SeededRandom& random) {
    ConvexPolytope stone(2.0 * h);
    const Quat turn = randomRotation(random);
    const int n = p.cutPlanes;
    const Real goldenAngle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Real spacing = std::sqrt(4.0 * std::numbers::pi / n);
    for (int i = 0; i < n; ++i) {
        const Real z = 1.0 - (2.0 * i + 1.0) / n;
        const Real r = std::sqrt(1.0 - z * z);
        const Vec3 lattice(r * std::cos(goldenAngle * i), r * std::sin(goldenAngle * i), z);
        const Vec3 normal =
            (turn * lattice + kNormalJitter * spacing * random.unitVector()).normalized();
        // Depth u² · spread: most planes near tangent, a few cutting deep.
        const Real u = random.uniform();
        stone.cut(normal, ellipsoidSupport(h, normal) * (1.0 - p.cutDepthSpread * u * u));
    }
    return stone.triangulate();
}

// Radial chips and waviness about the centroid c: x → c + λ(x)(x − c) with λ ∈ (0.6, 1].
// Every triangle of a convex surface spans a positive tetrahedron with c, and scaling its
// corners by positive factors keeps that sign and its cone of directions from c: the cones
// still tile the sphere once, so the surface stays embedded and outward.
void chipAndRoughen(TriangleMesh& mesh, const Vec3& c, Real irregularity, Real thickness,
                    SeededRandom& random) {
    struct Chip {
        Vec3 centre;
        Real radius;
        Real depth;
    };
    std::vector<Chip> chips;
    const int chipCount = static_cast<int>(std::lround(irregularity * kMaxChips));
    for (int k = 0; k < chipCount; ++k) {
        const auto v = static_cast<std::size_t>(random.index(mesh.vertices.size()));
        chips.push_back({mesh.vertices[v],
                         thickness * random.uniform(kChipRadiusMin, kChipRadiusMax),
                         irregularity * random.uniform(kChipDepthMin, kChipDepthMax)});
    }
    struct Wave {
        Vec3 k;
        Real phase;
    };
    std::vector<Wave> waves;
    for (int j = 0; j < kWaves; ++j) {
        const Real wavelength = thickness * random.uniform(kWavelengthMin, kWavelengthMax);
        waves.push_back({2.0 * std::numbers::pi / wavelength * random.unitVector(),
                         2.0 * std::numbers::pi * random.uniform()});
    }
    for (Vec3& x : mesh.vertices) {
        Real shrink = 0;
        for (const Chip& chip : chips) {
            // (1 − s²)²: a smooth scoop, flat-bottomed and tangent to the surface at its rim.
            const Real s2 = (x - chip.centre).squaredNorm() / (chip.radius * chip.radius);
            if (s2 < 1) shrink += chip.depth * (1 - s2) * (1 - s2);
        }
        Real wave = 0;
        for (const Wave& w : waves)
            wave += std::sin(w.k.dot(x) + w.phase);
        shrink += irregularity * kWaviness * 0.5 * (1.0 + wave / kWaves);
        x = c + (1.0 - shrink) * (x - c);
    }
}

// Moves the mesh to its principal frame (centroid at 0, axes of decreasing extent along x, y,
// z) and stretches each axis to the target extent. The stretch is diagonal in the principal
// frame, so the second moment stays diagonal: the axes are still principal and the extents
// are exactly the targets.
void toPrincipalFrame(TriangleMesh& mesh, const Vec3& targetExtents) {
    const SolidProperties solid = solidProperties(mesh);
    const Eigen::SelfAdjointEigenSolver<Mat3> solver(solid.secondMoment);
    std::array<std::pair<Real, Vec3>, 3> axes;
    for (int k = 0; k < 3; ++k) {
        const Vec3 e = solver.eigenvectors().col(k);
        Real low = std::numeric_limits<Real>::infinity();
        Real high = -low;
        for (const Vec3& x : mesh.vertices) {
            low = std::min(low, e.dot(x));
            high = std::max(high, e.dot(x));
        }
        axes[static_cast<std::size_t>(k)] = {high - low, e};
    }
    std::sort(axes.begin(), axes.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    // Right-handed, so that the map keeps the orientation of the triangles.
    axes[2].second = axes[0].second.cross(axes[1].second);
    Mat3 map;
    for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<std::size_t>(k);
        map.row(k) = (targetExtents[k] / axes[i].first) * axes[i].second.transpose();
    }
    for (Vec3& x : mesh.vertices)
        x = map * (x - solid.centroid);
    // Rounding leaves the centroid ~1e-17 off; put it at 0 to the last bit we can.
    const Vec3 centroid = solidProperties(mesh).centroid;
    for (Vec3& x : mesh.vertices)
        x -= centroid;
}

// Every directed edge once and its reverse once: closed, manifold, consistently oriented.
void requireClosedOriented(const TriangleMesh& mesh, std::uint64_t seed) {
    std::vector<std::uint64_t> directed;
    directed.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            directed.push_back(static_cast<std::uint64_t>(t[k]) << 32 |
                               static_cast<std::uint64_t>(t[(k + 1) % 3]));
        }
    }
    std::sort(directed.begin(), directed.end());
    const bool unique = std::adjacent_find(directed.begin(), directed.end()) == directed.end();
    const bool paired = std::all_of(directed.begin(), directed.end(), [&](std::uint64_t e) {
        const std::uint64_t reverse = (e & 0xffffffffu) << 32 | e >> 32;
        return std::binary_search(directed.begin(), directed.end(), reverse);
    });
    if (!unique || !paired || !(solidProperties(mesh).volume > 0)) {
        throw NumericalError(fmt::format("ballast shape (seed {}): the generated surface is not "
                                         "a closed outward-oriented manifold",
                                         seed));
    }
}

} // namespace

void validateBallastShapeParams(const BallastShapeParams& p) {
    requireRange("cutPlanes", p.cutPlanes, 4, 200);
    requireRange("widthRatio", p.widthRatio, 1.0, 100.0);
    requireRange("lengthRatio", p.lengthRatio, p.widthRatio, 100.0);
    requireRange("cutDepthSpread", p.cutDepthSpread, 0.0, 0.6);
    requireRange("irregularity", p.irregularity, 0.0, 1.0);
    requireRange("vertexCount", p.vertexCount, std::int32_t{500}, std::int32_t{2'000'000});
    if (!(p.width > 0) || !std::isfinite(p.width)) {
        throw InputError(
            fmt::format("ballast shape: width = {} m; expected a positive length", p.width));
    }
}

TriangleMesh generateBallastShape(const BallastShapeParams& p) {
    validateBallastShapeParams(p);
    SeededRandom random(p.seed);
    // Built at thickness 1; the final stretch sets the true size.
    const Vec3 halfAxes(0.5 * p.lengthRatio, 0.5 * p.widthRatio, 0.5);
    TriangleMesh mesh = fracturedPolytope(p, halfAxes, random);
    refineLongestEdges(mesh, p.vertexCount);
    if (p.irregularity > 0) {
        chipAndRoughen(mesh, solidProperties(mesh).centroid, p.irregularity, 1.0, random);
    }
    const Real thickness = p.width / p.widthRatio;
    toPrincipalFrame(mesh, thickness * Vec3(p.lengthRatio, p.widthRatio, 1.0));
    requireClosedOriented(mesh, p.seed);
    return mesh;
}

} // namespace abrade
