#include "abrade/wear/SphereRecession.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/core/SeededRandom.hpp"
#include "abrade/io/ClumpTemplateFile.hpp"
#include "abrade/shape/ClumpTemplate.hpp"

#include "RemovalMonteCarlo.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

namespace abrade {
namespace sphere_recession_test {

constexpr Real kPi = std::numbers::pi;

Real sphereVolume(Real r) {
    return 4.0 / 3.0 * kPi * r * r * r;
}

/// Volume of the union of two balls (radii a, b, centres d apart), from the lens formula
/// V_lens = pi (a + b - d)^2 (d^2 + 2 d b - 3 b^2 + 2 d a + 6 a b - 3 a^2) / (12 d).
Real pairUnionVolume(const Sphere& p, const Sphere& q) {
    const Real a = p.radius;
    const Real b = q.radius;
    const Real d = (p.centre - q.centre).norm();
    if (d >= a + b) return sphereVolume(a) + sphereVolume(b);
    if (d <= std::abs(a - b)) return sphereVolume(std::max(a, b));
    const Real lens = kPi * (a + b - d) * (a + b - d) *
                      (d * d + 2 * d * b - 3 * b * b + 2 * d * a + 6 * a * b - 3 * a * a) /
                      (12 * d);
    return sphereVolume(a) + sphereVolume(b) - lens;
}

/// The circle where the surfaces of s and parent cross.
struct Circle {
    Vec3 centre;
    Real radius;
};
Circle crossing(const Sphere& s, const Sphere& parent) {
    const Vec3 axis = s.centre - parent.centre;
    const Real d = axis.norm();
    const Real a = (d * d + parent.radius * parent.radius - s.radius * s.radius) / (2 * d);
    return {parent.centre + a / d * axis, std::sqrt(parent.radius * parent.radius - a * a)};
}

/// Five overlapping spheres (m): a core and four lobes of radius 6-8 mm.
std::vector<Sphere> fiveSphereCluster() {
    return {{Vec3(0.0, 0.0, 0.0), 0.010},
            {Vec3(0.011, 0.001, 0.0), 0.007},
            {Vec3(-0.004, 0.010, 0.001), 0.008},
            {Vec3(0.003, -0.004, 0.010), 0.0065},
            {Vec3(0.008, 0.007, 0.004), 0.006}};
}

/// examples/ballast.clump.txt (200 spheres) scaled to a 40 mm clump.
std::vector<Sphere> ballastClump() {
    const ClumpTemplate shape = loadClumpTemplate(ABRADE_SOURCE_DIR "/examples/ballast.clump.txt");
    return scaled(shape, 0.02 / shape.boundingRadius).spheres;
}

TEST(RecessionParent, IsTheLargestOverlappingMember) {
    const std::vector<Sphere> members{{Vec3(0, 0, 0), 1.0},
                                      {Vec3(1.5, 0, 0), 1.0},
                                      {Vec3(0, 1.9, 0), 1.4},
                                      {Vec3(0, 0, 4.0), 3.0}}; // touching only: no overlap
    EXPECT_EQ(recessionParent(members, 0), 2);
    EXPECT_EQ(recessionParent(members, 1), 0); // 2 is 2.42 away, beyond 1 + 1.4
}

TEST(RecessionParent, BreaksTiesByDistanceThenIndex) {
    const std::vector<Sphere> nearer{{Vec3(0, 0, 0), 1.0},
                                     {Vec3(0, 1.9, 0), 1.4},
                                     {Vec3(1.6, 0, 0), 1.4},
                                     {Vec3(0, -1.7, 0), 1.3}};
    EXPECT_EQ(recessionParent(nearer, 0), 2);
    const std::vector<Sphere> level{
        {Vec3(0, 0, 0), 1.0}, {Vec3(0, 1.8, 0), 1.4}, {Vec3(1.8, 0, 0), 1.4}};
    EXPECT_EQ(recessionParent(level, 0), 1);
}

TEST(RecessionParent, IgnoresHiddenMembersAndFindsLoneSpheres) {
    // Member 1 lies inside member 0: it cannot be 0's parent; 0 is lone, 1's parent is 0.
    const std::vector<Sphere> members{{Vec3(0, 0, 0), 2.0}, {Vec3(0.3, 0, 0), 0.5}};
    EXPECT_EQ(recessionParent(members, 0), -1);
    EXPECT_EQ(recessionParent(members, 1), 0);
    const std::vector<Sphere> single{{Vec3(1, 2, 3), 0.5}};
    EXPECT_EQ(recessionParent(single, 0), -1);
    EXPECT_THROW(recessionParent(single, 1), InputError);
}

TEST(SphereRecession, KeepsTheCircleSharedWithTheParent) {
    const std::vector<std::vector<Sphere>> pairs{
        {{Vec3(0, 0, 0), 0.010}, {Vec3(0.008, 0.002, -0.001), 0.006}},
        {{Vec3(0, 0, 0), 0.010}, {Vec3(0.0, 0.013, 0.004), 0.005}},  // mostly outside
        {{Vec3(0, 0, 0), 0.010}, {Vec3(0.003, 0.0, 0.0), 0.0085}},   // mostly inside
        {{Vec3(0, 0, 0), 0.004}, {Vec3(0.006, 0.0, 0.001), 0.007}}}; // parent smaller
    for (const auto& members : pairs) {
        // Fractions of what the member adds to the union.
        const Real own = pairUnionVolume(members[0], members[1]) -
                         sphereVolume(std::max(members[0].radius, members[1].radius));
        for (const Real fraction : {1e-3, 0.05, 0.5}) {
            const RecessionResult r = recedeSphere(members, 1, fraction * own);
            ASSERT_EQ(r.parent, 0);
            ASSERT_FALSE(r.merged);
            const Circle before = crossing(members[1], members[0]);
            const Circle after = crossing(r.sphere, members[0]);
            const Real scale = members[0].radius;
            EXPECT_LT((after.centre - before.centre).norm(), 1e-9 * scale);
            EXPECT_LT(std::abs(after.radius - before.radius), 1e-9 * scale);
        }
    }
}

TEST(SphereRecession, RemovesTheRequestedVolumeFromAnIsolatedPair) {
    // With two spheres the union volume is exact (lens formula); the quadrature has no
    // sampled cell then, so it should be within its solve tolerance, far inside 1%.
    const std::vector<std::vector<Sphere>> pairs{
        {{Vec3(0, 0, 0), 0.010}, {Vec3(0.008, 0.002, -0.001), 0.006}},
        {{Vec3(0, 0, 0), 0.010}, {Vec3(0.0, 0.013, 0.004), 0.005}},
        {{Vec3(0, 0, 0), 0.004}, {Vec3(0.006, 0.0, 0.001), 0.007}}};
    for (const auto& members : pairs) {
        for (const Real fraction : {1e-4, 1e-2, 0.2}) {
            const Real volume = fraction * sphereVolume(members[1].radius);
            const RecessionResult r = recedeSphere(members, 1, volume);
            const Real removed =
                pairUnionVolume(members[0], members[1]) - pairUnionVolume(members[0], r.sphere);
            EXPECT_NEAR(removed, volume, 1e-3 * volume) << "fraction " << fraction;
            EXPECT_NEAR(r.region.volume, removed, 1e-3 * volume);
            EXPECT_EQ(r.leftoverVolume, 0.0);
        }
    }
}

TEST(SphereRecession, MeetsTheToleranceInAFiveSphereCluster) {
    const std::vector<Sphere> members = fiveSphereCluster();
    for (int index = 1; index < 5; ++index) {
        const Sphere& s = members[static_cast<std::size_t>(index)];
        // A thick removal against an unbiased box count, which also shows that nothing is
        // added outside the old sphere; a thin one against the ray count.
        const Real thick = 0.05 * sphereVolume(s.radius);
        const RecessionResult r = recedeSphere(members, index, thick);
        ASSERT_FALSE(r.merged);
        const test::RegionEstimate box =
            test::boxMonteCarlo(members, index, r.sphere, 6'000'000, 11 + index);
        EXPECT_LT(box.volumeError, 0.003 * thick);
        EXPECT_NEAR(box.volume, thick, 0.01 * thick) << "member " << index;
        EXPECT_EQ(box.added, 0);
        EXPECT_NEAR(r.region.volume, thick, 0.001 * thick);

        const Real thin = 1e-3 * sphereVolume(s.radius);
        const RecessionResult q = recedeSphere(members, index, thin);
        const test::RegionEstimate rays =
            test::rayMonteCarlo(members, index, q.parent, q.sphere, 300, 21 + index);
        EXPECT_LT(rays.volumeError, 0.003 * thin);
        EXPECT_NEAR(rays.volume, thin, 0.01 * thin) << "member " << index;
        EXPECT_LE(q.errorEstimate, 0.01 / 3.0);
    }
}

TEST(SphereRecession, ReturnsTheMomentsOfTheRemovedRegion) {
    // Centroid and spread of the removed region against the box count's.
    const std::vector<Sphere> members = fiveSphereCluster();
    const int index = 1;
    const Real volume = 0.1 * sphereVolume(members[1].radius);
    const RecessionResult r = recedeSphere(members, index, volume);
    const test::RegionEstimate box = test::boxMonteCarlo(members, index, r.sphere, 4'000'000, 5);
    const Vec3 centroid = r.region.firstMoment / r.region.volume;
    const Vec3 expected = box.first / box.volume;
    EXPECT_LT((centroid - expected).norm(), 0.01 * members[1].radius);
    const auto spread = [](const Mat3& second, const Vec3& first, Real v) {
        return (second / v - (first / v) * (first / v).transpose()).eval();
    };
    const Mat3 ours = spread(r.region.secondMoment, r.region.firstMoment, r.region.volume);
    const Mat3 theirs = spread(box.second, box.first, box.volume);
    EXPECT_LT((ours - theirs).norm(), 0.03 * theirs.norm());
}

TEST(SphereRecession, MeetsTheToleranceInTheBallastClump) {
    // Members of examples/ballast.clump.txt (40 mm clump, 0.9-10 mm spheres) of 3.5-5 mm
    // overlapping 40-60 others each, with enough of their own surface exposed for a
    // precise independent count; a thin removal (0.5% of the sphere) each, against the
    // jittered ray count.
    const std::vector<Sphere> members = ballastClump();
    for (const int index : {17, 35, 71, 100}) {
        const Real volume = 5e-3 * sphereVolume(members[static_cast<std::size_t>(index)].radius);
        const RecessionResult r = recedeSphere(members, index, volume);
        ASSERT_FALSE(r.merged) << "member " << index;
        const test::RegionEstimate rays =
            test::rayMonteCarlo(members, index, r.parent, r.sphere, 500, 31 + index);
        EXPECT_LT(rays.volumeError, 0.003 * volume) << "member " << index;
        EXPECT_NEAR(rays.volume, volume, 0.01 * volume) << "member " << index;
        EXPECT_LE(r.errorEstimate, 0.01 / 3.0);
    }
}

TEST(SphereRecession, HonoursATighterTolerance) {
    const std::vector<Sphere> members = fiveSphereCluster();
    RecessionOptions options;
    options.volumeTolerance = 0.003;
    const int index = 2;
    const Real volume = 0.01 * sphereVolume(members[2].radius);
    const RecessionResult r = recedeSphere(members, index, volume, options);
    EXPECT_LE(r.errorEstimate, 0.003 / 3.0);
    const test::RegionEstimate rays =
        test::rayMonteCarlo(members, index, r.parent, r.sphere, 700, 3);
    EXPECT_LT(rays.volumeError, 0.001 * volume);
    EXPECT_NEAR(rays.volume, volume, 0.003 * volume);
}

TEST(SphereRecession, StopsAtTheMergeAndReportsTheLeftover) {
    // Member 1 is mostly inside the core (0) and lobe 2: it has little of its own.
    std::vector<Sphere> members = fiveSphereCluster();
    members[1] = {Vec3(0.004, 0.004, 0.0), 0.0068};
    const Real exclusive = [&] {
        // Its own volume: what the union loses without it (box count of the old sphere).
        const test::RegionEstimate box = test::boxMonteCarlo(members, 1, members[0], 4'000'000, 9);
        return box.volume;
    }();
    ASSERT_GT(exclusive, 0.0);
    const Real volume = 0.2 * sphereVolume(members[1].radius);
    ASSERT_GT(volume, 2.0 * exclusive);
    const RecessionResult r = recedeSphere(members, 1, volume);
    EXPECT_TRUE(r.merged);
    EXPECT_EQ(r.parent, 0);
    EXPECT_EQ(r.sphere.centre, members[0].centre);
    EXPECT_EQ(r.sphere.radius, members[0].radius);
    EXPECT_NEAR(r.region.volume, exclusive, 0.01 * exclusive);
    EXPECT_DOUBLE_EQ(r.leftoverVolume, volume - r.region.volume);

    // A member already inside its parent gives nothing and is left where it is.
    const std::vector<Sphere> inside{{Vec3(0, 0, 0), 0.010}, {Vec3(0.002, 0, 0), 0.005}};
    const RecessionResult hidden = recedeSphere(inside, 1, 1e-9);
    EXPECT_TRUE(hidden.merged);
    EXPECT_EQ(hidden.parent, 0);
    EXPECT_EQ(hidden.sphere.radius, 0.005);
    EXPECT_EQ(hidden.leftoverVolume, 1e-9);
    EXPECT_EQ(hidden.region.volume, 0.0);
}

TEST(SphereRecession, MergesAPairExactlyWhenAskedForTooMuch) {
    const std::vector<Sphere> members{{Vec3(0, 0, 0), 0.010}, {Vec3(0.008, 0.0, 0.0), 0.006}};
    const Real own = pairUnionVolume(members[0], members[1]) - sphereVolume(0.010);
    const RecessionResult r = recedeSphere(members, 1, 2.0 * own);
    EXPECT_TRUE(r.merged);
    EXPECT_NEAR(r.region.volume, own, 1e-6 * own);
    EXPECT_NEAR(r.leftoverVolume, own, 1e-6 * own);
}

TEST(SphereRecession, ShrinksALoneSphereConcentrically) {
    const std::vector<Sphere> lone{{Vec3(0.01, -0.02, 0.03), 0.005}, {Vec3(0.05, 0, 0), 0.01}};
    const Real volume = 0.1 * sphereVolume(0.005);
    const RecessionResult r = recedeSphere(lone, 0, volume);
    EXPECT_EQ(r.parent, -1);
    EXPECT_FALSE(r.merged);
    EXPECT_EQ(r.sphere.centre, lone[0].centre);
    EXPECT_NEAR(r.sphere.radius, 0.005 * std::cbrt(0.9), 1e-15);
    EXPECT_NEAR(r.region.volume, volume, 1e-15 * volume);
    EXPECT_LT((r.region.firstMoment - volume * lone[0].centre).norm(), 1e-12 * volume * 0.03);
    // A shell's second moment about its centre: (4 pi / 15)(r^5 - r'^5) per axis.
    const Real shell = 4.0 * kPi / 15.0 * (std::pow(0.005, 5) - std::pow(r.sphere.radius, 5));
    const Mat3 expected =
        volume * lone[0].centre * lone[0].centre.transpose() + shell * Mat3::Identity();
    EXPECT_LT((r.region.secondMoment - expected).norm(), 1e-12 * expected.norm());

    // Asked for more than all of it: radius 0, the rest left over.
    const std::vector<Sphere> single{{Vec3(0, 0, 0), 0.005}};
    const RecessionResult gone = recedeSphere(single, 0, 2.0 * sphereVolume(0.005));
    EXPECT_TRUE(gone.merged);
    EXPECT_EQ(gone.sphere.radius, 0.0);
    EXPECT_NEAR(gone.leftoverVolume, sphereVolume(0.005), 1e-15);
    EXPECT_NEAR(gone.region.volume, sphereVolume(0.005), 1e-15);
}

TEST(SphereRecession, ChangesNothingForZeroVolume) {
    const std::vector<Sphere> members = fiveSphereCluster();
    const RecessionResult r = recedeSphere(members, 3, 0.0);
    EXPECT_EQ(r.sphere.centre, members[3].centre);
    EXPECT_EQ(r.sphere.radius, members[3].radius);
    EXPECT_EQ(r.region.volume, 0.0);
    EXPECT_EQ(r.region.firstMoment, Vec3::Zero());
    EXPECT_EQ(r.region.secondMoment, Mat3::Zero());
    EXPECT_EQ(r.leftoverVolume, 0.0);
    EXPECT_FALSE(r.merged);
    EXPECT_EQ(r.iterations, 0);
}

TEST(SphereRecession, RejectsBadInput) {
    const std::vector<Sphere> members = fiveSphereCluster();
    EXPECT_THROW(recedeSphere(members, 5, 1e-9), InputError);
    EXPECT_THROW(recedeSphere(members, -1, 1e-9), InputError);
    EXPECT_THROW(recedeSphere(members, 1, -1e-9), InputError);
    EXPECT_THROW(recedeSphere(members, 1, std::numeric_limits<Real>::quiet_NaN()), InputError);
    RecessionOptions loose;
    loose.volumeTolerance = 0.5;
    EXPECT_THROW(recedeSphere(members, 1, 1e-9, loose), InputError);
    RecessionOptions deep;
    deep.maxDepth = 20;
    EXPECT_THROW(recedeSphere(members, 1, 1e-9, deep), InputError);
    std::vector<Sphere> broken = members;
    broken[4].radius = 0.0;
    EXPECT_THROW(recedeSphere(broken, 1, 1e-9), InputError);
}

TEST(SphereRecession, IsDeterministic) {
    // The same event gives the same bits, also after other events on the same thread.
    const std::vector<Sphere> members = ballastClump();
    const RecessionResult first = recedeSphere(members, 91, 1e-10);
    recedeSphere(fiveSphereCluster(), 2, 1e-8);
    const RecessionResult again = recedeSphere(members, 91, 1e-10);
    EXPECT_EQ(first.sphere.centre, again.sphere.centre);
    EXPECT_EQ(first.sphere.radius, again.sphere.radius);
    EXPECT_EQ(first.region.secondMoment, again.region.secondMoment);
    EXPECT_EQ(first.iterations, again.iterations);
}

TEST(SphereRecession, StaysValidOverManyRandomEvents) {
    // Random members and volumes (1e-4 to 1 of the member's volume) on the ballast clump,
    // each result applied; a merged member is dropped and its leftover is the next event,
    // on its parent, as docs/wear-geometry.md recommends. Radii stay finite and positive,
    // a receded member still crosses its parent and lies between its old centre and the
    // parent's, and nothing removed or left over is negative.
    std::vector<Sphere> members = ballastClump();
    SeededRandom random(2024);
    int index = -1;
    Real volume = 0.0;
    for (int event = 0; event < 150; ++event) {
        if (index < 0) {
            index = static_cast<int>(random.index(members.size()));
            volume = std::pow(10.0, random.uniform(-4.0, 0.0)) *
                     sphereVolume(members[static_cast<std::size_t>(index)].radius);
        }
        const Sphere before = members[static_cast<std::size_t>(index)];
        const RecessionResult r = recedeSphere(members, index, volume);
        ASSERT_TRUE(std::isfinite(r.sphere.radius)) << "event " << event;
        ASSERT_TRUE(r.sphere.centre.allFinite());
        ASSERT_GE(r.region.volume, 0.0);
        ASSERT_GE(r.leftoverVolume, 0.0);
        ASSERT_TRUE(std::isfinite(r.errorEstimate));
        if (r.merged) {
            members.erase(members.begin() + index);
            index = r.parent < 0 ? -1 : r.parent - (r.parent > index ? 1 : 0);
            volume = r.leftoverVolume;
            if (volume == 0.0) index = -1;
            continue;
        }
        ASSERT_GT(r.sphere.radius, 0.0);
        ASSERT_GE(r.parent, 0);
        const Sphere& parent = members[static_cast<std::size_t>(r.parent)];
        const Real d = (r.sphere.centre - parent.centre).norm();
        ASSERT_LT(d, parent.radius + r.sphere.radius);
        ASSERT_GT(d + r.sphere.radius, parent.radius);
        const Vec3 along = before.centre - parent.centre;
        const Real t = (r.sphere.centre - parent.centre).dot(along) / along.squaredNorm();
        ASSERT_GE(t, 0.0);
        ASSERT_LE(t, 1.0 + 1e-12);
        ASSERT_LT(((r.sphere.centre - parent.centre) - t * along).norm(), 1e-12);
        members[static_cast<std::size_t>(index)] = r.sphere;
        index = -1;
    }
}

TEST(SphereRecession, DISABLED_Timing) {
    // Run by hand (--gtest_also_run_disabled_tests): CPU time per recession event on the
    // ballast clump and on a clump of 30 spheres of 5-15 mm, thin removals.
    const auto time = [](const std::vector<Sphere>& members, Real fraction) {
        const std::clock_t start = std::clock();
        int events = 0;
        for (int round = 0; round < 3; ++round) {
            for (std::size_t i = 0; i < members.size(); ++i) {
                recedeSphere(members, static_cast<int>(i),
                             fraction * sphereVolume(members[i].radius));
                ++events;
            }
        }
        return 1e6 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC / events;
    };
    std::vector<Sphere> thirty;
    SeededRandom random(7);
    while (thirty.size() < 30) {
        const Real r = random.uniform(0.005, 0.015);
        const Vec3 c = random.uniform(0.0, 0.020 - r) * random.unitVector();
        thirty.push_back({c, r});
    }
    for (const Real fraction : {1e-3, 1e-2}) {
        std::printf("volume %g of the sphere: ballast clump %.0f us/event, 30 spheres %.0f "
                    "us/event\n",
                    fraction, time(ballastClump(), fraction), time(thirty, fraction));
    }
}

} // namespace sphere_recession_test
} // namespace abrade
