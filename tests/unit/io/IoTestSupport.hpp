#pragma once
/// Helpers shared by the io tests: scratch directories, file contents, and an independent
/// base64 decoder and VTK XML reader to check what the writers produced.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace abrade::test {

/// An empty directory under the build tree for one test.
std::filesystem::path freshTestDirectory(std::string_view name);

/// The bytes of a file.
std::string readFileBytes(const std::filesystem::path& path);

/// Writes `content` to `path` with plain stdio (independent of the code under test).
void writeTextFile(const std::filesystem::path& path, std::string_view content);

/// The names of the entries of a directory, sorted.
std::vector<std::string> directoryEntries(const std::filesystem::path& directory);

/// Base64 decoder written independently of abrade::encodeBase64 (RFC 4648 §4); throws
/// std::runtime_error for a character outside the alphabet or a bad length.
std::vector<std::byte> decodeBase64(std::string_view text);

/// Value of attribute `name` in the start tag `tag` ("<DataArray ... >"), or "" if absent.
std::string attributeOf(std::string_view tag, std::string_view name);

/// True if every start tag has its matching end tag, in order (a minimal XML check).
bool tagsBalanced(std::string_view xml);

/// A DataArray of a .vtu file, decoded.
struct DecodedArray {
    std::string section;         ///< enclosing PointData, CellData, Points or Cells
    std::string type;            ///< VTK type name (Float64, Int32, ...)
    std::string name;            ///< Name attribute
    int components = 1;          ///< NumberOfComponents
    std::uint64_t header;        ///< the UInt64 byte count that precedes the data
    std::vector<std::byte> data; ///< the bytes after the header
};

/// Every binary inline DataArray of `xml`, in file order.
std::vector<DecodedArray> decodeDataArrays(std::string_view xml);

/// `bytes` reinterpreted as an array of T.
template <class T> std::vector<T> valuesOf(const std::vector<std::byte>& bytes) {
    std::vector<T> values(bytes.size() / sizeof(T));
    if (!values.empty()) std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
    return values;
}

} // namespace abrade::test
