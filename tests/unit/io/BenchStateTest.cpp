#include "abrade/io/BenchState.hpp"

#include "abrade/core/Error.hpp"
#include "support/InputErrorMessage.hpp"

#include "IoTestSupport.hpp"

#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <zlib.h>

namespace abrade {
namespace bench_state_test {

namespace fs = std::filesystem;

fs::path sample(const std::string& name) {
    return fs::path(ABRADE_SOURCE_DIR) / "tests" / "data" / "io" / name;
}

void writeGzip(const fs::path& path, const std::string& content) {
    gzFile file = gzopen(path.c_str(), "wb");
    ASSERT_NE(file, nullptr);
    ASSERT_EQ(gzwrite(file, content.data(), static_cast<unsigned>(content.size())),
              static_cast<int>(content.size()));
    ASSERT_EQ(gzclose(file), Z_OK);
}

void expectSampleSpheres(const SphereState& state) {
    EXPECT_EQ(state.boxSide, 0.05);
    EXPECT_EQ(state.boxHeight, 0.08);
    ASSERT_EQ(state.centres.size(), 3U);
    ASSERT_EQ(state.radii.size(), 3U);
    EXPECT_EQ(state.centres[0], Vec3(0.01, 0.02, 0.03));
    EXPECT_EQ(state.centres[1], Vec3(0.025, 0.0125, 0.005));
    EXPECT_EQ(state.centres[2], Vec3(1.5e-2, 4e-2, 7.25e-2));
    EXPECT_EQ(state.radii, (std::vector<Real>{0.004, 0.0055, 5e-3}));
}

TEST(BenchState, SphereSampleParsesToExactValues) {
    expectSampleSpheres(readSphereState(sample("spheres_small.txt")));
}

TEST(BenchState, GzipSphereFileGivesTheSameState) {
    const fs::path path = test::freshTestDirectory("BenchGzip") / "spheres.txt.gz";
    writeGzip(path, test::readFileBytes(sample("spheres_small.txt")));
    expectSampleSpheres(readSphereState(path));
}

TEST(BenchState, ToleratesBlankLinesAndCrLf) {
    const fs::path path = test::freshTestDirectory("BenchBlank") / "s.txt";
    test::writeTextFile(path, "# x N=2 L=1 H=2 ; x y z r [m]\r\n\r\n1 2 3 0.5\r\n  \n+4 5 6 0.25");
    const SphereState state = readSphereState(path);
    ASSERT_EQ(state.radii.size(), 2U);
    EXPECT_EQ(state.centres[1], Vec3(4, 5, 6));
    EXPECT_EQ(state.radii[1], 0.25);
}

TEST(BenchState, ClumpSampleParsesToExactValues) {
    const ClumpState state = readClumpState(sample("clumps_small.txt"));
    EXPECT_EQ(state.boxSide, 0.04);
    EXPECT_EQ(state.boxHeight, 0.06);
    ASSERT_EQ(state.templateCentres.size(), 3U);
    EXPECT_EQ(state.templateCentres[0], Vec3(-0.005, 0, 0));
    EXPECT_EQ(state.templateCentres[1], Vec3(0.005, 0.001, 0));
    EXPECT_EQ(state.templateCentres[2], Vec3(0, -0.001, 0));
    EXPECT_EQ(state.templateRadii, (std::vector<Real>{0.004, 0.0045, 0.005}));
    ASSERT_EQ(state.positions.size(), 2U);
    EXPECT_EQ(state.positions[0], Vec3(0.01, 0.01, 0.015));
    EXPECT_EQ(state.positions[1], Vec3(0.03, 0.01, 0.015));
    // Both quaternions have norm exactly 1, so normalising leaves them exact.
    EXPECT_EQ(state.orientations[0].coeffs(), Quat(1, 0, 0, 0).coeffs());
    EXPECT_EQ(state.orientations[1].coeffs(), Quat(0.5, 0.5, -0.5, 0.5).coeffs());
    EXPECT_EQ(state.scales, (std::vector<Real>{1, 0.8}));
}

TEST(BenchState, NormalisesNearlyUnitQuaternions) {
    const fs::path path = test::freshTestDirectory("BenchQuat") / "c.txt";
    test::writeTextFile(path, "# B2 NC=1 L=1 H=1 ; 1 template lines dx dy dz r, then ...\n"
                              "0 0 0 0.1\n"
                              "0.5 0.5 0.5 0.6000000001 0.8 0 0 1\n");
    const ClumpState state = readClumpState(path);
    EXPECT_NEAR(state.orientations[0].norm(), 1.0, 1e-15);
    EXPECT_NEAR(state.orientations[0].w(), 0.6, 1e-9);
}

TEST(BenchState, MissingFileGivesInputErrorNamingIt) {
    const fs::path path = test::freshTestDirectory("BenchMissing") / "absent.txt";
    for (int kind = 0; kind < 2; ++kind) {
        try {
            if (kind == 0)
                readSphereState(path);
            else
                readClumpState(path);
            FAIL() << "no InputError";
        } catch (const InputError& error) {
            EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos);
            EXPECT_NE(std::string(error.what()).find("No such file"), std::string::npos);
        }
    }
}

TEST(BenchState, TruncatedGzipGivesInputError) {
    const fs::path directory = test::freshTestDirectory("BenchTruncated");
    std::string content = "# x N=2000 L=1 H=1 ; x y z r [m]\n";
    for (int i = 0; i < 2000; ++i)
        content += std::to_string(i) + " 0.5 0.25 0.125\n";
    writeGzip(directory / "full.txt.gz", content);
    const std::string bytes = test::readFileBytes(directory / "full.txt.gz");
    test::writeTextFile(directory / "cut.txt.gz", bytes.substr(0, bytes.size() / 2));
    EXPECT_EQ(readSphereState(directory / "full.txt.gz").radii.size(), 2000U);
    try {
        readSphereState(directory / "cut.txt.gz");
        FAIL() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find((directory / "cut.txt.gz").string() + ":"),
                  std::string::npos)
            << error.what();
    }
}

TEST(BenchState, ContentGivesTheSameStateAsTheFileAndItsNameInMessages) {
    expectSampleSpheres(
        parseSphereState(test::readFileBytes(sample("spheres_small.txt")), "inline.txt"));
    const std::string message = test::inputErrorMessage(
        [] { parseClumpState("# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 -1\n", "inline.txt"); });
    EXPECT_EQ(message.rfind("inline.txt:2: ", 0), 0u) << message;
}

// Found by fuzzing: the readers reserved room for the header's count before reading a line,
// so N=10^14 asked for 2.4 PB (std::bad_alloc, or an ASan allocation-size report).
TEST(BenchState, AHugeHeaderCountIsAnInputErrorNotAnAllocation) {
    const std::string spheres = test::inputErrorMessage(
        [] { parseSphereState("# B1 N=100000000000000 L=2 H=2 ; x\n0 0 0 1\n", "huge.txt"); });
    EXPECT_NE(spheres.find("huge.txt:2: file ends after 1 sphere lines, expected 100000000000000"),
              std::string::npos)
        << spheres;
    const std::string clumps = test::inputErrorMessage([] {
        parseClumpState("# B2 NC=100000000000000 L=1 H=1 ; 1 template lines\n0 0 0 1\n",
                        "huge.txt");
    });
    EXPECT_NE(clumps.find("expected 100000000000000 (NC=100000000000000)"), std::string::npos)
        << clumps;
}

struct MalformedCase {
    const char* name;    ///< file name, also the case label
    bool clumps;         ///< read with readClumpState instead of readSphereState
    const char* content; ///< the file
    int line;            ///< line the message must name
    const char* words;   ///< words the message must contain
};

const MalformedCase kMalformed[] = {
    {"empty", false, "", 1, "header"},
    {"no_hash", false, "N=1 L=1 H=1\n0 0 0 1\n", 1, "header"},
    {"no_n", false, "# L=1 H=1\n0 0 0 1\n", 1, "N="},
    {"no_l", false, "# N=1 H=1\n0 0 0 1\n", 1, "L="},
    {"no_h", false, "# N=1 L=1\n0 0 0 1\n", 1, "H="},
    {"bad_n", false, "# N=x1 L=1 H=1\n0 0 0 1\n", 1, "N"},
    {"negative_l", false, "# N=1 L=-1 H=1\n0 0 0 1\n", 1, "L"},
    {"twice_n", false, "# N=1 N=2 L=1 H=1\n0 0 0 1\n", 1, "twice"},
    {"three_fields", false, "# N=2 L=1 H=1\n0 0 0 1\n0 0 1\n", 3, "4 numbers"},
    {"five_fields", false, "# N=2 L=1 H=1\n0 0 0 1\n0 0 1 1 1\n", 3, "4 numbers"},
    {"text", false, "# N=2 L=1 H=1\n0 abc 0 1\n0 0 1 1\n", 2, "finite number"},
    {"trailing_text", false, "# N=1 L=1 H=1\n0 0 0 1x\n", 2, "finite number"},
    {"nan", false, "# N=1 L=1 H=1\n0 nan 0 1\n", 2, "finite number"},
    {"inf", false, "# N=1 L=1 H=1\n0 0 inf 1\n", 2, "finite number"},
    {"zero_radius", false, "# N=1 L=1 H=1\n0 0 0 0\n", 2, "radius"},
    {"negative_radius", false, "# N=1 L=1 H=1\n0 0 0 -0.1\n", 2, "radius"},
    {"too_few", false, "# N=3 L=1 H=1\n0 0 0 1\n1 1 1 1\n", 3, "N=3"},
    {"too_many", false, "# N=1 L=1 H=1\n0 0 0 1\n1 1 1 1\n", 3, "N=1"},
    {"no_template_count", true, "# B2 NC=1 L=1 H=1 ; then\n0 0 0 1\n0 0 0 1 0 0 0 1\n", 1,
     "template"},
    {"no_nc", true, "# B2 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 0 0 0 1\n", 1, "NC="},
    {"short_template", true, "# B2 NC=1 L=1 H=1 ; 2 template lines\n0 0 0 1\n0 0 0 1 0 0 0 1\n", 3,
     "4 numbers"},
    {"template_radius", true, "# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 -1\n", 2, "radius"},
    {"ends_in_template", true, "# B2 NC=1 L=1 H=1 ; 3 template lines\n0 0 0 1\n1 0 0 1\n", 3,
     "template"},
    {"clump_fields", true, "# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 0 0 1\n", 3,
     "8 numbers"},
    {"clump_text", true, "# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 0 0 0 s\n", 3,
     "finite number"},
    {"not_unit", true, "# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 1 0 0 1\n", 3,
     "unit quaternion"},
    {"zero_scale", true, "# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 0 0 0 0\n", 3,
     "scale"},
    {"few_clumps", true, "# B2 NC=2 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 0 0 0 1\n", 3,
     "NC=2"},
    {"many_clumps", true,
     "# B2 NC=1 L=1 H=1 ; 1 template lines\n0 0 0 1\n0 0 0 1 0 0 0 1\n0 0 0 1 0 0 0 1\n", 4,
     "NC=1"},
};

TEST(BenchState, MalformedFilesGiveInputErrorWithFileAndLine) {
    const fs::path directory = test::freshTestDirectory("BenchMalformed");
    for (const MalformedCase& c : kMalformed) {
        SCOPED_TRACE(c.name);
        const fs::path path = directory / (std::string(c.name) + ".txt");
        test::writeTextFile(path, c.content);
        try {
            if (c.clumps)
                readClumpState(path);
            else
                readSphereState(path);
            ADD_FAILURE() << "no InputError";
        } catch (const InputError& error) {
            const std::string message = error.what();
            const std::string where = path.string() + ":" + std::to_string(c.line) + ": ";
            EXPECT_TRUE(message.starts_with(where)) << message;
            EXPECT_NE(message.find(c.words), std::string::npos) << message;
        }
    }
}

} // namespace bench_state_test
} // namespace abrade
