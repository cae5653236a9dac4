#pragma once
/// The [[material]] section shared by every kind of experiment file, and material lookup by
/// name. Internal to config/.

#include "abrade/config/Experiment.hpp"
#include "abrade/config/TomlReader.hpp"

#include <string_view>
#include <vector>

namespace abrade {

/// The MaterialId named by the string `key` of `section`; InputError naming the known
/// materials when there is none of that name.
MaterialId materialByName(const TomlReader& section, std::string_view key,
                          const std::vector<MaterialConfig>& materials);

/// [[material]], one or more: name (unique), friction, and either rigid = true or
/// shear_modulus, poisson_ratio and density.
std::vector<MaterialConfig> parseMaterials(const TomlReader& root);

} // namespace abrade
