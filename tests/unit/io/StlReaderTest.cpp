#include "abrade/io/StlReader.hpp"
#include "support/InputErrorMessage.hpp"

#include "abrade/core/Error.hpp"

#include "../shape/SolidFixtures.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

namespace abrade {
namespace stl_reader_test {

namespace fs = std::filesystem;
using test::binaryStlBytes;
using test::icosphere;
using test::scratchDirectory;
using test::writeAsciiStl;
using test::writeBytes;

using test::inputErrorMessage;

/// Checks that `read` is `original` with vertices renumbered one-to-one (so welding merged
/// exactly the corners that `original` shares), each position mapped through `round`.
template <class Round>
void expectSameMesh(const TriangleMesh& original, const TriangleMesh& read, Round round) {
    ASSERT_EQ(read.triangles.size(), original.triangles.size());
    ASSERT_EQ(read.vertices.size(), original.vertices.size());
    std::map<std::int32_t, std::int32_t> toRead, toOriginal;
    for (std::size_t t = 0; t < original.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const std::int32_t o = original.triangles[t][k], r = read.triangles[t][k];
            EXPECT_EQ(toRead.emplace(o, r).first->second, r) << "triangle " << t;
            EXPECT_EQ(toOriginal.emplace(r, o).first->second, o) << "triangle " << t;
            const Vec3 expected = round(original.vertices[static_cast<std::size_t>(o)]);
            EXPECT_EQ(read.vertices[static_cast<std::size_t>(r)], expected) << "triangle " << t;
        }
    }
}

/// p with each coordinate rounded to float32, as a binary STL stores it. Through a volatile:
/// GCC 12.2's SLP vectoriser (-O2 and -O3) folds a pair of double -> float -> double
/// conversions into a plain copy, so the plain cast returned p unchanged in x and y.
Vec3 roundedToFloat(const Vec3& p) {
    Vec3 q;
    for (int a = 0; a < 3; ++a) {
        const volatile float rounded = static_cast<float>(p[a]);
        q[a] = static_cast<Real>(rounded);
    }
    return q;
}

TEST(StlReader, AsciiRoundTripIsExactAndWeldsSharedCorners) {
    const fs::path path = scratchDirectory("stl_ascii") / "sphere.stl";
    const TriangleMesh original = icosphere(0.02, 2, Vec3(0.1, -0.2, 0.3));
    writeAsciiStl(path, original);
    expectSameMesh(original, readStl(path), [](const Vec3& p) { return p; });
}

TEST(StlReader, BinaryRoundTripKeepsFloatCoordinates) {
    const fs::path path = scratchDirectory("stl_binary") / "sphere.stl";
    const TriangleMesh original = icosphere(0.02, 2, Vec3(0.1, -0.2, 0.3));
    writeBytes(path, binaryStlBytes(original));
    expectSameMesh(original, readStl(path), roundedToFloat);
}

TEST(StlReader, BinaryFileWhoseHeaderBeginsWithSolidIsReadAsBinary) {
    const fs::path path = scratchDirectory("stl_binary_solid") / "exported.stl";
    const TriangleMesh original = icosphere(1.0, 1);
    writeBytes(path, binaryStlBytes(original, "solid exported by a CAD program"));
    expectSameMesh(original, readStl(path), roundedToFloat);
}

TEST(StlReader, AsciiAcceptsUpperCaseKeywordsCrLfAndSeveralSolids) {
    const fs::path path = scratchDirectory("stl_ascii_variants") / "two.stl";
    const std::string facet = "FACET NORMAL 0 0 1\r\n OUTER LOOP\r\n  VERTEX 0 0 0\r\n"
                              "  VERTEX 1 0 0\r\n  VERTEX +0 1 0\r\n ENDLOOP\r\nENDFACET\r\n";
    writeBytes(path, "SOLID first part\r\n" + facet + "ENDSOLID first part\r\nsolid\n" +
                         "facet normal 0 0 -1 outer loop vertex 0 0 0 vertex 0 1 0 vertex 1 0 0 "
                         "endloop endfacet\nendsolid\n");
    const TriangleMesh mesh = readStl(path);
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_EQ(mesh.vertices.size(), 3u); // the second facet reuses the first one's corners
    EXPECT_EQ(mesh.triangles[1][0], mesh.triangles[0][0]);
    EXPECT_EQ(mesh.triangles[1][1], mesh.triangles[0][2]);
    EXPECT_EQ(mesh.triangles[1][2], mesh.triangles[0][1]);
}

TEST(StlReader, WeldsCornersWithinTheRelativeToleranceOnly) {
    const fs::path dir = scratchDirectory("stl_weld");
    TriangleMesh mesh = icosphere(1.0, 1);
    // Two facets that repeat corner 0 at a distance below / above the tolerance (diameter 2).
    const Real below = 0.5 * kStlWeldRelativeTolerance * 2.0;
    const Real above = 20 * kStlWeldRelativeTolerance * 2.0;
    for (const auto& [offset, expectedVertices] :
         {std::pair{below, mesh.vertices.size()}, std::pair{above, mesh.vertices.size() + 1}}) {
        TriangleMesh copy = mesh;
        copy.vertices.push_back(copy.vertices[0] + Vec3(offset, 0, 0));
        const auto moved = static_cast<std::int32_t>(copy.vertices.size() - 1);
        for (auto& t : copy.triangles) {
            if (t[0] == 0) {
                t[0] = moved; // this triangle now writes the shifted corner
                break;
            }
        }
        writeAsciiStl(dir / "weld.stl", copy);
        EXPECT_EQ(readStl(dir / "weld.stl").vertices.size(), expectedVertices)
            << "offset " << offset;
    }
}

TEST(StlReader, EmptyFileIsAnInputErrorNamingTheFile) {
    const fs::path path = scratchDirectory("stl_empty") / "empty.stl";
    writeBytes(path, "");
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ": empty file"), std::string::npos) << message;
}

TEST(StlReader, TruncatedBinaryIsAnInputErrorNamingTheTriangle) {
    const fs::path path = scratchDirectory("stl_truncated") / "cut.stl";
    const std::string bytes = binaryStlBytes(icosphere(1.0, 1)); // 80 triangles
    writeBytes(path, bytes.substr(0, 84 + 50 * 41 + 17));
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ": truncated binary STL"), std::string::npos) << message;
    EXPECT_NE(message.find("80 triangles"), std::string::npos) << message;
    EXPECT_NE(message.find("inside triangle 41"), std::string::npos) << message;
}

TEST(StlReader, ShortBinaryIsAnInputError) {
    const fs::path path = scratchDirectory("stl_short") / "short.stl";
    writeBytes(path, std::string(40, '\x01'));
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ": truncated binary STL: 40 bytes"), std::string::npos)
        << message;
}

TEST(StlReader, WrongTriangleCountInTheHeaderIsAnInputError) {
    const fs::path path = scratchDirectory("stl_count") / "count.stl";
    std::string bytes = binaryStlBytes(icosphere(1.0, 1)); // 80 triangles
    bytes[80] = static_cast<char>(79);                     // header claims 79
    writeBytes(path, bytes);
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ": wrong triangle count in the binary STL header: "
                                           "it says 79 triangles"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("holds 80"), std::string::npos) << message;
}

TEST(StlReader, HeaderCountOfTwoToThe31IsRefusedBeforeAllocating) {
    // 2^31 and 2^32 - 1 triangles claimed by a 134-byte file: refused from the size alone
    // (the corners of 2^31 triangles would take 150 GB).
    for (const std::uint32_t count : {std::uint32_t{1} << 31, ~std::uint32_t{0}}) {
        std::string bytes = binaryStlBytes(icosphere(1.0, 0)).substr(0, 84 + 50);
        for (int b = 0; b < 4; ++b)
            bytes[80 + b] = static_cast<char>(count >> (8 * b) & 0xff);
        const std::string message = inputErrorMessage([&] { parseStl(bytes, "huge.stl"); });
        EXPECT_NE(message.find(fmt::format("huge.stl: wrong triangle count in the binary STL "
                                           "header: it says {} triangles",
                                           count)),
                  std::string::npos)
            << message;
    }
}

TEST(StlReader, ContentGivesTheSameMeshAsTheFileAndItsNameInMessages) {
    const TriangleMesh original = icosphere(0.02, 1);
    const std::string bytes = binaryStlBytes(original);
    const fs::path path = scratchDirectory("stl_content") / "sphere.stl";
    writeBytes(path, bytes);
    const TriangleMesh fromFile = readStl(path);
    const TriangleMesh fromContent = parseStl(bytes, "inline.stl");
    EXPECT_EQ(fromContent.triangles, fromFile.triangles);
    EXPECT_EQ(fromContent.vertices, fromFile.vertices);
    const std::string message = inputErrorMessage([] { parseStl("solid s\nfacet x\n", "in.stl"); });
    EXPECT_EQ(message.rfind("in.stl:2: expected 'normal'", 0), 0u) << message;
}

TEST(StlReader, NanCoordinateInAsciiIsAnInputErrorNamingTheLine) {
    const fs::path path = scratchDirectory("stl_nan_ascii") / "nan.stl";
    writeBytes(path, "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\n"
                     "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n");
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ":5: vertex (1, nan, 0) of facet 0"), std::string::npos)
        << message;
    EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

TEST(StlReader, InfiniteCoordinateInBinaryIsAnInputErrorNamingTheTriangle) {
    const fs::path path = scratchDirectory("stl_inf_binary") / "inf.stl";
    TriangleMesh mesh = icosphere(1.0, 1);
    mesh.vertices[static_cast<std::size_t>(mesh.triangles[7][2])].y() =
        std::numeric_limits<Real>::infinity();
    writeBytes(path, binaryStlBytes(mesh));
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ": triangle "), std::string::npos) << message;
    EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

TEST(StlReader, BadAsciiSyntaxIsAnInputErrorNamingTheLine) {
    const fs::path dir = scratchDirectory("stl_syntax");
    const std::string good = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                             "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
    struct Case {
        std::string text, expected;
    };
    const Case cases[] = {
        {"solid s\nfacet normal 0 0 1\nouter\nvertex 0 0 0\n", ":4: expected 'loop' after "
                                                               "'outer', found 'vertex'"},
        {"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n",
         ":4: expected a number (vertex z), found 'zero'"},
        {"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
         "vertex 1 1 0\nendloop\nendfacet\nendsolid\n",
         ":7: expected 'endloop' after three vertices"},
        {good.substr(0, good.size() - 11), ":8: the file ends inside the solid begun on line 1"},
        {"solid s\nface normal 0 0 1\n", ":2: expected 'facet' or 'endsolid', found 'face'"},
        {"solid s\nendsolid s\n", ": ASCII STL with no facets"},
    };
    for (const Case& c : cases) {
        const fs::path path = dir / "bad.stl";
        writeBytes(path, c.text);
        const std::string message = inputErrorMessage([&] { readStl(path); });
        EXPECT_NE(message.find(path.string() + c.expected), std::string::npos) << message;
    }
}

TEST(StlReader, MissingFileIsAnInputError) {
    const fs::path path = scratchDirectory("stl_missing") / "absent.stl";
    const std::string message = inputErrorMessage([&] { readStl(path); });
    EXPECT_NE(message.find(path.string() + ": cannot open"), std::string::npos) << message;
}

} // namespace stl_reader_test
} // namespace abrade
