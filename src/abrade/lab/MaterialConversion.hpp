#pragma once
/// From the material sections of an experiment file to the engine's materials.

#include "abrade/config/Experiment.hpp"
#include "abrade/law/Material.hpp"

namespace abrade {

/// The Material of a material section (rigid materials have only friction).
inline Material toMaterial(const MaterialConfig& c) {
    if (!c.elastic) return Material{c.name, 0, 0, c.friction, 0, true};
    return Material{c.name,     c.elastic->shearModulus, c.elastic->poissonRatio,
                    c.friction, c.elastic->density,      false};
}

} // namespace abrade
