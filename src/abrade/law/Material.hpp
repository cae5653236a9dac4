#pragma once
/// A contact material and the precomputed Hertz–Mindlin parameters of a pair of them.

#include "abrade/core/Types.hpp"

#include <string>

namespace abrade {

/// Elastic and frictional properties of a particle or wall material (SI units).
/// A rigid material (walls only) has infinite stiffness: only its friction matters.
struct Material {
    std::string name;
    Real shearModulus = 0; ///< G, Pa (ignored when rigid)
    Real poisson = 0;      ///< ν, dimensionless (ignored when rigid)
    Real friction = 0;     ///< μ, Coulomb coefficient
    Real density = 0;      ///< ρ, kg/m³ (particles only)
    bool rigid = false;    ///< an infinitely stiff wall material
};

/// Hertz–Mindlin constants of a material pair (physics.md §1):
/// 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 and 1/G* = (2−ν1)/G1 + (2−ν2)/G2, so that
/// F_n = (4/3) E* √(R* δ) δ and k_s = 8 G* √(R* δ). For two spheres of one material
/// this gives E* = G/(1−ν) and k_s = 4G√(R*δ)/(2−ν), PFC's `hertz` model.
struct PairParams {
    Real eStar = 0;    ///< effective Young's modulus E*, Pa
    Real gStar = 0;    ///< effective shear modulus G*, Pa
    Real friction = 0; ///< μ of the pair: the smaller of the two (YADE's convention)
};

/// The pair constants of materials a and b. Two rigid materials cannot touch
/// (throws std::invalid_argument): a rigid wall only meets deformable particles.
PairParams mixMaterials(const Material& a, const Material& b);

} // namespace abrade
