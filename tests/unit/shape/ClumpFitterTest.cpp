#include "abrade/shape/ClumpFitter.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/shape/MeshSolid.hpp"

#include "SolidFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace abrade {
namespace clump_fitter_test {

using namespace abrade::test;

constexpr Real kDegree = std::numbers::pi / 180;

/// Fits with `options`, prints the report (the figures quoted in docs/clump-generation.md)
/// and records it in the test XML.
ClumpFit fitAndPrint(const std::string& name, const TriangleMesh& mesh,
                     const ClumpFitOptions& options = {}) {
    const ClosedSolid solid = checkClosedSolid(mesh, name);
    const auto start = std::chrono::steady_clock::now();
    ClumpFit fit = fitClump(solid.mesh, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const ClumpFitReport& r = fit.report;
    std::printf("[%s] %zu mesh vertices -> %d refined, %d spheres, volume ratio %.4f (before "
                "the match %.4f, radius offset %.4f d), surface distance mean %.4f d, max %.4f d, "
                "centroid offset %.4f d, moments ratio %.4f %.4f %.4f, axis angles %.2f %.2f "
                "%.2f deg, %.3f s\n",
                name.c_str(), mesh.vertices.size(), r.vertexCount, r.sphereCount, r.volumeRatio,
                r.unmatchedVolumeRatio, r.radiusOffset, r.meanSurfaceDistance, r.maxSurfaceDistance,
                r.centroidOffset, r.clumpPrincipalMoments[0] / r.meshPrincipalMoments[0],
                r.clumpPrincipalMoments[1] / r.meshPrincipalMoments[1],
                r.clumpPrincipalMoments[2] / r.meshPrincipalMoments[2], r.axisAngles[0] / kDegree,
                r.axisAngles[1] / kDegree, r.axisAngles[2] / kDegree, seconds);
    ::testing::Test::RecordProperty("volumeRatio", std::to_string(r.volumeRatio));
    ::testing::Test::RecordProperty("maxSurfaceDistance", std::to_string(r.maxSurfaceDistance));
    ::testing::Test::RecordProperty("seconds", std::to_string(seconds));
    return fit;
}

void expectMomentsClose(const ClumpFitReport& r, Real tolerance) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(r.clumpPrincipalMoments[i] / r.meshPrincipalMoments[i], 1.0, tolerance)
            << "moment " << i;
    }
}

/// What every fit with the volume match must show: the volume within 3% (the match aims at
/// the voxel tolerance, 0.1%), a small common offset, the centroid in place.
void expectMatchedFit(const ClumpFitReport& r) {
    EXPECT_NEAR(r.volumeRatio, 1.0, 0.03);
    EXPECT_LT(std::abs(r.radiusOffset), 0.01);
    EXPECT_LT(r.centroidOffset, 0.01);
    expectMomentsClose(r, 0.03);
}

TEST(ClumpFitter, SphereMeshGivesTheSphereVolume) {
    const Real radius = 0.02;
    const ClumpFit fit = fitAndPrint("sphere", icosphere(radius, 3, Vec3(0.1, 0.2, -0.1)));
    const ClumpFitReport& r = fit.report;
    expectMatchedFit(r);
    EXPECT_NEAR(r.unmatchedVolumeRatio, 1.0, 0.03); // the fit alone, before the match
    EXPECT_GE(r.vertexCount, 20 * 200); // 642 vertices refined to at least 20 per sphere
    // The sphere's axes are not defined: the report says so instead of giving an angle.
    for (int i = 0; i < 3; ++i)
        EXPECT_TRUE(std::isnan(r.axisAngles[i]));
    EXPECT_LT(r.maxSurfaceDistance, 0.02);
}

TEST(ClumpFitter, CubeMeshIsRefinedAndFilled) {
    const Real side = 0.04;
    // 12 triangles and 8 vertices: the fit must refine it (to 6146 vertices).
    const TriangleMesh cube = subdividedBox(Vec3::Zero(), Vec3::Constant(side), 1);
    const ClumpFit fit = fitAndPrint("cube", cube);
    const ClumpFitReport& r = fit.report;
    expectMatchedFit(r);
    // Spheres inside a cube leave its edges and corners empty: 200 of them fall short by
    // about 5% (docs/clump-generation.md), which the volume match makes up.
    EXPECT_GT(r.unmatchedVolumeRatio, 0.93);
    EXPECT_LT(r.unmatchedVolumeRatio, 1.0);
    EXPECT_GT(r.radiusOffset, 0.0);
    EXPECT_GE(r.vertexCount, 20 * 200);
    EXPECT_EQ(r.sphereCount, 200);
    for (int i = 0; i < 3; ++i)
        EXPECT_TRUE(std::isnan(r.axisAngles[i])) << "a cube's inertia is isotropic";
    const Real particleSize = std::cbrt(6 * side * side * side / std::numbers::pi);
    EXPECT_NEAR(r.particleSize / particleSize, 1.0, 1e-12);
    EXPECT_LT(r.maxSurfaceDistance, 0.1);
}

TEST(ClumpFitter, EllipsoidMeshKeepsVolumeAndPrincipalAxes) {
    const Mat3 rotation = tiltedRotation();
    const TriangleMesh mesh = ellipsoid(Vec3(0.03, 0.02, 0.014), 3, rotation, Vec3(1, 2, 3));
    const ClumpFit fit = fitAndPrint("ellipsoid", mesh);
    const ClumpFitReport& r = fit.report;
    expectMatchedFit(r);
    EXPECT_NEAR(r.unmatchedVolumeRatio, 1.0, 0.03);
    for (int i = 0; i < 3; ++i) {
        ASSERT_FALSE(std::isnan(r.axisAngles[i]));
        EXPECT_LT(r.axisAngles[i], 3 * kDegree) << "axis " << i;
    }
    // The mesh's long axis is the rotated x axis.
    const Mat3 axes = fit.clump.bodyToInput.toRotationMatrix();
    EXPECT_GT(std::abs(axes.col(0).dot(rotation.col(0))), std::cos(3 * kDegree));
    EXPECT_LT(r.maxSurfaceDistance, 0.02);
}

TEST(ClumpFitter, BoxMeshKeepsVolumeAndPrincipalAxes) {
    const Mat3 rotation = tiltedRotation();
    const TriangleMesh box =
        moved(subdividedBox(Vec3::Zero(), Vec3(0.05, 0.035, 0.025), 2), rotation, Vec3(0, 0, 1));
    const ClumpFit fit = fitAndPrint("box", box);
    const ClumpFitReport& r = fit.report;
    expectMatchedFit(r);
    EXPECT_GT(r.unmatchedVolumeRatio, 0.93);
    for (int i = 0; i < 3; ++i)
        EXPECT_LT(r.axisAngles[i], 3 * kDegree) << "axis " << i;
}

TEST(ClumpFitter, RoughStoneOfAFewThousandVertices) {
    // A ballast-like stone: 2562 vertices, the size of a coarse scan.
    const TriangleMesh stone = roughStone(Vec3(0.03, 0.022, 0.016), 4, 0.15, 7);
    const ClumpFit fit = fitAndPrint("stone", stone);
    const ClumpFitReport& r = fit.report;
    expectMatchedFit(r);
    EXPECT_NEAR(r.unmatchedVolumeRatio, 1.0, 0.03);
    for (int i = 0; i < 3; ++i) {
        if (!std::isnan(r.axisAngles[i])) {
            EXPECT_LT(r.axisAngles[i], 3 * kDegree) << "axis " << i;
        }
    }
}

TEST(ClumpFitter, WithoutTheVolumeMatchTheRadiiAreTheTangentSpheres) {
    const TriangleMesh box = subdividedBox(Vec3::Zero(), Vec3(0.05, 0.035, 0.025), 2);
    ClumpFitOptions raw;
    raw.matchVolume = false;
    const ClumpFit unmatched = fitClump(box, raw);
    const ClumpFit matched = fitClump(box);
    EXPECT_EQ(unmatched.report.radiusOffset, 0.0);
    EXPECT_EQ(unmatched.report.volumeRatio, unmatched.report.unmatchedVolumeRatio);
    EXPECT_NEAR(matched.report.unmatchedVolumeRatio, unmatched.report.volumeRatio, 1e-12);
    // Same spheres, every radius moved by the one offset.
    ASSERT_EQ(matched.clump.shape.spheres.size(), unmatched.clump.shape.spheres.size());
    const Real delta = matched.report.radiusOffset * matched.report.particleSize;
    std::vector<Real> a, b;
    for (const Sphere& s : matched.clump.shape.spheres)
        a.push_back(s.radius);
    for (const Sphere& s : unmatched.clump.shape.spheres)
        b.push_back(s.radius + delta);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_NEAR(a[i], b[i], 1e-12 * matched.report.particleSize);
}

TEST(ClumpFitter, GreatestGainOrderBeatsTheShuffledOrder) {
    // Compared before the volume match, on an angular and a smooth shape.
    ClumpFitOptions gainOptions;
    gainOptions.matchVolume = false;
    const TriangleMesh box = subdividedBox(Vec3::Zero(), Vec3(0.05, 0.035, 0.025), 2);
    const TriangleMesh egg = ellipsoid(Vec3(0.03, 0.02, 0.014), 3);
    for (const auto& [name, mesh] : {std::pair{"box", &box}, std::pair{"ellipsoid", &egg}}) {
        const ClumpFit gain = fitAndPrint(std::string(name) + " greatest gain", *mesh, gainOptions);
        for (const std::uint64_t seed : {1u, 2u}) {
            ClumpFitOptions shuffled = gainOptions;
            shuffled.order = VertexOrder::Shuffled;
            shuffled.seed = seed;
            const ClumpFit paper = fitAndPrint(
                std::string(name) + " shuffled seed " + std::to_string(seed), *mesh, shuffled);
            EXPECT_LT(1 - gain.report.volumeRatio, 1 - paper.report.volumeRatio) << name << seed;
            EXPECT_LT(gain.report.maxSurfaceDistance, paper.report.maxSurfaceDistance)
                << name << seed;
        }
    }
}

TEST(ClumpFitter, IsDeterministic) {
    const TriangleMesh mesh = ellipsoid(Vec3(0.03, 0.02, 0.014), 2);
    ClumpFitOptions options;
    options.targetSpheres = 50;
    const ClumpFit a = fitClump(mesh, options);
    const ClumpFit b = fitClump(mesh, options);
    ASSERT_EQ(a.clump.shape.spheres.size(), b.clump.shape.spheres.size());
    for (std::size_t i = 0; i < a.clump.shape.spheres.size(); ++i) {
        EXPECT_EQ(a.clump.shape.spheres[i].centre, b.clump.shape.spheres[i].centre);
        EXPECT_EQ(a.clump.shape.spheres[i].radius, b.clump.shape.spheres[i].radius);
    }
    EXPECT_LE(a.report.sphereCount, 50);
}

TEST(ClumpFitter, SpheresStayInsideTheMeshUpToTheVertexSpacing) {
    const Real radius = 0.02;
    const TriangleMesh mesh = icosphere(radius, 3);
    ClumpFitOptions options;
    options.targetSpheres = 30;
    const ClumpFit fit = fitClump(mesh, options);
    // Every sphere's centre is inside the sphere mesh and its surface reaches at most a little
    // beyond it (a sphere tangent at a vertex can bulge between vertices).
    for (const Sphere& s : fit.clump.shape.spheres) {
        const Vec3 inMesh = fit.clump.centroid + fit.clump.bodyToInput * s.centre;
        EXPECT_LT(inMesh.norm(), radius);
        EXPECT_LT(inMesh.norm() + s.radius, 1.01 * radius);
    }
}

TEST(ClumpFitter, OptionsOutOfRangeAreInputErrors) {
    const TriangleMesh mesh = icosphere(1.0, 1);
    ClumpFitOptions zero;
    zero.targetSpheres = 0;
    EXPECT_THROW(fitClump(mesh, zero), InputError);
    ClumpFitOptions radius;
    radius.minRadius = 0.5;
    EXPECT_THROW(fitClump(mesh, radius), InputError);
    ClumpFitOptions skip;
    skip.skipDistance = -0.1;
    EXPECT_THROW(fitClump(mesh, skip), InputError);
    ClumpFitOptions huge;
    huge.targetSpheres = 1'000'000;
    EXPECT_THROW(fitClump(mesh, huge), InputError);
}

} // namespace clump_fitter_test
} // namespace abrade
