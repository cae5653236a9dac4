#include "abrade/config/MaterialSection.hpp"

#include <fmt/format.h>

namespace abrade {

namespace {

/// Admissible Poisson ratios of an isotropic elastic solid, (-1, 0.5).
const Interval kPoissonRange{-1, 0.5, false, false};

/// "'granite', 'steel'": the names a material key may take.
std::string materialNames(const std::vector<MaterialConfig>& materials) {
    std::string names;
    for (const MaterialConfig& material : materials) {
        names += fmt::format("{}'{}'", names.empty() ? "" : ", ", material.name);
    }
    return names;
}

} // namespace

/// The MaterialId named by the string `key` of `section`.
MaterialId materialByName(const TomlReader& section, std::string_view key,
                          const std::vector<MaterialConfig>& materials) {
    const std::string name = section.string(key);
    for (std::size_t i = 0; i < materials.size(); ++i) {
        if (materials[i].name == name) {
            return static_cast<MaterialId>(i);
        }
    }
    section.fail(key, fmt::format("expected the name of a [[material]] (one of: {}), found '{}'",
                                  materialNames(materials), name));
}

/// [[material]], one or more.
std::vector<MaterialConfig> parseMaterials(const TomlReader& root) {
    std::vector<MaterialConfig> materials;
    std::vector<TomlReader> entries = root.tables(
        "material", {"name", "rigid", "friction", "shear_modulus", "poisson_ratio", "density"});
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const TomlReader& entry = entries[i];
        MaterialConfig material;
        material.name = entry.string("name");
        for (std::size_t j = 0; j < i; ++j) {
            if (materials[j].name == material.name) {
                entry.fail("name", fmt::format("expected a name no other [[material]] has, found "
                                               "'{}', already the name of material[{}] (line {})",
                                               material.name, j, entries[j].line("name")));
            }
        }
        material.friction = entry.real("friction", Interval::nonNegative());
        if (entry.optionalBoolean("rigid").value_or(false)) {
            // A rigid material only bounds walls, whose contacts take their stiffness from the
            // sphere (physics.md §1): elastic keys would be ignored, so they are refused.
            for (const std::string_view key : {"shear_modulus", "poisson_ratio", "density"}) {
                if (entry.has(key)) {
                    entry.fail(key, "expected no elastic property on a rigid material (rigid = "
                                    "true takes only 'friction'), found one");
                }
            }
        } else {
            ElasticProperties elastic;
            elastic.shearModulus = entry.real("shear_modulus", Interval::positive());
            elastic.poissonRatio = entry.real("poisson_ratio", kPoissonRange);
            elastic.density = entry.real("density", Interval::positive());
            material.elastic = elastic;
        }
        materials.push_back(std::move(material));
    }
    return materials;
}

} // namespace abrade
