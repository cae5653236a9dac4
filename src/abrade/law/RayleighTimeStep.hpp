#pragma once
/// The Rayleigh-wave critical time step of a sphere (Li, Xu & Thornton 2005; the usual
/// DEM estimate, and the one the benchmarks of shared/bench use: 0.2 of it).

#include "abrade/core/Types.hpp"

#include <cmath>
#include <numbers>

namespace abrade {

/// Time for a Rayleigh wave to cross a sphere: π r √(ρ/G) / (0.1631 ν + 0.8766), s.
/// For r = 4 mm, G = 28 GPa, ν = 0.25, ρ = 2650 kg/m³ it is 4.21e-6 s.
inline Real rayleighTimeStep(Real radius, Real shearModulus, Real poisson, Real density) {
    return std::numbers::pi * radius * std::sqrt(density / shearModulus) /
           (0.1631 * poisson + 0.8766);
}

} // namespace abrade
