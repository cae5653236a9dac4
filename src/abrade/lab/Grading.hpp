#pragma once
/// Particle size distributions by sieving: a grading envelope (percent passing limits per
/// sieve), the draw of particle scales that meets it, and the check of a drawn sample.
/// Method in docs/ballast-shape.md; the default envelope is physics.md §6.

#include "abrade/core/Types.hpp"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace abrade {

/// One sieve of an envelope: square aperture and the allowed cumulative mass passing.
struct SieveLimit {
    /// Side of the square aperture, m.
    Real aperture;
    /// Least mass passing, % of the total.
    Real minPassing;
    /// Largest mass passing, % of the total.
    Real maxPassing;
};

/// A mass share that must lie between two sieves of the envelope (passing the upper one,
/// retained on the lower one).
struct BandRequirement {
    /// Aperture of the lower sieve, m; must be one of the envelope's apertures.
    Real lowerAperture;
    /// Aperture of the upper sieve, m; must be one of the envelope's apertures.
    Real upperAperture;
    /// Least mass between them, % of the total.
    Real minPercent;
};

/// A grading envelope: what a configuration file fills. Plain value.
struct GradingTable {
    /// Name used in messages.
    std::string name;
    /// Sieves in strictly increasing order of aperture. The largest must allow 100% passing.
    std::vector<SieveLimit> sieves;
    /// Extra requirements on the mass between two sieves.
    std::vector<BandRequirement> bands;
};

/// BS EN 13450:2013 railway ballast 31.5/50, grading category A (physics.md §6): 80 and
/// 63 mm 100%, 50 mm 70–99%, 40 mm 30–65%, 31.5 mm 1–25%, 22.4 mm 0–3%, and at least 50%
/// between 31.5 and 50 mm.
GradingTable en13450Ballast31_5to50A();

/// A cumulative mass-passing curve: percent passing (0–100, non-decreasing) at increasing
/// apertures (m), linear in log(aperture) between the points.
struct GradingCurve {
    /// Apertures, m, strictly increasing.
    std::vector<Real> apertures;
    /// Percent passing at each aperture.
    std::vector<Real> passing;
};

/// Throws InputError naming the table and what is wrong: fewer than two sieves, apertures
/// not positive or not increasing, limits outside 0–100 or min > max, a largest sieve that
/// does not allow 100%, a band not on two of the sieves, or limits that no non-decreasing
/// curve can meet (including the bands).
void validateGradingTable(const GradingTable& table);

/// The curve the draws aim at: at each sieve the middle of the limits that a non-decreasing
/// curve can reach there (lo_k = max of the minima up to k, hi_k = min of the maxima from k
/// on), moved towards the outer limits if a band needs it, 100% at the largest sieve, and
/// 0% one sieve ratio below the smallest sieve if that one has mass passing. Throws
/// InputError as validateGradingTable does.
GradingCurve targetCurve(const GradingTable& table);

/// Scale factors of `count` copies of one particle shape whose sieve size at scale 1 is
/// `unitSieveSize` (m), so that their cumulative mass-passing curve follows targetCurve
/// (mass ∝ scale³): the count of each size class (between consecutive curve points) from
/// its mass share, by largest remainders; sizes within a class by stratified inverse-
/// transform sampling of the number distribution (mass uniform in log size, so number
/// density ∝ size⁻³ in log size). Shuffled. Deterministic for a seed. Throws InputError if
/// the table is invalid, count is 0, or the drawn sample misses the envelope (too few
/// particles to resolve it).
std::vector<Real> drawGradingScales(const GradingTable& table, Real unitSieveSize,
                                    std::size_t count, std::uint64_t seed);

/// As drawGradingScales, with the count that the target curve gives for a total mass
/// `totalMass` (kg) of particles of volume `unitVolume` (m³) at scale 1 and `density`
/// (kg/m³). The drawn mass is within a few particle masses of the request.
std::vector<Real> drawGradingScalesForMass(const GradingTable& table, Real unitSieveSize,
                                           Real unitVolume, Real density, Real totalMass,
                                           std::uint64_t seed);

/// The outcome at one sieve.
struct SieveCheck {
    /// Aperture, m.
    Real aperture;
    /// Mass passing, %.
    Real passing;
    /// The limits, %.
    Real minPassing, maxPassing;
    /// minPassing ≤ passing ≤ maxPassing.
    bool ok;
};

/// The outcome of one band requirement.
struct BandCheck {
    /// The requirement.
    BandRequirement band;
    /// Mass between the two sieves, %.
    Real percent;
    /// percent ≥ band.minPercent.
    bool ok;
};

/// The achieved grading of a sample against its envelope.
struct GradingCheck {
    /// One entry per sieve of the table, in its order.
    std::vector<SieveCheck> sieves;
    /// One entry per band of the table.
    std::vector<BandCheck> bands;
    /// True if every sieve and band is ok.
    bool ok() const;
};

/// Sieves copies of one shape (sieve size unitSieveSize·s for scale s, mass ∝ s³): a
/// particle passes an aperture A when its sieve size is ≤ A. Throws InputError if the
/// table is invalid or there are no scales, or a scale is not positive.
GradingCheck checkGrading(const GradingTable& table, Real unitSieveSize,
                          std::span<const Real> scales);

/// The check as CSV text: header `aperture_mm,passing_percent,min_percent,max_percent`, one
/// row per sieve, numbers in shortest round-trip form (tools/plot_grading.py reads it).
std::string gradingCsv(const GradingCheck& check);

/// Writes gradingCsv(check) to `path` atomically. Throws InputError naming the file.
void writeGradingCsv(const std::filesystem::path& path, const GradingCheck& check);

} // namespace abrade
