#include "abrade/shape/ClumpTemplate.hpp"

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace abrade {
namespace clump_template_test {

/// An elongated 5-sphere clump (m) symmetric under reflection in each coordinate plane, so
/// that its centroid is the origin and its principal axes are x (smallest moment), y, z.
std::vector<Sphere> symmetricClump() {
    return {{Vec3(0.0, 0.0, 0.0), 0.010},
            {Vec3(0.016, 0.0, 0.0), 0.008},
            {Vec3(-0.016, 0.0, 0.0), 0.008},
            {Vec3(0.0, 0.007, 0.0), 0.007},
            {Vec3(0.0, -0.007, 0.0), 0.007}};
}

const Quat kWorldRotation(Eigen::AngleAxis<Real>(1.234, Vec3(0.2, 0.9, -0.4).normalized()));
const Vec3 kWorldShift(0.31, -0.24, 0.57);

std::vector<Sphere> toWorld(const std::vector<Sphere>& body) {
    std::vector<Sphere> world;
    for (const Sphere& s : body)
        world.push_back({kWorldShift + kWorldRotation * s.centre, s.radius});
    return world;
}

TEST(ClumpTemplate, RecoversCentroidAndPrincipalAxesOfARotatedClump) {
    const std::vector<Sphere> world = toWorld(symmetricClump());
    const TemplateFit fit = makeClumpTemplate(world);
    const Real maxRadius = 0.010;

    // Voxel centroid error is ~1e-4 of the size; 1e-3 of the largest radius is a real bound.
    EXPECT_LT((fit.centroid - kWorldShift).norm(), 1e-3 * maxRadius);
    RecordProperty("centroidError",
                   std::to_string((fit.centroid - kWorldShift).norm() / maxRadius));

    const Mat3 axes = fit.bodyToInput.toRotationMatrix();
    const Mat3 expected = kWorldRotation.toRotationMatrix();
    EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
    for (int c = 0; c < 3; ++c) {
        // Up to sign. The moments differ by > 5% (checked below) and the voxel error of the
        // tensor is ~1e-4 of its norm, so the axes are good to ~2 mrad at worst.
        const Real angle = std::acos(std::min(1.0, std::abs(axes.col(c).dot(expected.col(c)))));
        EXPECT_LT(angle, 3e-3) << "axis " << c;
        RecordProperty("axisAngle" + std::to_string(c), std::to_string(angle));
    }
    const Vec3 moments = fit.shape.principalMomentsPerDensity;
    EXPECT_GT(moments[1] / moments[0], 1.05);
    EXPECT_GT(moments[2] / moments[1], 1.05);
}

TEST(ClumpTemplate, BodySpheresReproduceInputSpheres) {
    const std::vector<Sphere> world = toWorld(symmetricClump());
    const TemplateFit fit = makeClumpTemplate(world);
    ASSERT_EQ(fit.shape.spheres.size(), world.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
        const Vec3 placed = fit.centroid + fit.bodyToInput * fit.shape.spheres[i].centre;
        EXPECT_LT((placed - world[i].centre).norm(), 1e-12) << "sphere " << i;
        EXPECT_EQ(fit.shape.spheres[i].radius, world[i].radius);
    }
}

TEST(ClumpTemplate, BodyFrameIsPrincipalAndCentred) {
    const std::vector<Sphere> world = toWorld(symmetricClump());
    const TemplateFit fit = makeClumpTemplate(world);
    const ClumpTemplate& shape = fit.shape;

    const MassProperties inWorld = unionMassProperties(world, 1.0);
    EXPECT_EQ(shape.volume, inWorld.volume);
    EXPECT_EQ(shape.principalMomentsPerDensity, inWorld.principalMoments);

    // An independent voxel integration of the body-frame spheres (a differently oriented
    // grid): centred at the origin, inertia diagonal with the template's moments.
    const MassProperties inBody = unionMassProperties(shape.spheres, 1.0);
    const Mat3 diagonal = shape.principalMomentsPerDensity.asDiagonal();
    EXPECT_LT(inBody.centroid.norm(), 1e-3 * shape.maxRadius);
    EXPECT_LT((inBody.inertia - diagonal).norm() / diagonal.norm(), 1e-3);
    EXPECT_NEAR(inBody.volume / shape.volume, 1.0, 1e-3);

    EXPECT_EQ(shape.minRadius, 0.007);
    EXPECT_EQ(shape.maxRadius, 0.010);
    // The end spheres reach 0.016 + 0.008 from the centroid.
    EXPECT_NEAR(shape.boundingRadius, 0.024, 1e-3 * shape.maxRadius);
    Real reach = 0.0;
    for (const Sphere& s : shape.spheres)
        reach = std::max(reach, s.centre.norm() + s.radius);
    EXPECT_EQ(shape.boundingRadius, reach);
}

TEST(ClumpTemplate, SingleSphereTemplateIsCentredAndExact) {
    const Sphere s{Vec3(0.5, -0.2, 0.1), 0.02};
    const TemplateFit fit = makeClumpTemplate(std::span(&s, 1));
    EXPECT_EQ(fit.centroid, s.centre);
    EXPECT_TRUE(fit.bodyToInput.isApprox(Quat::Identity(), 1e-15));
    ASSERT_EQ(fit.shape.spheres.size(), 1u);
    EXPECT_EQ(fit.shape.spheres[0].centre, Vec3::Zero());
    const Real volume = 4.0 / 3.0 * std::numbers::pi * std::pow(0.02, 3);
    EXPECT_DOUBLE_EQ(fit.shape.volume, volume);
    EXPECT_DOUBLE_EQ(fit.shape.principalMomentsPerDensity[0], 0.4 * volume * 0.02 * 0.02);
    EXPECT_EQ(fit.shape.boundingRadius, 0.02);
}

TEST(ClumpTemplate, ScaledScalesLengthsVolumeAndInertia) {
    const ClumpTemplate shape = makeClumpTemplate(toWorld(symmetricClump())).shape;
    const Real s = 1.7;
    const ClumpTemplate big = scaled(shape, s);
    ASSERT_EQ(big.spheres.size(), shape.spheres.size());
    for (std::size_t i = 0; i < shape.spheres.size(); ++i) {
        EXPECT_TRUE(big.spheres[i].centre.isApprox(s * shape.spheres[i].centre, 1e-15));
        EXPECT_DOUBLE_EQ(big.spheres[i].radius, s * shape.spheres[i].radius);
    }
    EXPECT_DOUBLE_EQ(big.volume, std::pow(s, 3) * shape.volume);
    EXPECT_TRUE(big.principalMomentsPerDensity.isApprox(
        std::pow(s, 5) * shape.principalMomentsPerDensity, 1e-15));
    EXPECT_DOUBLE_EQ(big.boundingRadius, s * shape.boundingRadius);
    EXPECT_DOUBLE_EQ(big.minRadius, s * shape.minRadius);
    EXPECT_DOUBLE_EQ(big.maxRadius, s * shape.maxRadius);

    // The same as building the template from the scaled spheres, to voxel accuracy.
    std::vector<Sphere> scaledInput = symmetricClump();
    for (Sphere& member : scaledInput)
        member = {s * member.centre, s * member.radius};
    const ClumpTemplate rebuilt = makeClumpTemplate(scaledInput).shape;
    EXPECT_NEAR(rebuilt.volume / big.volume, 1.0, 1e-3);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(rebuilt.principalMomentsPerDensity[c] / big.principalMomentsPerDensity[c], 1.0,
                    1e-3);
    }
}

TEST(ClumpTemplate, RejectsBadInput) {
    const ClumpTemplate shape = makeClumpTemplate(symmetricClump()).shape;
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
    const Real inf = std::numeric_limits<Real>::infinity();
    EXPECT_THROW(scaled(shape, 0.0), InputError);
    EXPECT_THROW(scaled(shape, -1.0), InputError);
    EXPECT_THROW(scaled(shape, nan), InputError);
    EXPECT_THROW(scaled(shape, inf), InputError);
    EXPECT_THROW(makeClumpTemplate(std::vector<Sphere>{}), InputError);
    EXPECT_THROW(makeClumpTemplate(std::vector<Sphere>{{Vec3::Zero(), -0.01}}), InputError);
}

} // namespace clump_template_test
} // namespace abrade
