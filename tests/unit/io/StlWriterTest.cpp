// Binary STL: the byte layout decoded independently (little-endian float32 and integers),
// normals from the corner order, atomic file writing.

#include "abrade/io/StlWriter.hpp"

#include "../contact/MeshFixtures.hpp"
#include "IoTestSupport.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>

namespace abrade {
namespace stl_writer_test {

std::uint32_t readU32(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
        v = v << 8 | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
    return v;
}

float readF32(const std::string& b, std::size_t at) {
    const std::uint32_t bits = readU32(b, at);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

TEST(StlWriter, LayoutOfABox) {
    const Vec3 lo(-0.01, -0.02, -0.03), hi(0.01, 0.02, 0.03);
    const TriangleMesh box = test::boxMesh(lo, hi);
    const std::string b = binaryStl(box, "abrade test box");
    ASSERT_EQ(b.size(), 84u + 50u * 12u);
    EXPECT_EQ(b.substr(0, 15), "abrade test box");
    EXPECT_EQ(b[15], '\0');
    EXPECT_EQ(readU32(b, 80), 12u);
    for (std::size_t t = 0; t < 12; ++t) {
        const std::size_t at = 84 + 50 * t;
        Vec3 corner[3];
        for (int c = 0; c < 3; ++c) {
            for (int k = 0; k < 3; ++k)
                corner[c][k] = readF32(b, at + 12 + 12 * static_cast<std::size_t>(c) +
                                              4 * static_cast<std::size_t>(k));
            const Vec3& expected = box.vertices[static_cast<std::size_t>(
                box.triangles[t][static_cast<std::size_t>(c)])];
            EXPECT_LT((corner[c] - expected).norm(), 1e-8);
        }
        const Vec3 n(readF32(b, at), readF32(b, at + 4), readF32(b, at + 8));
        const Vec3 expected = (corner[1] - corner[0]).cross(corner[2] - corner[0]).normalized();
        EXPECT_LT((n - expected).norm(), 1e-6);
        // Outward: the normal points away from the centre of the box.
        EXPECT_GT(n.dot(corner[0]), 0.0);
        EXPECT_EQ(b[at + 48], '\0');
        EXPECT_EQ(b[at + 49], '\0');
    }
}

TEST(StlWriter, LongHeaderIsCutAndFileIsWrittenAtomically) {
    const std::string header(100, 'h');
    const TriangleMesh box = test::boxMesh(Vec3::Zero(), Vec3::Ones());
    EXPECT_EQ(binaryStl(box, header).substr(0, 81), std::string(80, 'h') + '\x0c');
    const auto dir = test::freshTestDirectory("StlWriter");
    writeBinaryStl(dir / "box.stl", box, "box");
    EXPECT_EQ(test::readFileBytes(dir / "box.stl"), binaryStl(box, "box"));
    EXPECT_EQ(test::directoryEntries(dir).size(), 1u);
    EXPECT_THROW(writeBinaryStl(dir / "missing" / "box.stl", box, "box"), InputError);
}

} // namespace stl_writer_test
} // namespace abrade
