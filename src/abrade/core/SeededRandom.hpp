#pragma once
/// A seeded random source whose draws are the same on every platform and standard library.

#include "abrade/core/Types.hpp"

#include <cstdint>
#include <random>

namespace abrade {

/// Random draws from a std::mt19937_64 (whose output sequence the C++ standard fixes) through
/// transforms written here, not the std:: distributions, whose algorithms differ between
/// standard libraries. The same seed gives the same draws everywhere; the transcendental
/// functions (log, cos, sin) are the only platform dependence, at the last-bit level.
/// A value type; each user owns its own generator.
class SeededRandom {
public:
    /// A generator started from `seed`.
    explicit SeededRandom(std::uint64_t seed) : m_engine(seed) {}

    /// Uniform on [0, 1): the top 53 bits of one engine output, so every double of the form
    /// k / 2^53 is equally likely.
    Real uniform();
    /// Uniform on [low, high).
    Real uniform(Real low, Real high) { return low + (high - low) * uniform(); }
    /// Uniform integer in [0, count), count > 0, without modulo bias (rejection sampling).
    std::uint64_t index(std::uint64_t count);
    /// Standard normal deviate (mean 0, variance 1), by the Box–Muller transform; one engine
    /// pair per call, the second deviate is discarded so that every call costs the same.
    Real normal();
    /// A direction uniformly distributed on the unit sphere (Archimedes: z uniform on [-1, 1],
    /// azimuth uniform).
    Vec3 unitVector();
    /// A rotation uniformly distributed over SO(3) (Haar measure): a unit quaternion from
    /// four standard normal deviates, normalised (Shoemake, Graphics Gems III, 1992).
    Quat rotation();

private:
    std::mt19937_64 m_engine;
};

} // namespace abrade
