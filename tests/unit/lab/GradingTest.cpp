// Grading: the target curve of the EN 13450 envelope, draws of 600–1000 particles that meet
// every sieve and the band (deterministic per seed, close to the target), sieving by hand,
// and the clear errors of envelopes that cannot be met.

#include "abrade/lab/Grading.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace abrade {
namespace grading_test {

// Sieve size at unit scale of a generated stone is about 0.9 (its width W is 1); any value
// works, the draws are in sieve size.
constexpr Real kUnitSieve = 0.9;

std::string inputErrorOf(const auto& action) {
    try {
        action();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
}

TEST(Grading, TargetCurveIsTheMiddleOfTheEn13450Envelope) {
    const GradingCurve c = targetCurve(en13450Ballast31_5to50A());
    const std::vector<Real> apertures{
        22.4e-3 * 22.4 / 31.5, 22.4e-3, 31.5e-3, 40e-3, 50e-3, 63e-3, 80e-3};
    const std::vector<Real> passing{0, 1.5, 13, 47.5, 84.5, 100, 100};
    ASSERT_EQ(c.apertures.size(), apertures.size());
    for (std::size_t k = 0; k < apertures.size(); ++k) {
        EXPECT_NEAR(c.apertures[k], apertures[k], 1e-15);
        EXPECT_DOUBLE_EQ(c.passing[k], passing[k]);
    }
}

TEST(Grading, BandPullsTheCurveApartWhenTheMiddleIsNotEnough) {
    // Middle curve: 20% at 31.5 mm, 80% at 50 mm, 60% between them; the band needs 70%.
    // Its most is 100 − 0 = 100, so the curve is moved until the band holds (70 + 100)/2.
    GradingTable t{
        "test", {{31.5e-3, 0, 40}, {50e-3, 60, 100}, {63e-3, 100, 100}}, {{31.5e-3, 50e-3, 70}}};
    const GradingCurve c = targetCurve(t);
    ASSERT_EQ(c.passing.size(), 4u); // a 0% point below 31.5 mm first
    EXPECT_NEAR(c.passing[2] - c.passing[1], 85.0, 1e-12);
    EXPECT_GE(c.passing[1], 0.0);
    EXPECT_LE(c.passing[2], 100.0);
}

class GradingDraw : public ::testing::TestWithParam<std::size_t> {};

TEST_P(GradingDraw, MeetsEverySieveAndFollowsTheTarget) {
    const std::size_t count = GetParam();
    const GradingTable table = en13450Ballast31_5to50A();
    const GradingCurve target = targetCurve(table);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const std::vector<Real> scales = drawGradingScales(table, kUnitSieve, count, seed);
        ASSERT_EQ(scales.size(), count);
        const GradingCheck check = checkGrading(table, kUnitSieve, scales);
        EXPECT_TRUE(check.ok()) << "seed " << seed;
        // Distance from the target, bounded by what discreteness allows: the count of class k
        // is off by less than one particle, and its stratified sizes move its mass by less
        // than one particle mass; the total mass moves with them (a second factor 2). With
        // m_k the mass of a particle at the top of class k, |ΔP| ≤ 4 Σ_k m_k / M.
        Real total = 0;
        for (const Real s : scales)
            total += s * s * s;
        Real topMasses = 0;
        for (std::size_t k = 1; k < target.apertures.size(); ++k) {
            if (target.passing[k] > target.passing[k - 1])
                topMasses += std::pow(target.apertures[k] / kUnitSieve, 3);
        }
        const Real bound = 100.0 * 4.0 * topMasses / total;
        Real worst = 0;
        for (const SieveCheck& s : check.sieves) {
            const auto k = static_cast<std::size_t>(
                std::find_if(target.apertures.begin(), target.apertures.end(),
                             [&](Real a) { return std::abs(a - s.aperture) < 1e-12; }) -
                target.apertures.begin());
            worst = std::max(worst, std::abs(s.passing - target.passing[k]));
        }
        EXPECT_LT(worst, bound) << "seed " << seed;
        RecordProperty("worstDeviationSeed" + std::to_string(seed), fmt::format("{:.3e}", worst));
        RecordProperty("boundSeed" + std::to_string(seed), fmt::format("{:.3e}", bound));
    }
}

INSTANTIATE_TEST_SUITE_P(Counts, GradingDraw, ::testing::Values(600, 800, 1000));

TEST(Grading, DrawIsDeterministicPerSeed) {
    const GradingTable table = en13450Ballast31_5to50A();
    const auto a = drawGradingScales(table, kUnitSieve, 800, 4);
    EXPECT_EQ(a, drawGradingScales(table, kUnitSieve, 800, 4));
    EXPECT_NE(a, drawGradingScales(table, kUnitSieve, 800, 5));
    // Shuffled: the order is not by size.
    EXPECT_FALSE(std::is_sorted(a.begin(), a.end()));
}

TEST(Grading, WritesTheCurveOfAnEightHundredParticleDraw) {
    const GradingTable table = en13450Ballast31_5to50A();
    const GradingCheck check =
        checkGrading(table, kUnitSieve, drawGradingScales(table, kUnitSieve, 800, 1));
    const auto dir = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR);
    std::filesystem::create_directories(dir);
    writeGradingCsv(dir / "grading_800.csv", check);
    const std::string csv = gradingCsv(check);
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "aperture_mm,passing_percent,min_percent,max_percent");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
    EXPECT_NE(csv.find("\n22.4,"), std::string::npos);
}

TEST(Grading, DrawForATotalMass) {
    // 2650 kg/m³ granite; a unit-scale stone of volume 0.48 (width 1) at sieve size 0.9.
    const GradingTable table = en13450Ballast31_5to50A();
    const Real volume = 0.48, density = 2650, mass = 60.0;
    const auto scales = drawGradingScalesForMass(table, kUnitSieve, volume, density, mass, 2);
    Real drawn = 0, largest = 0;
    for (const Real s : scales) {
        drawn += density * volume * s * s * s;
        largest = std::max(largest, density * volume * s * s * s);
    }
    EXPECT_NEAR(drawn, mass, 3 * largest);
    EXPECT_TRUE(checkGrading(table, kUnitSieve, scales).ok());
    RecordProperty("particles", std::to_string(scales.size()));
}

TEST(Grading, SievingByHand) {
    // Unit sieve 1; sieve sizes 30, 45 and 60 mm, masses 27 : 91.125 : 216 (∝ s³).
    const GradingTable table = en13450Ballast31_5to50A();
    const std::vector<Real> scales{0.045, 0.030, 0.060};
    const GradingCheck c = checkGrading(table, 1.0, scales);
    const Real total = 27 + 91.125 + 216;
    const std::vector<Real> expected{
        0, 100 * 27 / total, 100 * 27 / total, 100 * 118.125 / total, 100, 100};
    ASSERT_EQ(c.sieves.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k)
        EXPECT_NEAR(c.sieves[k].passing, expected[k], 1e-12) << "sieve " << k;
    EXPECT_TRUE(c.sieves[1].ok);  // 8.1% at 31.5 mm: within 1–25%
    EXPECT_FALSE(c.sieves[2].ok); // 8.1% at 40 mm: below 30%
    EXPECT_NEAR(c.bands[0].percent, 100 * 91.125 / total, 1e-12);
    EXPECT_FALSE(c.bands[0].ok);
    EXPECT_FALSE(c.ok());
    // Exactly on an aperture passes.
    const GradingCheck edge = checkGrading(table, 1.0, std::vector<Real>{0.05});
    EXPECT_DOUBLE_EQ(edge.sieves[3].passing, 100.0);
}

TEST(Grading, TablesThatCannotBeMetSayWhy) {
    GradingTable crossing{
        "crossing", {{31.5e-3, 0, 25}, {40e-3, 60, 65}, {50e-3, 40, 50}, {63e-3, 100, 100}}, {}};
    std::string m = inputErrorOf([&] { targetCurve(crossing); });
    EXPECT_NE(m.find("'crossing'"), std::string::npos) << m;
    EXPECT_NE(m.find("40 mm needs at least 60%"), std::string::npos) << m;
    EXPECT_NE(m.find("50 mm allows at most 50%"), std::string::npos) << m;

    GradingTable band = en13450Ballast31_5to50A();
    band.bands[0].minPercent = 99;
    m = inputErrorOf([&] { targetCurve(band); });
    EXPECT_NE(m.find("31.5 mm–50 mm needs at least 99%"), std::string::npos) << m;

    GradingTable open{"open", {{31.5e-3, 0, 25}, {50e-3, 70, 99}}, {}};
    m = inputErrorOf([&] { targetCurve(open); });
    EXPECT_NE(m.find("largest sieve (50 mm)"), std::string::npos) << m;

    GradingTable unordered{"unordered", {{40e-3, 0, 50}, {31.5e-3, 0, 50}, {63e-3, 100, 100}}, {}};
    m = inputErrorOf([&] { targetCurve(unordered); });
    EXPECT_NE(m.find("expected increasing apertures"), std::string::npos) << m;

    GradingTable limits{"limits", {{31.5e-3, 30, 20}, {63e-3, 100, 100}}, {}};
    m = inputErrorOf([&] { targetCurve(limits); });
    EXPECT_NE(m.find("0 ≤ min ≤ max ≤ 100"), std::string::npos) << m;

    GradingTable offSieve = en13450Ballast31_5to50A();
    offSieve.bands[0].lowerAperture = 30e-3;
    m = inputErrorOf([&] { targetCurve(offSieve); });
    EXPECT_NE(m.find("not between two of its sieves"), std::string::npos) << m;

    m = inputErrorOf([&] { drawGradingScales(en13450Ballast31_5to50A(), kUnitSieve, 3, 1); });
    EXPECT_NE(m.find("expected more particles"), std::string::npos) << m;
    m = inputErrorOf([&] { drawGradingScales(en13450Ballast31_5to50A(), kUnitSieve, 0, 1); });
    EXPECT_NE(m.find("0 particles"), std::string::npos) << m;
}

} // namespace grading_test
} // namespace abrade
