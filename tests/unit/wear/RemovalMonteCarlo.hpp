#pragma once
/// Independent Monte Carlo counts of the union volume a recession event removes, for the
/// wear tests. They share no code with src/abrade/wear: points are tested against the
/// member spheres one by one.

#include "abrade/core/SeededRandom.hpp"
#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace abrade::test {

/// Monte Carlo estimate of a region's moments, with the standard error of its volume.
struct RegionEstimate {
    Real volume = 0.0;
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    Real volumeError = 0.0; // one standard error, m^3
    std::int64_t added = 0; // samples in the new union but not in the old one
};

inline bool inside(const Sphere& s, const Vec3& x) {
    return (x - s.centre).squaredNorm() <= s.radius * s.radius;
}

/// True if x lies in some member other than `index`.
inline bool insideOthers(std::span<const Sphere> members, int index, const Vec3& x) {
    for (std::size_t j = 0; j < members.size(); ++j) {
        if (static_cast<int>(j) != index && inside(members[j], x)) return true;
    }
    return false;
}

/// Uniform samples in the bounding box of the old and new member `index`. Outside both,
/// the two unions agree (their other members are the same), so a point is removed iff it
/// is in the old sphere, not in the new one and in no other member; `added` counts the
/// points of the new sphere in neither the old one nor another member (expected 0).
inline RegionEstimate boxMonteCarlo(std::span<const Sphere> members, int index, const Sphere& after,
                                    std::int64_t samples, std::uint64_t seed) {
    const Sphere& before = members[static_cast<std::size_t>(index)];
    const Vec3 lo = (before.centre - Vec3::Constant(before.radius))
                        .cwiseMin(after.centre - Vec3::Constant(after.radius));
    const Vec3 hi = (before.centre + Vec3::Constant(before.radius))
                        .cwiseMax(after.centre + Vec3::Constant(after.radius));
    const Real box = (hi - lo).prod();
    SeededRandom random(seed);
    RegionEstimate out;
    std::int64_t hits = 0;
    for (std::int64_t n = 0; n < samples; ++n) {
        const Vec3 x(random.uniform(lo.x(), hi.x()), random.uniform(lo.y(), hi.y()),
                     random.uniform(lo.z(), hi.z()));
        const bool inOld = inside(before, x);
        const bool inNew = inside(after, x);
        if (inOld == inNew || insideOthers(members, index, x)) continue;
        if (inNew) {
            ++out.added;
            continue;
        }
        ++hits;
        out.first += x;
        out.second += x * x.transpose();
    }
    const Real cell = box / static_cast<Real>(samples);
    const Real p = static_cast<Real>(hits) / static_cast<Real>(samples);
    out.volume = static_cast<Real>(hits) * cell;
    out.first *= cell;
    out.second *= cell;
    out.volumeError = box * std::sqrt(p * (1.0 - p) / static_cast<Real>(samples));
    return out;
}

/// Distance along the unit ray omega from p (inside s) to the surface of s.
inline Real exitDistance(const Sphere& s, const Vec3& p, const Vec3& omega) {
    const Vec3 v = s.centre - p;
    const Real b = omega.dot(v);
    return b + std::sqrt(b * b - v.squaredNorm() + s.radius * s.radius);
}

/// Importance-sampled estimate for thin removals: directions over the hemisphere on the
/// member's side of the circle it shares with `parent`, from the circle's centre P (inside
/// both the old and the new sphere), one at a random place in each of n x 4n equal cells
/// of (cos angle, azimuth) (jittered sampling); on each ray a point with density ~ t^2
/// between the exits of the new and the old sphere, weighted by that segment's volume per
/// steradian. The point counts when it is in no other member. volumeError is the plain
/// Monte Carlo standard error, an upper bound for the jittered one. Relies on the removed
/// region lying between the two exits on such rays, which boxMonteCarlo checks.
inline RegionEstimate rayMonteCarlo(std::span<const Sphere> members, int index, int parent,
                                    const Sphere& after, int strata, std::uint64_t seed) {
    const Sphere& before = members[static_cast<std::size_t>(index)];
    const Sphere& big = members[static_cast<std::size_t>(parent)];
    const Vec3 axis = (before.centre - big.centre).normalized();
    const Real d = (before.centre - big.centre).norm();
    const Real a = (d * d + big.radius * big.radius - before.radius * before.radius) / (2 * d);
    const Vec3 p = big.centre + a * axis;
    const Vec3 e1 = axis.unitOrthogonal();
    const Vec3 e2 = axis.cross(e1);
    // Only members overlapping the old sphere can hold points of it.
    std::vector<Sphere> near;
    for (std::size_t j = 0; j < members.size(); ++j) {
        const Sphere& s = members[j];
        if (static_cast<int>(j) != index &&
            (s.centre - before.centre).norm() < s.radius + before.radius) {
            near.push_back(s);
        }
    }
    SeededRandom random(seed);
    RegionEstimate out;
    Real sum = 0.0;
    Real sumSq = 0.0;
    const int nMu = strata;
    const int nPhi = 4 * strata;
    for (int i = 0; i < nMu; ++i) {
        for (int k = 0; k < nPhi; ++k) {
            const Real mu = (i + random.uniform()) / nMu;
            const Real phi = 2.0 * std::numbers::pi * (k + random.uniform()) / nPhi;
            const Real s = std::sqrt(1.0 - mu * mu);
            const Vec3 omega = mu * axis + s * (std::cos(phi) * e1 + std::sin(phi) * e2);
            const Real t1 = exitDistance(after, p, omega);
            const Real t2 = exitDistance(before, p, omega);
            const Real c1 = t1 * t1 * t1;
            const Real c2 = t2 * t2 * t2;
            const Real t = std::cbrt(c1 + random.uniform() * (c2 - c1));
            const Vec3 x = p + t * omega;
            bool covered = false;
            for (const Sphere& o : near)
                covered = covered || inside(o, x);
            if (covered) continue;
            const Real w = 2.0 * std::numbers::pi * (c2 - c1) / 3.0;
            sum += w;
            sumSq += w * w;
            out.first += w * x;
            out.second += w * x * x.transpose();
        }
    }
    const auto count = static_cast<Real>(nMu) * nPhi;
    out.volume = sum / count;
    out.first /= count;
    out.second /= count;
    out.volumeError = std::sqrt((sumSq / count - out.volume * out.volume) / count);
    return out;
}

} // namespace abrade::test
