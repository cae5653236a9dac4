#include "abrade/law/Material.hpp"

#include <algorithm>
#include <stdexcept>

namespace abrade {

namespace {

// Normal compliance (1−ν²)/E of one body, E = 2G(1+ν); zero for a rigid body.
Real normalCompliance(const Material& m) {
    if (m.rigid) return 0;
    const Real young = 2 * m.shearModulus * (1 + m.poisson);
    return (1 - m.poisson * m.poisson) / young;
}

// Tangential compliance (2−ν)/G of one body (Mindlin 1949); zero for a rigid body.
Real shearCompliance(const Material& m) {
    if (m.rigid) return 0;
    return (2 - m.poisson) / m.shearModulus;
}

} // namespace

PairParams mixMaterials(const Material& a, const Material& b) {
    const Real cn = normalCompliance(a) + normalCompliance(b);
    const Real cs = shearCompliance(a) + shearCompliance(b);
    if (cn <= 0 || cs <= 0)
        throw std::invalid_argument("two rigid materials cannot be in contact: " + a.name + ", " +
                                    b.name);
    return PairParams{1 / cn, 1 / cs, std::min(a.friction, b.friction)};
}

} // namespace abrade
