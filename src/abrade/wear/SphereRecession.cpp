#include "abrade/wear/SphereRecession.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/wear/ExposedShell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace abrade {

namespace {

constexpr Real kMaxTolerance = 0.1;
constexpr int kMaxDepthLimit = 12;
// The solve on one quadrature stops when the removed volume is within this fraction of
// the volume tolerance of the request: small against the quadrature's own error.
constexpr Real kSolveFraction = 0.05;
// A quadrature is accepted when this many estimated standard errors fit in the tolerance.
constexpr Real kStandardErrors = 3.0;
// The first quadrature reaches as deep as the two-sphere estimate for kFirstReach times
// the request; if that is not enough, kReachGrowth times deeper each time.
constexpr Real kFirstReach = 4.0;
constexpr Real kReachGrowth = 8.0;

// Newton steps per solve before giving up on a tighter one (bisection halves the bracket
// each time a step is refused, so 100 reach round-off).
constexpr int kMaxSolveSteps = 100;

/// Everything but the index, which recessionParent checks.
void validate(std::span<const Sphere> members, Real volume, const RecessionOptions& options) {
    validateSpheres(members, "member");
    if (!std::isfinite(volume) || volume < 0.0) {
        throw InputError(
            fmt::format("wear volume {} m^3, expected a non-negative finite volume", volume));
    }
    if (!std::isfinite(options.volumeTolerance) || options.volumeTolerance <= 0.0 ||
        options.volumeTolerance > kMaxTolerance) {
        throw InputError(fmt::format("recession volume tolerance {}, expected a value in (0, {}]",
                                     options.volumeTolerance, kMaxTolerance));
    }
    if (options.initialDepth < 0 || options.maxDepth < options.initialDepth ||
        options.maxDepth > kMaxDepthLimit) {
        throw InputError(fmt::format(
            "recession cell depth {} to {}, expected 0 <= initialDepth <= maxDepth <= {}",
            options.initialDepth, options.maxDepth, kMaxDepthLimit));
    }
}

/// A lone sphere (no overlapping member) shrinks about its centre; the removed shell is
/// exact: volume 4/3 pi (r^3 - r'^3), first moment V c, second moment V c c^T +
/// 4 pi / 15 (r^5 - r'^5) 1. It can give at most its whole volume (radius 0, merged).
RecessionResult shrinkConcentrically(const Sphere& s, Real volume) {
    const Real whole = 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    RecessionResult out{s, -1, 0.0, false, {}, 0, 0.0};
    Real radius = 0.0;
    if (volume >= whole) {
        out.merged = true;
        out.leftoverVolume = volume - whole;
    } else {
        radius =
            std::cbrt(s.radius * s.radius * s.radius - 3.0 * volume / (4.0 * std::numbers::pi));
    }
    out.sphere.radius = radius;
    const Real removed = std::min(volume, whole);
    const Real r5 = std::pow(s.radius, 5) - std::pow(radius, 5);
    out.region.volume = removed;
    out.region.firstMoment = removed * s.centre;
    out.region.secondMoment = removed * s.centre * s.centre.transpose() +
                              4.0 * std::numbers::pi / 15.0 * r5 * Mat3::Identity();
    return out;
}

/// The fixed-circle family of member s receding towards parent L (physics.md §9), the two
/// spheres' surfaces crossing (|R - r| < d < R + r). rho is taken from the product form
/// rho^2 = ((R + r)^2 - d^2)(d^2 - (R - r)^2) / (4 d^2), which keeps its precision when
/// the circle is small.
RecessionFamily familyOf(const Sphere& s, const Sphere& parent) {
    const Vec3 offset = s.centre - parent.centre;
    const Real d = offset.norm();
    const Real r = s.radius;
    const Real big = parent.radius;
    const Real a = (d * d + big * big - r * r) / (2.0 * d);
    const Real rho2 =
        ((big + r) * (big + r) - d * d) * (d * d - (big - r) * (big - r)) / (4.0 * d * d);
    RecessionFamily family{};
    family.axis = offset / d;
    family.circleCentre = parent.centre + a * family.axis;
    family.circleRadius = std::sqrt(std::max(rho2, 0.0));
    family.startOffset = (d * d + r * r - big * big) / (2.0 * d);
    family.mergeOffset = -a;
    return family;
}

/// Volume of the cap of the family's sphere at `offset` beyond the circle's plane: a cap
/// of height h on a circle of radius rho holds pi h (h^2 + 3 rho^2) / 6, m^3.
Real capVolume(const RecessionFamily& family, Real offset) {
    const Real rho = family.circleRadius;
    const Real h = familyExitDistance(1.0, offset, rho);
    return std::numbers::pi * h * (h * h + 3.0 * rho * rho) / 6.0;
}

/// Two-sphere (lens) estimate: the offset at which the member's cap beyond the circle's
/// plane has lost `volume`, ignoring every other member. The inverse of capVolume is the
/// real root of the cubic (Cardano, in a form without cancellation), and h = delta +
/// r(delta) gives delta = (h^2 - rho^2) / (2 h) (docs/wear-geometry.md). Clamped to the
/// merge.
Real lensOffset(const RecessionFamily& family, Real volume) {
    const Real rho = family.circleRadius;
    const Real target = capVolume(family, family.startOffset) - volume;
    if (!(target > capVolume(family, family.mergeOffset))) return family.mergeOffset;
    const Real q = 6.0 * target / std::numbers::pi;
    const Real rho2 = rho * rho;
    const Real w = std::cbrt(0.5 * q + std::sqrt(0.25 * q * q + rho2 * rho2 * rho2));
    const Real h = q / (w * w + rho2 + rho2 * rho2 / (w * w));
    return std::clamp((h * h - rho2) / (2.0 * h), family.mergeOffset, family.startOffset);
}

/// The offset at which the quadrature's removed volume matches the request.
struct Solution {
    Real offset;
    ExposedShell::Estimate estimate;
    bool merged;
};

/// Safeguarded Newton on the quadrature's removed volume, which falls monotonically from
/// its value at the low offset to 0 at the start offset; the bracket shrinks with every
/// evaluation and a step leaving it is replaced by bisection. The low offset itself is
/// evaluated only when a step would go below the bracket: if even it removes less than
/// requested, the solution is `merged` there. `evaluations` counts the evaluations.
Solution solve(const ExposedShell& shell, const RecessionFamily& family, Real lowOffset,
               Real volume, Real guess, Real tolerance, int& evaluations) {
    Real lo = lowOffset;          // removes more than requested, once checked
    Real hi = family.startOffset; // removes nothing
    bool loChecked = false;
    Real x = (guess > lo && guess < hi) ? guess : 0.5 * (lo + hi);
    ExposedShell::Estimate at{};
    for (int step = 0; step < kMaxSolveSteps; ++step) {
        at = shell.volume(x);
        ++evaluations;
        const Real excess = at.volume - volume;
        if (std::abs(excess) <= tolerance * volume) break;
        if (excess > 0.0) {
            lo = x;
            loChecked = true;
        } else {
            hi = x;
        }
        Real next = at.slope < 0.0 ? x - excess / at.slope : lo;
        if (!(next > lo)) {
            if (!loChecked) {
                const ExposedShell::Estimate most = shell.volume(lowOffset);
                ++evaluations;
                if (most.volume <= volume) return {lowOffset, most, true};
                loChecked = true;
            }
            next = 0.5 * (lo + hi);
        }
        if (!(next < hi)) next = 0.5 * (lo + hi);
        if (next == x) break;
        x = next;
    }
    return {x, at, false};
}

} // namespace

int recessionParent(std::span<const Sphere> members, int index) {
    if (index < 0 || static_cast<std::size_t>(index) >= members.size()) {
        throw InputError(fmt::format("member index {} out of range: the clump has {} members",
                                     index, members.size()));
    }
    const Sphere& s = members[static_cast<std::size_t>(index)];
    int best = -1;
    Real bestRadius = 0.0;
    Real bestDistance = 0.0;
    for (std::size_t j = 0; j < members.size(); ++j) {
        if (static_cast<int>(j) == index) continue;
        const Sphere& other = members[j];
        const Real distance = (other.centre - s.centre).norm();
        if (distance >= other.radius + s.radius) continue;
        // A member inside s is hidden by it (unless s is inside it too: a duplicate).
        if (distance + other.radius <= s.radius && distance + s.radius > other.radius) continue;
        if (best < 0 || other.radius > bestRadius ||
            (other.radius == bestRadius && distance < bestDistance)) {
            best = static_cast<int>(j);
            bestRadius = other.radius;
            bestDistance = distance;
        }
    }
    return best;
}

RecessionResult recedeSphere(std::span<const Sphere> members, int index, Real volume,
                             const RecessionOptions& options) {
    validate(members, volume, options);
    const Sphere& s = members[static_cast<std::size_t>(index)];
    const int parent = recessionParent(members, index);
    RecessionResult out{s, parent, 0.0, false, {}, 0, 0.0};
    if (volume == 0.0) return out;
    if (parent < 0) return shrinkConcentrically(s, volume);

    const Sphere& big = members[static_cast<std::size_t>(parent)];
    if ((s.centre - big.centre).norm() + s.radius <= big.radius) {
        // Already inside the parent: it adds nothing to the union, so nothing can go.
        out.merged = true;
        out.leftoverVolume = volume;
        return out;
    }

    const RecessionFamily family = familyOf(s, big);
    // Buffers kept per thread between events, so that an event allocates nothing once
    // warm; the results do not depend on them.
    thread_local std::vector<Sphere> others;
    thread_local ExposedShell shell;
    // The parent is left out: along every ray it ends at the merged exit, below any
    // removed segment (docs/wear-geometry.md).
    others.clear();
    for (std::size_t j = 0; j < members.size(); ++j) {
        if (static_cast<int>(j) != index && static_cast<int>(j) != parent) {
            others.push_back(members[j]);
        }
    }

    // The quadrature covers offsets down to `low`: a few times the two-sphere estimate's
    // depth, deeper (down to the merge) if that does not remove enough. Then the cells
    // carrying most of the variance are split until the error estimate meets the
    // tolerance (docs/wear-geometry.md).
    const Real tolerance = options.volumeTolerance;
    const Real target = tolerance * volume / kStandardErrors;
    const Real solveTolerance = kSolveFraction * tolerance;
    Real reach = kFirstReach;
    for (;;) {
        const Real low = lensOffset(family, reach * volume);
        // Merged above the true merge: the range was too shallow for the request.
        const auto shallow = [&](const Solution& solution) {
            return solution.merged && low > family.mergeOffset;
        };
        shell.build(family, others, low, options.initialDepth);
        Solution solution = solve(shell, family, low, volume, lensOffset(family, volume),
                                  solveTolerance, out.iterations);
        while (!shallow(solution) &&
               shell.refine(solution.offset, target * target, options.maxDepth) > 0) {
            solution =
                solve(shell, family, low, volume, solution.offset, solveTolerance, out.iterations);
        }
        if (shallow(solution)) {
            // What the range did remove, against the two-sphere volume of the range, says
            // how exposed the member is: reach kFirstReach times the depth that exposure
            // would need (at least kReachGrowth times deeper; straight to the merge when
            // nothing is exposed).
            const Real lensVolume = capVolume(family, family.startOffset) - capVolume(family, low);
            const Real exposure = solution.estimate.volume / lensVolume;
            reach = exposure > 0.0 ? std::max(kReachGrowth * reach, kFirstReach / exposure)
                                   : std::numeric_limits<Real>::infinity();
            continue;
        }
        out.errorEstimate = std::sqrt(shell.variance(solution.offset)) / volume;
        out.merged = solution.merged;
        out.sphere = solution.merged ? big : family.sphereAt(solution.offset);
        out.region = shell.region(solution.offset);
        out.leftoverVolume = solution.merged ? volume - out.region.volume : 0.0;
        return out;
    }
}

} // namespace abrade
