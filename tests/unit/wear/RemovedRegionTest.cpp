#include "abrade/wear/RemovedRegion.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/wear/SphereRecession.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace abrade {
namespace removed_region_test {

constexpr Real kPi = std::numbers::pi;

/// Moments of a solid ball: V, V c, V c c^T + (4 pi / 15) r^5 1.
RemovedRegion ballMoments(const Sphere& s) {
    const Real v = 4.0 / 3.0 * kPi * std::pow(s.radius, 3);
    return {v, v * s.centre,
            v * s.centre * s.centre.transpose() +
                4.0 * kPi / 15.0 * std::pow(s.radius, 5) * Mat3::Identity()};
}

/// Mass properties of disjoint balls from their moments (parallel-axis theorem).
MassProperties disjointBalls(const std::vector<Sphere>& balls, Real density) {
    RemovedRegion sum;
    for (const Sphere& s : balls) {
        const RemovedRegion m = ballMoments(s);
        sum.volume += m.volume;
        sum.firstMoment += m.firstMoment;
        sum.secondMoment += m.secondMoment;
    }
    MassProperties props{};
    props.volume = sum.volume;
    props.mass = density * sum.volume;
    props.centroid = sum.firstMoment / sum.volume;
    const Mat3 central =
        density * (sum.secondMoment - sum.volume * props.centroid * props.centroid.transpose());
    props.inertia = central.trace() * Mat3::Identity() - central;
    diagonaliseInertia(props);
    props.voxelSize = 0.0;
    return props;
}

TEST(RemovedRegion, CuttingOutABallLeavesTheOthers) {
    const Real density = 2650.0;
    const Sphere a{Vec3(0.01, 0.0, -0.02), 0.010};
    const Sphere b{Vec3(0.04, 0.01, 0.0), 0.006};
    const Sphere c{Vec3(-0.02, 0.03, 0.01), 0.004};
    const MassProperties all = disjointBalls({a, b, c}, density);
    const MassProperties rest = withRegionRemoved(all, ballMoments(b), density);
    const MassProperties expected = disjointBalls({a, c}, density);
    EXPECT_NEAR(rest.volume, expected.volume, 1e-12 * expected.volume);
    EXPECT_NEAR(rest.mass, expected.mass, 1e-12 * expected.mass);
    EXPECT_LT((rest.centroid - expected.centroid).norm(), 1e-12);
    EXPECT_LT((rest.inertia - expected.inertia).norm(), 1e-10 * expected.inertia.norm());
    EXPECT_LT((rest.principalMoments - expected.principalMoments).norm(),
              1e-10 * expected.principalMoments.norm());
    EXPECT_NEAR(rest.principalAxes.determinant(), 1.0, 1e-12);
}

TEST(RemovedRegion, MatchesAFullRecomputationAfterRecessions) {
    // Three members of a five-sphere cluster lose 20% of their volume each; the clump's
    // properties updated region by region against unionMassProperties of the new members.
    // Errors: the regions' (<= 1% of the ~11% removed, at 3 standard errors) and the
    // voxel counts' (tolerance 3e-4).
    const Real density = 2650.0;
    std::vector<Sphere> members{{Vec3(0.0, 0.0, 0.0), 0.010},
                                {Vec3(0.011, 0.001, 0.0), 0.007},
                                {Vec3(-0.004, 0.010, 0.001), 0.008},
                                {Vec3(0.003, -0.004, 0.010), 0.0065},
                                {Vec3(0.008, 0.007, 0.004), 0.006}};
    VoxelOptions voxels;
    voxels.relativeTolerance = 3e-4;
    const MassProperties before = unionMassProperties(members, density, voxels);
    MassProperties props = before;
    Real removed = 0.0;
    for (const int index : {1, 2, 4}) {
        const Real volume =
            0.2 * 4.0 / 3.0 * kPi * std::pow(members[static_cast<std::size_t>(index)].radius, 3);
        const RecessionResult r = recedeSphere(members, index, volume);
        ASSERT_FALSE(r.merged);
        props = withRegionRemoved(props, r.region, density);
        removed += r.region.volume;
        members[static_cast<std::size_t>(index)] = r.sphere;
    }
    const MassProperties full = unionMassProperties(members, density, voxels);
    ASSERT_GT(removed, 0.08 * before.volume);
    EXPECT_NEAR(props.volume, full.volume, 0.005 * removed + 2e-4 * full.volume);
    EXPECT_NEAR(props.mass, full.mass, (0.005 * removed + 2e-4 * full.volume) * density);
    const Real size = std::cbrt(full.volume);
    EXPECT_LT((props.centroid - full.centroid).norm(), 1e-3 * size);
    // The inertia changed by ~20%; the update must follow it to about a percent of that.
    EXPECT_LT((props.inertia - full.inertia).norm(), 2e-3 * full.inertia.norm());
    EXPECT_LT((props.principalMoments - full.principalMoments).norm(),
              2e-3 * full.principalMoments.norm());
    EXPECT_GT((before.inertia - full.inertia).norm(), 0.1 * full.inertia.norm());
}

TEST(RemovedRegion, RejectsImpossibleRemovals) {
    const MassProperties ball = disjointBalls({{Vec3::Zero(), 0.01}}, 1000.0);
    RemovedRegion all = ballMoments({Vec3::Zero(), 0.01});
    EXPECT_THROW(withRegionRemoved(ball, all, 1000.0), InputError);
    all.volume = -1e-9;
    EXPECT_THROW(withRegionRemoved(ball, all, 1000.0), InputError);
    EXPECT_THROW(withRegionRemoved(ball, RemovedRegion{}, 0.0), InputError);
}

} // namespace removed_region_test
} // namespace abrade
