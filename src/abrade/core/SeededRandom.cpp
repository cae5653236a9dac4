#include "abrade/core/SeededRandom.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace abrade {

Real SeededRandom::uniform() {
    // 2^-53: the spacing of doubles in [0.5, 1).
    constexpr Real kScale = 1.0 / 9007199254740992.0;
    return static_cast<Real>(m_engine() >> 11) * kScale;
}

std::uint64_t SeededRandom::index(std::uint64_t count) {
    // Accept only draws below the largest multiple of count that fits, so every residue is
    // equally likely.
    const std::uint64_t limit = std::uint64_t(0) - (std::uint64_t(0) - count) % count;
    for (;;) {
        const std::uint64_t draw = m_engine();
        if (limit == 0 || draw < limit) return draw % count;
    }
}

Real SeededRandom::normal() {
    // 1 - u lies in (0, 1], so the logarithm is finite.
    const Real u1 = 1.0 - uniform();
    const Real u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Vec3 SeededRandom::unitVector() {
    const Real z = uniform(-1.0, 1.0);
    const Real phi = 2.0 * std::numbers::pi * uniform();
    const Real r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
}

Quat SeededRandom::rotation() {
    const Real w = normal(), x = normal(), y = normal(), z = normal();
    return Quat(w, x, y, z).normalized();
}

} // namespace abrade
