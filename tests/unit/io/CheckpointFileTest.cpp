#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "support/InputErrorMessage.hpp"

#include "CheckpointTestSupport.hpp"
#include "IoTestSupport.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace abrade {
namespace checkpoint_file_test {

namespace fs = std::filesystem;
using test::inputErrorMessage;

enum class Colour : std::uint8_t { Red, Green, Blue };

template <class T> bool sameBits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Values chosen to catch byte-order, width and sign mistakes: −0, NaN with a payload,
// denormals, extremes of every integer width.
const Real kNegativeZero = -0.0;
const Real kNaN = std::bit_cast<Real>(std::uint64_t(0x7ff8dead0000beefULL));
const Real kDenormal = std::numeric_limits<Real>::denorm_min();
const Vec3 kVector(1.5, kNegativeZero, -std::numeric_limits<Real>::infinity());
const Quat kRotation(0.5, -0.5, 0.5, kDenormal); // w x y z
const std::string kText("name with\0nul", 13);
const std::vector<Real> kReals = {kNaN, 1e-300, -2.5};
const std::vector<Vec3> kVectors = {Vec3(1, 2, 3), Vec3(-4, 5, kNaN)};
const std::vector<std::array<std::int32_t, 3>> kTriangles = {{0, 1, 2}, {2, 1, -7}};
const std::vector<Colour> kColours = {Colour::Blue, Colour::Red};

/// Writes two sections with one value of every kind, and an empty third one.
fs::path writeSample(const fs::path& directory) {
    CheckpointWriter writer;
    CheckpointSectionWriter& scalars = writer.section("scalars");
    scalars.write(std::int8_t(-128));
    scalars.write(std::uint16_t(0xbeef));
    scalars.write(std::int32_t(-2147483647 - 1));
    scalars.write(std::uint64_t(0xfedcba9876543210ULL));
    scalars.write(kNegativeZero);
    scalars.write(kNaN);
    scalars.write(true);
    scalars.write(Colour::Green);
    CheckpointSectionWriter& compound = writer.section("layer/compound.v2");
    compound.write(kVector);
    compound.write(kRotation);
    compound.write(std::string_view(kText));
    compound.write(std::optional<Real>(kDenormal));
    compound.write(std::optional<Real>());
    compound.write(kReals);
    compound.write(std::vector<Real>());
    compound.write(kVectors);
    compound.write(kTriangles);
    compound.write(kColours);
    writer.section("empty");
    const fs::path path = directory / "sample.ck";
    writer.write(path);
    return path;
}

TEST(CheckpointFile, EveryValueComesBackBitForBit) {
    const fs::path path = writeSample(test::freshTestDirectory("CheckpointRoundTrip"));
    const CheckpointReader reader(path);
    EXPECT_EQ(reader.sectionNames(),
              (std::vector<std::string>{"scalars", "layer/compound.v2", "empty"}));
    EXPECT_TRUE(reader.hasSection("empty"));
    EXPECT_FALSE(reader.hasSection("scalar"));

    CheckpointSectionReader scalars = reader.section("scalars");
    EXPECT_EQ(scalars.read<std::int8_t>(), -128);
    EXPECT_EQ(scalars.read<std::uint16_t>(), 0xbeef);
    EXPECT_EQ(scalars.read<std::int32_t>(), -2147483647 - 1);
    EXPECT_EQ(scalars.read<std::uint64_t>(), 0xfedcba9876543210ULL);
    EXPECT_TRUE(sameBits(scalars.read<Real>(), kNegativeZero));
    EXPECT_TRUE(sameBits(scalars.read<Real>(), kNaN));
    EXPECT_TRUE(scalars.read<bool>());
    EXPECT_EQ(scalars.read<Colour>(), Colour::Green);
    EXPECT_EQ(scalars.remaining(), 0u);
    scalars.finish();

    CheckpointSectionReader compound = reader.section("layer/compound.v2");
    EXPECT_TRUE(sameBits(compound.read<Vec3>(), kVector));
    EXPECT_TRUE(sameBits(compound.read<Quat>(), kRotation));
    EXPECT_EQ(compound.read<std::string>(), kText);
    const auto present = compound.read<std::optional<Real>>();
    ASSERT_TRUE(present.has_value());
    EXPECT_TRUE(sameBits(*present, kDenormal));
    EXPECT_FALSE(compound.read<std::optional<Real>>().has_value());
    EXPECT_TRUE(sameBits(compound.read<std::vector<Real>>(), kReals));
    EXPECT_TRUE(compound.read<std::vector<Real>>().empty());
    EXPECT_TRUE(sameBits(compound.read<std::vector<Vec3>>(), kVectors));
    EXPECT_EQ((compound.read<std::vector<std::array<std::int32_t, 3>>>()), kTriangles);
    EXPECT_EQ(compound.read<std::vector<Colour>>(), kColours);
    compound.finish();
    reader.section("empty").finish();
}

TEST(CheckpointFile, LayoutIsTheDocumentedOne) {
    const fs::path path = writeSample(test::freshTestDirectory("CheckpointLayout"));
    const std::string bytes = test::readFileBytes(path);
    // Header (docs/checkpoint-format.md): magic, version, section count, file size.
    EXPECT_EQ(bytes.substr(0, 8), "ABRADECK");
    EXPECT_EQ(test::littleEndianAt(bytes, 8, 4), 2u);
    EXPECT_EQ(test::littleEndianAt(bytes, 12, 4), 3u);
    EXPECT_EQ(test::littleEndianAt(bytes, 16, 8), bytes.size());
    // The first section: name length, name, payload length, then its values.
    EXPECT_EQ(test::littleEndianAt(bytes, 24, 8), 7u);
    EXPECT_EQ(bytes.substr(32, 7), "scalars");
    const std::size_t payload = 39 + 8;
    EXPECT_EQ(test::littleEndianAt(bytes, 39, 8), 1u + 2 + 4 + 8 + 8 + 8 + 1 + 1);
    EXPECT_EQ(test::littleEndianAt(bytes, payload, 1), 0x80u);
    EXPECT_EQ(test::littleEndianAt(bytes, payload + 1, 2), 0xbeefu);
    EXPECT_EQ(test::littleEndianAt(bytes, payload + 7, 8), 0xfedcba9876543210ULL);
    EXPECT_EQ(test::littleEndianAt(bytes, payload + 15, 8), 0x8000000000000000ULL); // −0
    // The independent parser (which checks the CRC-32 with zlib) agrees on every section.
    const test::RawCheckpoint raw = test::parseCheckpoint(bytes);
    ASSERT_EQ(raw.sections.size(), 3u);
    EXPECT_EQ(raw.sections[1].name, "layer/compound.v2");
    // Vec3 then Quat as x y z w, then the string's u64 length and bytes.
    const std::string& compound = raw.sections[1].payload;
    EXPECT_EQ(test::littleEndianAt(compound, 0, 8), std::bit_cast<std::uint64_t>(1.5));
    EXPECT_EQ(test::littleEndianAt(compound, 24, 8), std::bit_cast<std::uint64_t>(-0.5));      // x
    EXPECT_EQ(test::littleEndianAt(compound, 40, 8), std::bit_cast<std::uint64_t>(kDenormal)); // z
    EXPECT_EQ(test::littleEndianAt(compound, 48, 8), std::bit_cast<std::uint64_t>(0.5));       // w
    EXPECT_EQ(test::littleEndianAt(compound, 56, 8), kText.size());
    EXPECT_EQ(raw.sections[2].payload, "");
    // Reassembling the parsed parts gives the same file.
    EXPECT_EQ(test::assembleCheckpoint(raw), bytes);
}

TEST(CheckpointFile, WriterRefusesBadNamesAndUnwritablePaths) {
    CheckpointWriter writer;
    writer.section("a");
    EXPECT_THROW(writer.section("a"), std::invalid_argument);
    EXPECT_THROW(writer.section(""), std::invalid_argument);
    EXPECT_THROW(writer.section("with space"), std::invalid_argument);
    EXPECT_THROW(writer.section(std::string(256, 'x')), std::invalid_argument);
    writer.section(std::string(255, 'x'));
    const fs::path missing = test::freshTestDirectory("CheckpointUnwritable") / "no" / "x.ck";
    const std::string message = inputErrorMessage([&] { writer.write(missing); });
    EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
}

/// The message of the InputError that reading `bytes` as a checkpoint throws.
std::string refusal(const fs::path& path, std::string_view bytes) {
    test::writeTextFile(path, bytes);
    return inputErrorMessage([&] { CheckpointReader reader(path); });
}

bool contains(const std::string& message, std::string_view part) {
    return message.find(part) != std::string::npos;
}

TEST(CheckpointFile, RefusesMissingFileWrongMagicAndOtherVersions) {
    const fs::path directory = test::freshTestDirectory("CheckpointRefusals");
    const std::string good = test::readFileBytes(writeSample(directory));
    const fs::path path = directory / "bad.ck";

    std::string message =
        inputErrorMessage([&] { CheckpointReader reader(directory / "absent.ck"); });
    EXPECT_TRUE(contains(message, (directory / "absent.ck").string())) << message;
    EXPECT_TRUE(contains(message, "cannot open")) << message;

    message = refusal(path, "solid cube\nfacet normal 0 0 1\n");
    EXPECT_TRUE(contains(message, path.string())) << message;
    EXPECT_TRUE(contains(message, "not an abrade checkpoint")) << message;
    std::string damaged = good;
    damaged[7] = 'X';
    EXPECT_TRUE(contains(refusal(path, damaged), "not an abrade checkpoint"));
    EXPECT_TRUE(contains(refusal(path, "ABRX"), "not an abrade checkpoint"));

    damaged = good;
    test::putLittleEndian(damaged, 8, 1, 4);
    message = refusal(path, damaged);
    EXPECT_TRUE(contains(message, "unsupported checkpoint version 1")) << message;
    EXPECT_TRUE(contains(message, "supported: 2")) << message;
}

TEST(CheckpointFile, RefusesATruncatedFileSayingWhere) {
    const fs::path directory = test::freshTestDirectory("CheckpointTruncated");
    const std::string good = test::readFileBytes(writeSample(directory));
    const fs::path path = directory / "cut.ck";
    // Offsets of the second section: its name length, name, payload length, payload.
    const std::size_t second = 24 + 8 + 7 + 8 + 33;
    const std::size_t secondPayload = second + 8 + 17 + 8;
    struct Cut {
        std::size_t at;
        std::string where;
    };
    const std::vector<Cut> cuts = {
        {0, "inside the 24-byte header"},
        {5, "inside the 24-byte header"},
        {23, "inside the 24-byte header"},
        {24, "the name length of section 1 of 3"},
        {35, "the name of section 1 of 3"},
        {50, "section 'scalars'"},
        {second + 3, "the name length of section 2 of 3"},
        {second + 20, "the name of section 2 of 3"},
        {second + 28, "the payload length of section 'layer/compound.v2'"},
        {secondPayload, "section 'layer/compound.v2'"},
        {secondPayload + 100, "section 'layer/compound.v2'"},
        {good.size() - 8, "section 'empty'"},
        {good.size() - 4, "the checksum"},
        {good.size() - 1, "the checksum"},
    };
    for (const Cut& cut : cuts) {
        const std::string message = refusal(path, std::string_view(good).substr(0, cut.at));
        EXPECT_TRUE(contains(message, path.string())) << message;
        EXPECT_TRUE(contains(message, "truncated")) << cut.at << ": " << message;
        EXPECT_TRUE(contains(message, cut.where)) << cut.at << ": " << message;
        if (cut.at >= 24) {
            EXPECT_TRUE(contains(message, "ends at offset " + std::to_string(cut.at))) << message;
        }
    }
}

TEST(CheckpointFile, RefusesAFlippedByteAndTrailingBytesAsCorrupted) {
    const fs::path directory = test::freshTestDirectory("CheckpointCorrupted");
    const std::string good = test::readFileBytes(writeSample(directory));
    const fs::path path = directory / "flipped.ck";
    // A byte of the section count, of a name, of two payloads and of the checksum.
    for (std::size_t at :
         {std::size_t(12), std::size_t(33), std::size_t(47), std::size_t(60), good.size() - 2}) {
        std::string damaged = good;
        damaged[at] = char(damaged[at] ^ 0x10);
        const std::string message = refusal(path, damaged);
        EXPECT_TRUE(contains(message, "corrupted")) << at << ": " << message;
        EXPECT_TRUE(contains(message, "checksum mismatch")) << at << ": " << message;
    }
    const std::string message = refusal(path, good + "x");
    EXPECT_TRUE(contains(message, "corrupted: 1 bytes past the declared end")) << message;
}

TEST(CheckpointFile, RefusesAMissingSectionAndSectionsOfTheWrongSize) {
    const fs::path path = writeSample(test::freshTestDirectory("CheckpointSections"));
    const CheckpointReader reader(path);
    std::string message = inputErrorMessage([&] { reader.section("servo"); });
    EXPECT_TRUE(contains(message, path.string())) << message;
    EXPECT_TRUE(contains(message, "missing section 'servo'")) << message;

    // Too long: content left over.
    message = inputErrorMessage([&] {
        CheckpointSectionReader s = reader.section("scalars");
        s.read<std::int8_t>();
        s.finish();
    });
    EXPECT_TRUE(contains(message, "section 'scalars' has the wrong size")) << message;
    EXPECT_TRUE(contains(message, "left over")) << message;
    // Too short: reading past its end.
    message = inputErrorMessage([&] { reader.section("empty").read<Real>(); });
    EXPECT_TRUE(contains(message, "section 'empty' has the wrong size")) << message;
    // A count the section cannot hold is refused before anything is allocated.
    message = inputErrorMessage([&] {
        CheckpointSectionReader s = reader.section("scalars");
        s.read<std::vector<Vec3>>(); // the first 8 bytes read as a count: 2^63-ish elements
    });
    EXPECT_TRUE(contains(message, "section 'scalars' has the wrong size")) << message;
    EXPECT_TRUE(contains(message, "× 24 bytes")) << message;
    // A byte that is not a bool.
    message = inputErrorMessage([&] { reader.section("scalars").read<bool>(); });
    EXPECT_TRUE(contains(message, "section 'scalars' is corrupted")) << message;
}

} // namespace checkpoint_file_test
} // namespace abrade
