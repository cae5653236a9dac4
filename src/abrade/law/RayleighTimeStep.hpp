#pragma once
/// The Rayleigh-wave critical time step of an elastic sphere.

#include "abrade/core/Types.hpp"

#include <cmath>
#include <numbers>

namespace abrade {

/// Critical time step (s) of a sphere of radius `radius` (m) made of a material with shear
/// modulus `shearModulus` (Pa), Poisson ratio `poisson` and density `density` (kg/m^3):
///
///     dt_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766)
///
/// the time a Rayleigh surface wave takes to cross half the sphere's circumference. The
/// denominator is a linear fit of the Rayleigh wave speed over the shear wave speed sqrt(G/rho),
/// i.e. of the root of the Rayleigh equation, accurate to about 0.3 % for nu in [0, 0.5].
/// Source: Li, Xu & Thornton (2005), "A comparison of discrete element simulations and
/// experiments for 'sandpiles' composed of spherical particles", Powder Technology 160,
/// 219-228 (after Thornton's analysis of Rayleigh waves in granular assemblies). The unit test
/// checks the fit against the root of the Rayleigh equation. For the smallest sphere it bounds
/// any fixed time step the loader accepts; a safety factor (0.1-0.3, physics.md §4) is applied
/// on top by whoever chooses the step.
inline Real rayleighTimeStep(Real radius, Real shearModulus, Real poisson, Real density) {
    return std::numbers::pi * radius * std::sqrt(density / shearModulus) /
           (0.1631 * poisson + 0.8766);
}

} // namespace abrade
