#include "abrade/shape/UnionMassProperties.hpp"

#include "abrade/core/Error.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace abrade {

namespace {

// Convergence rule (docs/mass-properties.md). The voxel-centre count of a curved body has
// no smooth O(h^k) error term that Richardson extrapolation could remove: over grid offsets
// it is unbiased and oscillates, with an RMS of about 0.25 (h/r)^2 relative for a sphere of
// radius r. So the voxel size is divided by kRefinement (which shrinks that RMS 4x) until
// the last change of volume and of polar moment is below kLastChangeFraction * tolerance
// and the change before it below kPreviousChangeFraction * tolerance; the finest level is
// returned. Its expected error is then about a quarter of the last change, i.e. ~tol/8.
constexpr Real kRefinement = 2.0;
constexpr Real kLastChangeFraction = 0.5;
constexpr Real kPreviousChangeFraction = 2.0;
constexpr std::size_t kMinLevels = 3;

// Coarsest voxel: half the smallest radius, but no finer than 1/16 of the largest radius
// (members much smaller than that hold < 1e-4 of a large member's volume and are picked
// up by the refinement if they matter). The odd kGridScale and the golden-ratio grid offsets
// keep members placed on simple lattices (a common way to build clumps) from sitting at
// the same position relative to every voxel grid, which would make their counting errors
// add up coherently instead of averaging out.
// Since h <= 0.46 r_max, the largest member always covers voxel centres (count > 0).
constexpr Real kCoarsestPerMinRadius = 0.5;
constexpr Real kCoarsestPerMaxRadius = 1.0 / 16.0;
constexpr Real kGridScale = 0.9137;
const Vec3 kGridOffset{0.3819660112501051, 0.2360679774997897, 0.1458980337503155};

constexpr Real kMaxTolerance = 0.1;

/// A member sphere in lattice units (voxel edge = 1, voxel (i,j,k) centred at (i,j,k)+0.5).
struct LatticeSphere {
    Vec3 centre;
    Real radius;
    std::int64_t kLo, kHi;
};

/// A run of voxels i in [lo, hi] of row j of the current slab.
struct Run {
    std::int64_t j, lo, hi;
};

/// Raw sums over the marked voxels of one level, lattice units relative to the reference
/// point: count, first moments, second moments.
struct VoxelSums {
    std::int64_t count = 0;
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
};

void validate(std::span<const Sphere> spheres, Real density, const VoxelOptions& options) {
    if (spheres.empty()) throw InputError("sphere list is empty: expected at least one sphere");
    validateSpheres(spheres, "sphere");
    if (!std::isfinite(density) || density <= 0.0) {
        throw InputError(
            fmt::format("density {} kg/m^3, expected a positive finite density", density));
    }
    if (!std::isfinite(options.relativeTolerance) || options.relativeTolerance <= 0.0 ||
        options.relativeTolerance > kMaxTolerance) {
        throw InputError(fmt::format("voxel relative tolerance {}, expected a value in (0, {}]",
                                     options.relativeTolerance, kMaxTolerance));
    }
    if (options.maxVoxels <= 0) {
        throw InputError(
            fmt::format("maxVoxels {}, expected a positive voxel budget", options.maxVoxels));
    }
}

MassProperties solidSphere(const Sphere& s, Real density) {
    MassProperties props{};
    props.volume = 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    props.mass = density * props.volume;
    props.centroid = s.centre;
    const Real moment = 0.4 * props.mass * s.radius * s.radius;
    props.inertia = moment * Mat3::Identity();
    props.principalMoments = Vec3::Constant(moment);
    props.principalAxes = Mat3::Identity();
    props.voxelSize = 0.0;
    return props;
}

/// The member that contains every other member, if any: then the union is that sphere.
std::optional<std::size_t> containingMember(std::span<const Sphere> spheres) {
    std::size_t largest = 0;
    for (std::size_t i = 1; i < spheres.size(); ++i) {
        if (spheres[i].radius > spheres[largest].radius) largest = i;
    }
    const Sphere& big = spheres[largest];
    for (const Sphere& s : spheres) {
        if ((s.centre - big.centre).norm() + s.radius > big.radius) return std::nullopt;
    }
    return largest;
}

/// Appends the runs of voxel centres of sphere s in slab k (centre z = k + 0.5).
void appendRuns(const LatticeSphere& s, std::int64_t k, std::vector<Run>& runs) {
    const Real dz = static_cast<Real>(k) + 0.5 - s.centre.z();
    const Real remZ = s.radius * s.radius - dz * dz;
    if (remZ < 0.0) return;
    const Real halfY = std::sqrt(remZ);
    const auto jLo = static_cast<std::int64_t>(std::ceil(s.centre.y() - halfY - 0.5));
    const auto jHi = static_cast<std::int64_t>(std::floor(s.centre.y() + halfY - 0.5));
    for (std::int64_t j = jLo; j <= jHi; ++j) {
        const Real dy = static_cast<Real>(j) + 0.5 - s.centre.y();
        const Real remY = remZ - dy * dy;
        if (remY < 0.0) continue;
        const Real halfX = std::sqrt(remY);
        const auto lo = static_cast<std::int64_t>(std::ceil(s.centre.x() - halfX - 0.5));
        const auto hi = static_cast<std::int64_t>(std::floor(s.centre.x() + halfX - 0.5));
        if (lo <= hi) runs.push_back({j, lo, hi});
    }
}

/// Adds the voxels i in [lo, hi] of row (j, k) to the sums, in lattice units relative to
/// the reference point (a voxel centre sits at index + 0.5 + kGridOffset). Closed-form
/// sums over the run: sum x = n xm, sum x^2 = n xm^2 + n (n^2 - 1) / 12.
void addRun(std::int64_t lo, std::int64_t hi, std::int64_t j, std::int64_t k, VoxelSums& sums) {
    const std::int64_t count = hi - lo + 1;
    const auto n = static_cast<Real>(count);
    const Real x = 0.5 * static_cast<Real>(lo + hi) + 0.5 + kGridOffset.x();
    const Real y = static_cast<Real>(j) + 0.5 + kGridOffset.y();
    const Real z = static_cast<Real>(k) + 0.5 + kGridOffset.z();
    sums.count += count;
    sums.first += n * Vec3(x, y, z);
    sums.second(0, 0) += n * x * x + n * (n * n - 1.0) / 12.0;
    sums.second(1, 1) += n * y * y;
    sums.second(2, 2) += n * z * z;
    sums.second(0, 1) += n * x * y;
    sums.second(0, 2) += n * x * z;
    sums.second(1, 2) += n * y * z;
}

/// Voxel sums of the union at voxel size h, lattice anchored at reference + kGridOffset h.
/// Slab by slab in z: each member crossing the slab emits its runs of voxel centres per row,
/// the runs are sorted and merged so that overlaps count once, and each merged run is summed
/// in closed form. Cost ~ sum of member cross-sections / h^2 per slab, memory ~ one slab.
VoxelSums sumVoxels(std::span<const Sphere> spheres, const Vec3& reference, Real h) {
    std::vector<LatticeSphere> lattice;
    lattice.reserve(spheres.size());
    for (const Sphere& s : spheres) {
        LatticeSphere ls;
        ls.centre = (s.centre - reference) / h - kGridOffset;
        ls.radius = s.radius / h;
        ls.kLo = static_cast<std::int64_t>(std::ceil(ls.centre.z() - ls.radius - 0.5));
        ls.kHi = static_cast<std::int64_t>(std::floor(ls.centre.z() + ls.radius - 0.5));
        if (ls.kLo <= ls.kHi) lattice.push_back(ls);
    }
    std::sort(lattice.begin(), lattice.end(),
              [](const LatticeSphere& a, const LatticeSphere& b) { return a.kLo < b.kLo; });

    VoxelSums sums;
    if (lattice.empty()) return sums;
    std::int64_t kEnd = lattice.front().kHi;
    for (const LatticeSphere& s : lattice)
        kEnd = std::max(kEnd, s.kHi);

    std::vector<std::size_t> active;
    std::vector<Run> runs;
    std::size_t next = 0;
    for (std::int64_t k = lattice.front().kLo; k <= kEnd; ++k) {
        while (next < lattice.size() && lattice[next].kLo <= k)
            active.push_back(next++);
        std::erase_if(active, [&](std::size_t s) { return lattice[s].kHi < k; });
        runs.clear();
        for (std::size_t s : active)
            appendRuns(lattice[s], k, runs);
        std::sort(runs.begin(), runs.end(),
                  [](const Run& a, const Run& b) { return a.j != b.j ? a.j < b.j : a.lo < b.lo; });
        for (std::size_t r = 0; r < runs.size();) {
            Run merged = runs[r++];
            while (r < runs.size() && runs[r].j == merged.j && runs[r].lo <= merged.hi + 1) {
                merged.hi = std::max(merged.hi, runs[r].hi);
                ++r;
            }
            addRun(merged.lo, merged.hi, merged.j, k, sums);
        }
    }
    return sums;
}

/// Mass properties from the voxel sums of a level (physics.md §3): each voxel of mass
/// m = density h^3 adds m[(x.x)I - x x^T] + m h^2/6 I; the tensor about the reference point
/// is then shifted to the centroid (parallel-axis theorem).
MassProperties fromSums(const VoxelSums& sums, const Vec3& reference, Real h, Real density) {
    MassProperties props{};
    const auto count = static_cast<Real>(sums.count);
    props.volume = count * h * h * h;
    props.mass = density * props.volume;
    props.voxelSize = h;
    // Central second moments in lattice units, per voxel: E[x x^T] - E[x] E[x]^T.
    const Vec3 mean = sums.first / count;
    Mat3 second = sums.second.selfadjointView<Eigen::Upper>();
    const Mat3 central = second / count - mean * mean.transpose();
    const Real unit = props.mass * h * h;
    props.centroid = reference + h * mean;
    props.inertia = unit * (central.trace() * Mat3::Identity() - central) +
                    props.mass * h * h / 6.0 * Mat3::Identity();
    return props;
}

/// Number of cells of the union's bounding box at voxel size h.
Real boundingBoxVoxels(std::span<const Sphere> spheres, Real h) {
    Vec3 lo = spheres.front().centre - Vec3::Constant(spheres.front().radius);
    Vec3 hi = spheres.front().centre + Vec3::Constant(spheres.front().radius);
    for (const Sphere& s : spheres) {
        lo = lo.cwiseMin(s.centre - Vec3::Constant(s.radius));
        hi = hi.cwiseMax(s.centre + Vec3::Constant(s.radius));
    }
    Real cells = 1.0;
    for (int a = 0; a < 3; ++a)
        cells *= std::ceil((hi[a] - lo[a]) / h) + 1.0;
    return cells;
}

/// Polar moment about the centroid, sum of m |x - c|^2 = trace(inertia) / 2, kg m^2.
Real polarMoment(const MassProperties& props) {
    return 0.5 * props.inertia.trace();
}

/// The convergence rule stated at the top of this file, on the volume and the polar moment
/// of the last three levels (coarsest first).
bool converged(const MassProperties& coarser, const MassProperties& coarse,
               const MassProperties& fine, Real tolerance) {
    const auto within = [&](Real qCoarser, Real qCoarse, Real qFine) {
        const Real scale = std::abs(qFine);
        return std::abs(qCoarse - qFine) <= kLastChangeFraction * tolerance * scale &&
               std::abs(qCoarser - qCoarse) <= kPreviousChangeFraction * tolerance * scale;
    };
    return within(coarser.volume, coarse.volume, fine.volume) &&
           within(polarMoment(coarser), polarMoment(coarse), polarMoment(fine));
}

} // namespace

void diagonaliseInertia(MassProperties& props) {
    const Eigen::SelfAdjointEigenSolver<Mat3> solver(props.inertia);
    if (solver.info() != Eigen::Success) {
        throw NumericalError("inertia tensor could not be diagonalised");
    }
    props.principalMoments = solver.eigenvalues();
    Mat3 axes = solver.eigenvectors();
    for (int c = 0; c < 2; ++c) {
        Eigen::Index largest = 0;
        axes.col(c).cwiseAbs().maxCoeff(&largest);
        if (axes(largest, c) < 0.0) axes.col(c) = -axes.col(c);
    }
    axes.col(2) = axes.col(0).cross(axes.col(1));
    props.principalAxes = axes;
}

MassProperties unionMassProperties(std::span<const Sphere> spheres, Real density,
                                   const VoxelOptions& options) {
    validate(spheres, density, options);
    if (const auto member = containingMember(spheres)) {
        return solidSphere(spheres[*member], density);
    }

    // Reference point: volume-weighted mean of the member centres, near the centroid, so
    // the parallel-axis shift loses no precision.
    Vec3 reference = Vec3::Zero();
    Real weight = 0.0;
    Real minRadius = spheres.front().radius;
    Real maxRadius = spheres.front().radius;
    for (const Sphere& s : spheres) {
        const Real w = s.radius * s.radius * s.radius;
        reference += w * s.centre;
        weight += w;
        minRadius = std::min(minRadius, s.radius);
        maxRadius = std::max(maxRadius, s.radius);
    }
    reference /= weight;

    const Real tolerance = options.relativeTolerance;
    Real h =
        kGridScale * std::max(kCoarsestPerMinRadius * minRadius, kCoarsestPerMaxRadius * maxRadius);
    std::vector<MassProperties> levels;
    for (;;) {
        const Real cells = boundingBoxVoxels(spheres, h);
        if (cells > static_cast<Real>(options.maxVoxels)) {
            throw InputError(fmt::format(
                "union of {} spheres: a relative tolerance of {} needs voxels of {:.3g} m, "
                "{:.3g} cells, more than maxVoxels = {}; raise maxVoxels or the tolerance",
                spheres.size(), tolerance, h, cells, options.maxVoxels));
        }
        levels.push_back(fromSums(sumVoxels(spheres, reference, h), reference, h, density));
        const std::size_t n = levels.size();
        if (n >= kMinLevels && converged(levels[n - 3], levels[n - 2], levels[n - 1], tolerance)) {
            break;
        }
        h /= kRefinement;
    }
    MassProperties result = levels.back();
    diagonaliseInertia(result);
    return result;
}

} // namespace abrade
