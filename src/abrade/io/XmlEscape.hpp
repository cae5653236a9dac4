#pragma once
/// Escaping of text placed in XML attribute values (VTK and ParaView files).

#include <string>
#include <string_view>

namespace abrade {

/// `text` with &, <, >, " and ' replaced by their predefined XML entities, so that it can
/// stand between double quotes in an attribute.
std::string escapeXmlAttribute(std::string_view text);

} // namespace abrade
