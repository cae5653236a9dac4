#pragma once
/// Base64 encoding (RFC 4648 §4, standard alphabet, '=' padding), as VTK's XML formats use
/// for binary inline data.

#include <cstddef>
#include <span>
#include <string>

namespace abrade {

/// Encodes `bytes` as base64 with padding and no line breaks.
std::string encodeBase64(std::span<const std::byte> bytes);

} // namespace abrade
