#include "IoTestSupport.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace abrade::test {

std::filesystem::path freshTestDirectory(std::string_view name) {
    const std::filesystem::path directory =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "io" / std::string(name);
    std::filesystem::remove_all(directory);
    std::filesystem::create_directories(directory);
    return directory;
}

std::string readFileBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("test cannot read " + path.string());
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

void writeTextFile(const std::filesystem::path& path, std::string_view content) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) throw std::runtime_error("test cannot write " + path.string());
    std::fwrite(content.data(), 1, content.size(), file);
    std::fclose(file);
}

std::vector<std::string> directoryEntries(const std::filesystem::path& directory) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

std::vector<std::byte> decodeBase64(std::string_view text) {
    const std::string_view alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    if (text.size() % 4 != 0) throw std::runtime_error("base64 length not a multiple of 4");
    std::vector<std::byte> out;
    for (std::size_t i = 0; i < text.size(); i += 4) {
        unsigned bits = 0;
        int padding = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const char c = text[i + k];
            unsigned sextet = 0;
            if (c == '=') {
                if (i + 4 != text.size() || k < 2) throw std::runtime_error("misplaced '='");
                ++padding;
            } else {
                if (padding > 0) throw std::runtime_error("data after '='");
                const std::size_t position = alphabet.find(c);
                if (position == std::string_view::npos) throw std::runtime_error("bad char");
                sextet = static_cast<unsigned>(position);
            }
            bits = bits * 64 + sextet;
        }
        const std::byte group[3] = {std::byte(bits >> 16 & 0xff), std::byte(bits >> 8 & 0xff),
                                    std::byte(bits & 0xff)};
        out.insert(out.end(), group, group + 3 - padding);
    }
    return out;
}

std::string attributeOf(std::string_view tag, std::string_view name) {
    std::string key = " ";
    key.append(name).append("=\"");
    const std::size_t start = tag.find(key);
    if (start == std::string_view::npos) return "";
    const std::size_t valueStart = start + key.size();
    return std::string(tag.substr(valueStart, tag.find('"', valueStart) - valueStart));
}

bool tagsBalanced(std::string_view xml) {
    std::vector<std::string> open;
    std::size_t position = 0;
    while ((position = xml.find('<', position)) != std::string_view::npos) {
        const std::size_t end = xml.find('>', position);
        if (end == std::string_view::npos) return false;
        const std::string_view tag = xml.substr(position + 1, end - position - 1);
        position = end + 1;
        if (tag.starts_with('?')) continue;
        if (tag.starts_with('/')) {
            if (open.empty() || open.back() != tag.substr(1)) return false;
            open.pop_back();
        } else if (!tag.ends_with('/')) {
            open.emplace_back(tag.substr(0, tag.find(' ')));
        }
    }
    return open.empty();
}

std::vector<DecodedArray> decodeDataArrays(std::string_view xml) {
    std::vector<DecodedArray> arrays;
    std::size_t position = 0;
    while ((position = xml.find("<DataArray", position)) != std::string_view::npos) {
        const std::size_t tagEnd = xml.find('>', position);
        const std::string_view tag = xml.substr(position, tagEnd - position + 1);
        const std::size_t close = xml.find("</DataArray>", tagEnd);
        std::string text(xml.substr(tagEnd + 1, close - tagEnd - 1));
        std::erase_if(text, [](char c) { return c == ' ' || c == '\n'; });

        DecodedArray array;
        // "<Points>" and "<PointData " do not match each other: the section is the one
        // opened last before this array and not closed since.
        for (const std::string section : {"PointData", "CellData", "Points", "Cells"}) {
            const bool plain = section == "Points" || section == "Cells";
            const std::size_t open = xml.rfind("<" + section + (plain ? ">" : " "), position);
            const std::size_t shut = xml.rfind("</" + section + ">", position);
            if (open != std::string_view::npos && (shut == std::string_view::npos || shut < open))
                array.section = section;
        }
        array.type = attributeOf(tag, "type");
        array.name = attributeOf(tag, "Name");
        const std::string components = attributeOf(tag, "NumberOfComponents");
        array.components = components.empty() ? 1 : std::stoi(components);
        if (attributeOf(tag, "format") != "binary") throw std::runtime_error("not binary");
        const std::vector<std::byte> bytes = decodeBase64(text);
        if (bytes.size() < sizeof(std::uint64_t)) throw std::runtime_error("no header");
        std::memcpy(&array.header, bytes.data(), sizeof(std::uint64_t));
        array.data.assign(bytes.begin() + sizeof(std::uint64_t), bytes.end());
        arrays.push_back(std::move(array));
        position = close;
    }
    return arrays;
}

} // namespace abrade::test
