#pragma once
/// Clump templates as plain text files (format in docs/clump-template-format.md).

#include "abrade/shape/ClumpTemplate.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace abrade {

/// First line of a clump template file, version 1.
inline constexpr const char* kClumpTemplateHeader = "# abrade clump template v1";

/// The text of `shape` in the clump template format: the header, `key = value` lines
/// (volume, principal_moments_per_density, bounding_radius, sphere_count), then one
/// `x y z r` line per sphere in the body frame, SI units. Numbers are written in the
/// shortest form that reads back to the same double, so loading gives `shape` exactly.
/// Throws InputError if the template has no sphere or a non-finite value.
std::string formatClumpTemplate(const ClumpTemplate& shape);

/// Writes formatClumpTemplate(shape) to `path` atomically (writeFileAtomically): the file is
/// the old one or the complete new one, never half written. Throws InputError.
void saveClumpTemplate(const std::filesystem::path& path, const ClumpTemplate& shape);

/// Reads a clump template file (plain or gzip). Every line is checked: the header; each key
/// once, with its value in range (volume > 0; moments > 0, ascending, I1 + I2 >= I3;
/// bounding_radius the spheres' max |centre| + radius within 1e-6; sphere_count >= 1 and
/// equal to the number of sphere lines); each sphere line four finite numbers with r > 0.
/// minRadius and maxRadius are taken from the spheres. Throws InputError "FILE:LINE:
/// expected ...".
ClumpTemplate loadClumpTemplate(const std::filesystem::path& path);

/// As loadClumpTemplate(), on the (uncompressed) file contents `text`; `sourceName` is the
/// file name used in error messages.
ClumpTemplate parseClumpTemplate(std::string_view text, const std::string& sourceName);

} // namespace abrade
