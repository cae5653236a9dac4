#include "abrade/io/ClumpTemplateFile.hpp"
#include "support/InputErrorMessage.hpp"

#include "abrade/core/Error.hpp"

#include "IoTestSupport.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace abrade {
namespace clump_template_file_test {

namespace fs = std::filesystem;

using test::inputErrorMessage;

/// A template from 40 random overlapping spheres: values with all 17 digits in use.
ClumpTemplate randomTemplate() {
    std::mt19937_64 random(42);
    std::uniform_real_distribution<Real> position(-0.01, 0.01), radius(0.003, 0.008);
    std::vector<Sphere> spheres;
    for (int i = 0; i < 40; ++i)
        spheres.push_back(
            {Vec3(position(random), position(random), position(random)), radius(random)});
    VoxelOptions coarse;
    coarse.relativeTolerance = 1e-2;
    return makeClumpTemplate(spheres, coarse).shape;
}

TEST(ClumpTemplateFile, RoundTripIsExact) {
    const fs::path dir = test::freshTestDirectory("clump_template_round_trip");
    const fs::path path = dir / "stone.clump.txt";
    const ClumpTemplate original = randomTemplate();
    saveClumpTemplate(path, original);
    EXPECT_EQ(test::directoryEntries(dir), std::vector<std::string>{"stone.clump.txt"});
    EXPECT_EQ(test::readFileBytes(path), formatClumpTemplate(original));

    const ClumpTemplate loaded = loadClumpTemplate(path);
    ASSERT_EQ(loaded.spheres.size(), original.spheres.size());
    for (std::size_t i = 0; i < original.spheres.size(); ++i) {
        EXPECT_EQ(loaded.spheres[i].centre, original.spheres[i].centre) << "sphere " << i;
        EXPECT_EQ(loaded.spheres[i].radius, original.spheres[i].radius) << "sphere " << i;
    }
    EXPECT_EQ(loaded.volume, original.volume);
    EXPECT_EQ(loaded.principalMomentsPerDensity, original.principalMomentsPerDensity);
    EXPECT_EQ(loaded.boundingRadius, original.boundingRadius);
    EXPECT_EQ(loaded.minRadius, original.minRadius);
    EXPECT_EQ(loaded.maxRadius, original.maxRadius);
}

TEST(ClumpTemplateFile, ContentGivesTheSameTemplateAndItsNameInMessages) {
    const ClumpTemplate original = randomTemplate();
    const ClumpTemplate parsed = parseClumpTemplate(formatClumpTemplate(original), "inline.txt");
    ASSERT_EQ(parsed.spheres.size(), original.spheres.size());
    EXPECT_EQ(parsed.spheres.back().centre, original.spheres.back().centre);
    EXPECT_EQ(parsed.volume, original.volume);
    EXPECT_EQ(parsed.boundingRadius, original.boundingRadius);
    const std::string message = inputErrorMessage(
        [] { parseClumpTemplate("# abrade clump template v1\nvolume = 0\n", "in.txt"); });
    EXPECT_EQ(message.rfind("in.txt:2: expected volume > 0", 0), 0u) << message;
}

TEST(ClumpTemplateFile, FileStartsWithTheVersionHeaderAndKeys) {
    const std::string text = formatClumpTemplate(randomTemplate());
    EXPECT_EQ(text.rfind("# abrade clump template v1\n", 0), 0u);
    for (const char* key : {"\nvolume = ", "\nprincipal_moments_per_density = ",
                            "\nbounding_radius = ", "\nsphere_count = 40\n"}) {
        EXPECT_NE(text.find(key), std::string::npos) << key;
    }
}

TEST(ClumpTemplateFile, MalformedFilesAreInputErrorsNamingTheLine) {
    const fs::path path = test::freshTestDirectory("clump_template_bad") / "bad.txt";
    const std::string header = "# abrade clump template v1\n";
    const std::string keys = "volume = 4.18879e-06\n"
                             "principal_moments_per_density = 1e-11 1.2e-11 1.3e-11\n"
                             "bounding_radius = 0.011\n";
    const std::string good = header + keys + "sphere_count = 2\n0 0 0 0.01\n0.001 0 0 0.01\n";
    ASSERT_NO_THROW(test::writeTextFile(path, good); loadClumpTemplate(path));
    struct Case {
        std::string text, expected;
    };
    const std::vector<Case> cases = {
        {"", ":1: expected the header '# abrade clump template v1', found an empty file"},
        {"# abrade clump template v2\n", ":1: expected the header"},
        {header + "volume = -1\n", ":2: expected volume > 0"},
        {header + "volume = nan\n", ":2: expected a finite number for the value of 'volume"},
        {header + "volume = 1 2\n", ":2: expected 1 number 'volume = V (m^3)', found 2 fields"},
        {header + "volume = 1\nvolume = 1\n", ":3: expected key 'volume' once, already given "
                                              "on line 2"},
        {header + "mass = 1\n", ":2: expected one of the keys"},
        {header + "principal_moments_per_density = 3 2 1\n", ":2: expected principal moments "
                                                             "per density 0 < I1 <= I2 <= I3"},
        {header + "principal_moments_per_density = 1 1 3\n", ":2: expected principal moments "
                                                             "with I1 + I2 >= I3"},
        {header + "sphere_count = 1.5\n", ":2: expected 'sphere_count = N' with a whole number"},
        {header + "volume = 1\n0 0 0 1\n", ":3: expected key 'principal_moments_per_density' "
                                           "before the sphere lines"},
        {header + keys + "sphere_count = 2\n0 0 0 0.01\n", ":6: expected sphere_count = 2 "
                                                           "sphere lines 'x y z r', the file "
                                                           "ends after 1"},
        {header + keys + "sphere_count = 1\n0 0 0 0.01\n0.001 0 0 0.01\n",
         ":7: expected no more than sphere_count = 1 sphere lines"},
        {header + keys + "sphere_count = 2\n0 0 0 0.01\n0.001 0 0\n",
         ":7: expected 4 numbers 'x y z r (m)', found 3 fields"},
        {header + keys + "sphere_count = 2\n0 0 0 0.01\n0.001 0 0 -0.01\n",
         ":7: expected a sphere radius r > 0"},
        {header + keys + "sphere_count = 2\n0 0 0 0.01\n0.001 zero 0 0.01\n",
         ":7: expected a finite number for field 2 of 'x y z r (m)', found 'zero'"},
        {header + keys + "sphere_count = 2\n0 0 0 0.01\nvolume = 2\n",
         ":7: expected a sphere line 'x y z r': keys come before the spheres"},
        {header + keys + "sphere_count = 2\n0 0 0 0.01\n0.002 0 0 0.01\n",
         ":4: expected bounding_radius = max |centre| + r of the spheres = 0.012, found 0.011"},
    };
    for (const Case& c : cases) {
        test::writeTextFile(path, c.text);
        const std::string message = inputErrorMessage([&] { loadClumpTemplate(path); });
        EXPECT_NE(message.find(path.string() + c.expected), std::string::npos)
            << "got: " << message << "\nexpected: " << c.expected;
    }
}

TEST(ClumpTemplateFile, CommentsAndBlankLinesAreSkipped) {
    const fs::path path = test::freshTestDirectory("clump_template_comments") / "c.txt";
    test::writeTextFile(path, "# abrade clump template v1\r\n\n# comment\nbounding_radius = 2\n"
                              "  volume=4.1\nsphere_count = 1\n"
                              "principal_moments_per_density = 1.6 1.6 1.6\n\n# spheres\n"
                              "+0 0 0 2\n");
    const ClumpTemplate shape = loadClumpTemplate(path);
    ASSERT_EQ(shape.spheres.size(), 1u);
    EXPECT_EQ(shape.volume, 4.1);
    EXPECT_EQ(shape.minRadius, 2.0);
    EXPECT_EQ(shape.maxRadius, 2.0);
}

TEST(ClumpTemplateFile, UnwritableDirectoryIsAnInputError) {
    const fs::path path = test::freshTestDirectory("clump_template_unwritable") / "no" / "t.txt";
    EXPECT_THROW(saveClumpTemplate(path, randomTemplate()), InputError);
}

} // namespace clump_template_file_test
} // namespace abrade
