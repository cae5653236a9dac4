#include "abrade/lab/Grading.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/core/SeededRandom.hpp"
#include "abrade/io/AtomicFile.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace abrade {

namespace {

std::string mm(Real aperture) {
    return fmt::format("{:g} mm", 1e3 * aperture);
}

// Index of the sieve with this aperture, or the count if none (apertures compared to 1e-9
// relative: they come from the same decimal constants).
std::size_t sieveIndex(const GradingTable& table, Real aperture) {
    for (std::size_t i = 0; i < table.sieves.size(); ++i) {
        if (std::abs(table.sieves[i].aperture - aperture) <= 1e-9 * aperture) return i;
    }
    return table.sieves.size();
}

// The reachable limits of a non-decreasing curve: lo_k = max_{j ≤ k} min_j, hi_k =
// min_{j ≥ k} max_j, and the sieves they come from.
struct Reachable {
    std::vector<Real> lo, hi;
    std::vector<std::size_t> loFrom, hiFrom;
};

Reachable reachable(const GradingTable& table) {
    const std::size_t n = table.sieves.size();
    Reachable r{std::vector<Real>(n), std::vector<Real>(n), std::vector<std::size_t>(n),
                std::vector<std::size_t>(n)};
    for (std::size_t k = 0; k < n; ++k) {
        const bool rises = k == 0 || table.sieves[k].minPassing > r.lo[k - 1];
        r.lo[k] = rises ? table.sieves[k].minPassing : r.lo[k - 1];
        r.loFrom[k] = rises ? k : r.loFrom[k - 1];
    }
    for (std::size_t k = n; k-- > 0;) {
        const bool falls = k == n - 1 || table.sieves[k].maxPassing < r.hi[k + 1];
        r.hi[k] = falls ? table.sieves[k].maxPassing : r.hi[k + 1];
        r.hiFrom[k] = falls ? k : r.hiFrom[k + 1];
    }
    // The curve reaches 100% at the largest sieve (validated to allow it).
    r.lo[n - 1] = r.hi[n - 1] = 100.0;
    return r;
}

[[noreturn]] void invalid(const GradingTable& table, const std::string& what) {
    throw InputError(fmt::format("grading '{}': {}", table.name, what));
}

// Percent passing each aperture of `table` for particles of sieve sizes unitSieveSize·s.
std::vector<Real> passingPercent(const GradingTable& table, Real unitSieveSize,
                                 std::span<const Real> scales) {
    std::vector<std::pair<Real, Real>> bySize; // (sieve size, mass ∝ s³)
    bySize.reserve(scales.size());
    for (const Real s : scales)
        bySize.push_back({s * unitSieveSize, s * s * s});
    std::sort(bySize.begin(), bySize.end());
    Real total = 0;
    for (const auto& p : bySize)
        total += p.second;
    std::vector<Real> passing;
    Real below = 0;
    std::size_t i = 0;
    for (const SieveLimit& sieve : table.sieves) {
        while (i < bySize.size() && bySize[i].first <= sieve.aperture)
            below += bySize[i++].second;
        // below / total first: exactly 1 when everything passes.
        passing.push_back(100.0 * (below / total));
    }
    return passing;
}

// Expected particle count per unit mass share of each class of the curve, up to a common
// factor: mass uniform in ln a over [a0, a1] and particle mass ∝ a³ give
// ∫ da / (a · a³) / ln(a1/a0) = (a0⁻³ − a1⁻³) / (3 ln(a1/a0)).
std::vector<Real> countWeights(const GradingCurve& curve) {
    std::vector<Real> w;
    for (std::size_t k = 1; k < curve.apertures.size(); ++k) {
        const Real a0 = curve.apertures[k - 1], a1 = curve.apertures[k];
        const Real share = (curve.passing[k] - curve.passing[k - 1]) / 100.0;
        w.push_back(share * (std::pow(a0, -3) - std::pow(a1, -3)) / (3.0 * std::log(a1 / a0)));
    }
    return w;
}

// The scale whose sieve size, as checkGrading computes it (scale · unit), lies in (a0, a1]
// nearest to a: rounding of a / unit must not move a particle across a sieve.
Real scaleWithin(Real a, Real a0, Real a1, Real unit) {
    Real s = a / unit;
    while (s * unit > a1)
        s = std::nextafter(s, 0.0);
    while (s * unit <= a0)
        s = std::nextafter(s, a1);
    return s;
}

} // namespace

GradingTable en13450Ballast31_5to50A() {
    return {"EN 13450 31.5/50 category A",
            {{22.4e-3, 0, 3},
             {31.5e-3, 1, 25},
             {40e-3, 30, 65},
             {50e-3, 70, 99},
             {63e-3, 100, 100},
             {80e-3, 100, 100}},
            {{31.5e-3, 50e-3, 50}}};
}

void validateGradingTable(const GradingTable& table) {
    const auto& s = table.sieves;
    if (s.size() < 2) invalid(table, fmt::format("{} sieves; expected at least two", s.size()));
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (!(s[k].aperture > 0) || !std::isfinite(s[k].aperture))
            invalid(table, fmt::format("sieve {} has aperture {} m; expected a positive length", k,
                                       s[k].aperture));
        if (k > 0 && !(s[k].aperture > s[k - 1].aperture))
            invalid(table, fmt::format("sieve {} ({}) is not larger than sieve {} ({}); "
                                       "expected increasing apertures",
                                       k, mm(s[k].aperture), k - 1, mm(s[k - 1].aperture)));
        if (!(s[k].minPassing >= 0 && s[k].minPassing <= s[k].maxPassing && s[k].maxPassing <= 100))
            invalid(table, fmt::format("sieve {} allows {}–{}% passing; expected 0 ≤ min ≤ max "
                                       "≤ 100",
                                       mm(s[k].aperture), s[k].minPassing, s[k].maxPassing));
    }
    if (s.back().maxPassing < 100)
        invalid(table, fmt::format("the largest sieve ({}) allows at most {}% passing; expected "
                                   "100%, so that the largest particles are bounded",
                                   mm(s.back().aperture), s.back().maxPassing));
    const Reachable r = reachable(table);
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (r.lo[k] > r.hi[k])
            invalid(table, fmt::format("sieve {} needs at least {}% passing but sieve {} allows "
                                       "at most {}%; no non-decreasing curve fits",
                                       mm(s[r.loFrom[k]].aperture), r.lo[k],
                                       mm(s[r.hiFrom[k]].aperture), r.hi[k]));
    }
    for (const BandRequirement& b : table.bands) {
        const std::size_t lower = sieveIndex(table, b.lowerAperture);
        const std::size_t upper = sieveIndex(table, b.upperAperture);
        if (lower == s.size() || upper == s.size() || !(upper > lower))
            invalid(table, fmt::format("the band {}–{} is not between two of its sieves, lower "
                                       "first",
                                       mm(b.lowerAperture), mm(b.upperAperture)));
        if (!(b.minPercent >= 0 && b.minPercent <= 100))
            invalid(table, fmt::format("the band {}–{} needs {}%; expected 0–100",
                                       mm(b.lowerAperture), mm(b.upperAperture), b.minPercent));
        if (r.hi[upper] - r.lo[lower] < b.minPercent)
            invalid(table, fmt::format("the band {}–{} needs at least {}% but the limits allow "
                                       "at most {}% ({}% at most passing {}, {}% at least "
                                       "passing {})",
                                       mm(b.lowerAperture), mm(b.upperAperture), b.minPercent,
                                       r.hi[upper] - r.lo[lower], r.hi[upper], mm(b.upperAperture),
                                       r.lo[lower], mm(b.lowerAperture)));
    }
}

GradingCurve targetCurve(const GradingTable& table) {
    validateGradingTable(table);
    const auto& s = table.sieves;
    const Reachable r = reachable(table);
    std::vector<Real> p(s.size());
    for (std::size_t k = 0; k < s.size(); ++k)
        p[k] = 0.5 * (r.lo[k] + r.hi[k]);
    for (const BandRequirement& b : table.bands) {
        const std::size_t lower = sieveIndex(table, b.lowerAperture);
        const std::size_t upper = sieveIndex(table, b.upperAperture);
        const Real have = p[upper] - p[lower];
        if (have >= b.minPercent) continue;
        // Move the sieves up to `lower` towards their lowest reachable values and those from
        // `upper` on towards their highest, by the fraction t that leaves the band halfway
        // between its need and its most: the curve stays non-decreasing and inside.
        const Real most = r.hi[upper] - r.lo[lower];
        const Real t = (0.5 * (b.minPercent + most) - have) / (most - have);
        for (std::size_t k = 0; k <= lower; ++k)
            p[k] -= t * (p[k] - r.lo[k]);
        for (std::size_t k = upper; k < s.size(); ++k)
            p[k] += t * (r.hi[k] - p[k]);
    }
    for (const BandRequirement& b : table.bands) {
        const Real have =
            p[sieveIndex(table, b.upperAperture)] - p[sieveIndex(table, b.lowerAperture)];
        if (have < b.minPercent)
            invalid(table,
                    fmt::format("the bands cannot be met together by one curve ({}–{} "
                                "gets {}% of {}%)",
                                mm(b.lowerAperture), mm(b.upperAperture), have, b.minPercent));
    }
    GradingCurve curve;
    if (p.front() > 0) {
        // Mass passes the smallest sieve: the curve starts one sieve ratio below it.
        curve.apertures.push_back(s[0].aperture * s[0].aperture / s[1].aperture);
        curve.passing.push_back(0.0);
    }
    for (std::size_t k = 0; k < s.size(); ++k) {
        curve.apertures.push_back(s[k].aperture);
        curve.passing.push_back(p[k]);
    }
    return curve;
}

std::vector<Real> drawGradingScales(const GradingTable& table, Real unitSieveSize,
                                    std::size_t count, std::uint64_t seed) {
    const GradingCurve curve = targetCurve(table);
    if (count == 0) invalid(table, "0 particles requested; expected at least one");
    if (!(unitSieveSize > 0) || !std::isfinite(unitSieveSize))
        invalid(table,
                fmt::format("unit sieve size {} m; expected a positive length", unitSieveSize));
    const std::vector<Real> weight = countWeights(curve);
    const Real totalWeight = std::accumulate(weight.begin(), weight.end(), 0.0);

    // Largest remainders: floor of each expected count, then one more to the classes with
    // the largest fractional parts (ties to the smaller class) until the total is `count`.
    std::vector<std::size_t> n(weight.size());
    std::vector<std::pair<Real, std::size_t>> remainder;
    std::size_t assigned = 0;
    for (std::size_t k = 0; k < weight.size(); ++k) {
        const Real expected = static_cast<Real>(count) * weight[k] / totalWeight;
        n[k] = static_cast<std::size_t>(std::floor(expected));
        assigned += n[k];
        // A class without mass gets no particle, even when rounding leaves one over.
        if (weight[k] > 0) remainder.push_back({expected - std::floor(expected), k});
    }
    std::stable_sort(remainder.begin(), remainder.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (std::size_t i = 0; assigned < count; ++i, ++assigned)
        ++n[remainder[i % remainder.size()].second];

    SeededRandom random(seed);
    std::vector<Real> scales;
    scales.reserve(count);
    for (std::size_t k = 0; k < n.size(); ++k) {
        const Real a0 = curve.apertures[k], a1 = curve.apertures[k + 1];
        const Real c0 = std::pow(a0, -3), c1 = std::pow(a1, -3);
        for (std::size_t j = 0; j < n[k]; ++j) {
            // Stratified: one draw in each of n equal slices of the class's count; v ∈ (0, 1]
            // maps to sizes in (a0, a1], so a particle passes its class's upper sieve and is
            // retained on the lower one.
            const Real v =
                1.0 - (static_cast<Real>(j) + random.uniform()) / static_cast<Real>(n[k]);
            const Real a = std::pow(c0 - v * (c0 - c1), -1.0 / 3.0);
            scales.push_back(scaleWithin(a, a0, a1, unitSieveSize));
        }
    }
    // Fisher–Yates, so that the order says nothing about size.
    for (std::size_t i = scales.size(); i > 1; --i)
        std::swap(scales[i - 1], scales[static_cast<std::size_t>(random.index(i))]);

    const GradingCheck check = checkGrading(table, unitSieveSize, scales);
    for (const SieveCheck& c : check.sieves) {
        if (!c.ok)
            invalid(table, fmt::format("{} particles drawn (seed {}) give {:.3g}% passing {}, "
                                       "outside {}–{}%; expected more particles to resolve the "
                                       "envelope",
                                       count, seed, c.passing, mm(c.aperture), c.minPassing,
                                       c.maxPassing));
    }
    for (const BandCheck& c : check.bands) {
        if (!c.ok)
            invalid(table, fmt::format("{} particles drawn (seed {}) give {:.3g}% between {} "
                                       "and {}, below {}%; expected more particles",
                                       count, seed, c.percent, mm(c.band.lowerAperture),
                                       mm(c.band.upperAperture), c.band.minPercent));
    }
    return scales;
}

std::vector<Real> drawGradingScalesForMass(const GradingTable& table, Real unitSieveSize,
                                           Real unitVolume, Real density, Real totalMass,
                                           std::uint64_t seed) {
    const GradingCurve curve = targetCurve(table);
    for (const auto& [name, value] : {std::pair{"unit sieve size", unitSieveSize},
                                      {"unit volume", unitVolume},
                                      {"density", density},
                                      {"total mass", totalMass}}) {
        if (!(value > 0) || !std::isfinite(value))
            invalid(table, fmt::format("{} = {}; expected a positive value", name, value));
    }
    // Particle mass at sieve size a: density · unitVolume · (a / unitSieveSize)³. Per unit
    // mass, class k holds share_k · (a0⁻³ − a1⁻³) / (3 ln(a1/a0)) / (density · unitVolume /
    // unitSieveSize³) particles: the sum of countWeights over that factor.
    const std::vector<Real> weight = countWeights(curve);
    const Real perKg = std::accumulate(weight.begin(), weight.end(), 0.0) *
                       std::pow(unitSieveSize, 3) / (density * unitVolume);
    const Real expected = std::round(totalMass * perKg);
    if (expected < 1)
        invalid(table, fmt::format("a total mass of {} kg is less than one particle", totalMass));
    return drawGradingScales(table, unitSieveSize, static_cast<std::size_t>(expected), seed);
}

bool GradingCheck::ok() const {
    return std::all_of(sieves.begin(), sieves.end(), [](const auto& s) { return s.ok; }) &&
           std::all_of(bands.begin(), bands.end(), [](const auto& b) { return b.ok; });
}

GradingCheck checkGrading(const GradingTable& table, Real unitSieveSize,
                          std::span<const Real> scales) {
    validateGradingTable(table);
    if (scales.empty()) invalid(table, "no particles to sieve");
    for (const Real s : scales) {
        if (!(s > 0) || !std::isfinite(s))
            invalid(table, fmt::format("a particle has scale {}; expected a positive value", s));
    }
    const std::vector<Real> passing = passingPercent(table, unitSieveSize, scales);
    GradingCheck check;
    for (std::size_t k = 0; k < table.sieves.size(); ++k) {
        const SieveLimit& s = table.sieves[k];
        check.sieves.push_back({s.aperture, passing[k], s.minPassing, s.maxPassing,
                                passing[k] >= s.minPassing && passing[k] <= s.maxPassing});
    }
    for (const BandRequirement& b : table.bands) {
        const Real percent = passing[sieveIndex(table, b.upperAperture)] -
                             passing[sieveIndex(table, b.lowerAperture)];
        check.bands.push_back({b, percent, percent >= b.minPercent});
    }
    return check;
}

std::string gradingCsv(const GradingCheck& check) {
    std::string out = "aperture_mm,passing_percent,min_percent,max_percent\n";
    for (const SieveCheck& s : check.sieves)
        out +=
            fmt::format("{},{},{},{}\n", 1e3 * s.aperture, s.passing, s.minPassing, s.maxPassing);
    return out;
}

void writeGradingCsv(const std::filesystem::path& path, const GradingCheck& check) {
    writeFileAtomically(path, gradingCsv(check));
}

} // namespace abrade
