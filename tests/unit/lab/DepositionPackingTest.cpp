// Deposition packing: every member sphere of every clump clear of the others, of the wall
// and of the floor (checked pair by pair, independently of the height map), and the pack
// resting low (each clump touches the floor or a clump below within a few cells).

#include "abrade/lab/DepositionPacking.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/ClumpTemplateFile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace abrade {
namespace deposition_packing_test {

std::vector<ClumpTemplate> ballastShapes(int count, std::uint64_t seed) {
    const ClumpTemplate unit = loadClumpTemplate(ABRADE_SOURCE_DIR "/examples/ballast.clump.txt");
    SeededRandom random(seed);
    std::vector<ClumpTemplate> shapes;
    for (int i = 0; i < count; ++i)
        shapes.push_back(scaled(unit, random.uniform(0.025, 0.045)));
    return shapes;
}

struct WorldSphere {
    Vec3 centre;
    Real radius;
    int clump;
};

std::vector<WorldSphere> worldSpheres(const std::vector<ClumpTemplate>& shapes,
                                      const std::vector<ClumpPose>& poses) {
    std::vector<WorldSphere> all;
    for (std::size_t c = 0; c < shapes.size(); ++c)
        for (const Sphere& s : shapes[c].spheres)
            all.push_back({poses[c].position + poses[c].orientation * s.centre, s.radius, int(c)});
    return all;
}

TEST(DepositionPacking, ClumpsNeitherOverlapNorCrossTheWallOrTheFloor) {
    const std::vector<ClumpTemplate> shapes = ballastShapes(40, 3);
    SeededRandom random(7);
    const Real radius = 0.1;
    const DepositionOptions options;
    const std::vector<ClumpPose> poses = depositInCylinder(shapes, radius, random, options);
    ASSERT_EQ(poses.size(), shapes.size());
    const std::vector<WorldSphere> all = worldSpheres(shapes, poses);

    Real closestGap = std::numeric_limits<Real>::infinity();
    for (const WorldSphere& s : all) {
        EXPECT_GE(s.centre.z() - s.radius, options.clearance * (1 - 1e-9));
        EXPECT_LE(s.centre.head<2>().norm() + s.radius, radius - options.clearance * (1 - 1e-9));
    }
    for (std::size_t i = 0; i < all.size(); ++i)
        for (std::size_t j = i + 1; j < all.size(); ++j) {
            if (all[i].clump == all[j].clump) continue;
            const Real gap = (all[i].centre - all[j].centre).norm() - all[i].radius - all[j].radius;
            closestGap = std::min(closestGap, gap);
        }
    // The map is conservative: clumps never come closer than the clearance.
    EXPECT_GE(closestGap, options.clearance * (1 - 1e-9));
}

TEST(DepositionPacking, EveryClumpRestsOnTheFloorOrOnAnother) {
    const std::vector<ClumpTemplate> shapes = ballastShapes(30, 5);
    SeededRandom random(9);
    const DepositionOptions options;
    const std::vector<ClumpPose> poses = depositInCylinder(shapes, 0.1, random, options);
    const std::vector<WorldSphere> all = worldSpheres(shapes, poses);
    Real smallest = std::numeric_limits<Real>::infinity();
    for (const ClumpTemplate& s : shapes)
        smallest = std::min(smallest, s.minRadius);
    // Lowered as far as the map allows: some sphere of each clump is within the clearance plus
    // the map's conservatism of the floor or of a sphere of another clump. Over a cell the
    // map keeps the highest point of the spheres below and lowers the new one to clear it
    // there, so the gap left is of the order of a cell (the cell is about the smallest
    // radius); a clump left hanging higher would fail this.
    const Real slack = options.clearance + 2 * options.cellFraction * smallest;
    for (std::size_t c = 0; c < shapes.size(); ++c) {
        Real nearest = std::numeric_limits<Real>::infinity();
        for (const WorldSphere& s : all) {
            if (s.clump != int(c)) continue;
            nearest = std::min(nearest, s.centre.z() - s.radius);
            for (const WorldSphere& o : all)
                if (o.clump != int(c))
                    nearest = std::min(nearest, (s.centre - o.centre).norm() - s.radius - o.radius);
        }
        EXPECT_LE(nearest, slack) << "clump " << c;
    }
}

// The lowest of more random poses: the same clumps make a lower deposit (with 40 clumps the
// tops differ by far more than one clump's size would allow by chance).
TEST(DepositionPacking, MoreTrialsMakeALowerDeposit) {
    const std::vector<ClumpTemplate> shapes = ballastShapes(40, 3);
    auto top = [&](int trials) {
        SeededRandom random(7);
        const std::vector<ClumpPose> poses =
            depositInCylinder(shapes, 0.1, random, DepositionOptions{.trials = trials});
        Real highest = 0;
        for (const WorldSphere& s : worldSpheres(shapes, poses))
            highest = std::max(highest, s.centre.z() + s.radius);
        return highest;
    };
    const Real few = top(2), many = top(64);
    EXPECT_LT(many, 0.85 * few) << "2 trials: " << few << " m, 64 trials: " << many << " m";
}

TEST(DepositionPacking, RefusesAClumpWiderThanTheCylinder) {
    const std::vector<ClumpTemplate> shapes = ballastShapes(1, 1);
    SeededRandom random(1);
    EXPECT_THROW(depositInCylinder(shapes, 0.5 * shapes[0].boundingRadius, random), InputError);
}

TEST(DepositionPacking, IsDeterministicForASeed) {
    const std::vector<ClumpTemplate> shapes = ballastShapes(10, 2);
    SeededRandom a(4), b(4);
    const std::vector<ClumpPose> pa = depositInCylinder(shapes, 0.1, a);
    const std::vector<ClumpPose> pb = depositInCylinder(shapes, 0.1, b);
    for (std::size_t i = 0; i < pa.size(); ++i) {
        EXPECT_EQ(pa[i].position, pb[i].position);
        EXPECT_EQ(pa[i].orientation.coeffs(), pb[i].orientation.coeffs());
    }
}

} // namespace deposition_packing_test
} // namespace abrade
