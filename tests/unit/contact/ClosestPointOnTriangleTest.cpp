#include "abrade/contact/ClosestPointOnTriangle.hpp"

#include "MeshFixtures.hpp"
#include "abrade/contact/SphereMeshContacts.hpp"
#include "abrade/shape/TriangleMesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <random>

namespace abrade {
namespace closest_point_on_triangle_test {

struct Triangle {
    Vec3 a, b, c;
    const Vec3& corner(int k) const { return k == 0 ? a : (k == 1 ? b : c); }
    Real longestEdge() const { return std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}); }
};

// Eight machine epsilons: a roundoff allowance.
constexpr Real kEps8 = 8 * std::numeric_limits<Real>::epsilon();

// Thin shapes: width of a needle, and height of a cap, relative to its length 1.5.
constexpr std::array<Real, 6> kThinness{1.0, 1e-4, 1e-4, 1e-8, 1e-7, 1e-10};

// Random triangles of six shapes: generic; needles 1e-4 and 1e-8 wide; caps (largest angle
// near 180°) 1e-4, 1e-7 and 1e-10 high, the last below the sliver threshold. Each is placed
// and turned at random.
Triangle randomTriangle(std::mt19937_64& rng, int shape) {
    std::uniform_real_distribution<Real> u(-1, 1);
    const Vec3 origin(u(rng), u(rng), u(rng));
    const Mat3 rot =
        Eigen::Quaternion<Real>(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Real thin = kThinness[static_cast<std::size_t>(shape)];
    std::array<Vec3, 3> local;
    if (shape == 0) {
        local = {Vec3(u(rng), u(rng), 0), Vec3(u(rng), u(rng), 0), Vec3(u(rng), u(rng), 0)};
    } else if (shape == 1 || shape == 3) {
        local = {Vec3(0, 0, 0), Vec3(1.5, 0, 0), Vec3(1.5 + thin * u(rng), thin, 0)};
    } else {
        local = {Vec3(0, 0, 0), Vec3(1.5, 0, 0), Vec3(0.75 + 0.5 * u(rng), thin, 0)};
    }
    return {origin + rot * local[0], origin + rot * local[1], origin + rot * local[2]};
}

// The distance from p to the nearest of the points i/n a + j/n b + (n − i − j)/n c. Every
// point of the triangle is within longestEdge / n of one of them.
Real sampledDistance(const Vec3& p, const Triangle& tri, int n) {
    Real best = std::numeric_limits<Real>::infinity();
    for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
            const Real wa = Real(i) / n, wb = Real(j) / n;
            const Vec3 q = wa * tri.a + wb * tri.b + (1 - wa - wb) * tri.c;
            best = std::min(best, (p - q).squaredNorm());
        }
    }
    return std::sqrt(best);
}

// Checks that the region agrees with the barycentric coordinates and with the Voronoi
// conditions of that region (p − point perpendicular to the feature, and outside the
// neighbouring regions), within a roundoff tolerance `tol` on dot products of lengths.
// The coordinates must rebuild the point within `rebuildTol`. For a sliver (answered from its
// edges) the "outside the face" condition holds only within its height, and its inward
// direction is not even well defined, so it is not checked.
void expectRegionConsistent(const Vec3& p, const Triangle& tri, const TriangleClosestPoint& cp,
                            Real tol, Real rebuildTol, bool sliver) {
    const Vec3& w = cp.barycentric;
    EXPECT_GE(w.minCoeff(), 0.0);
    EXPECT_NEAR(w.sum(), 1.0, 1e-14);
    const Vec3 rebuilt = w[0] * tri.a + w[1] * tri.b + w[2] * tri.c;
    EXPECT_LT((rebuilt - cp.point).norm(), rebuildTol);
    const Vec3 gap = p - cp.point;
    const int k = regionIndex(cp.region);
    const Vec3& v0 = tri.corner(k);
    const Vec3& v1 = tri.corner((k + 1) % 3);
    const Vec3& v2 = tri.corner((k + 2) % 3);
    if (cp.region == TriangleRegion::Face) {
        const Vec3 n = triangleCross(tri.a, tri.b, tri.c).normalized();
        EXPECT_LT(gap.cross(n).norm(), tol);
    } else if (isEdgeRegion(cp.region)) {
        EXPECT_EQ(w[(k + 2) % 3], 0.0);
        EXPECT_GT(w[k], 0.0);
        EXPECT_GT(w[(k + 1) % 3], 0.0);
        const Vec3 edge = (v1 - v0).normalized();
        EXPECT_LT(std::abs(gap.dot(edge)), tol);
        // Not over the face: no component towards the opposite corner, away from the edge.
        const Vec3 across = v2 - v0;
        const Vec3 inward = (across - across.dot(edge) * edge).normalized();
        if (!sliver) {
            EXPECT_LT(gap.dot(inward), tol);
        }
    } else {
        EXPECT_EQ(w[k], 1.0);
        EXPECT_EQ(cp.point, v0);
        EXPECT_LT(gap.dot((v1 - v0).normalized()), tol);
        EXPECT_LT(gap.dot((v2 - v0).normalized()), tol);
    }
}

TEST(ClosestPointOnTriangle, MatchesDenseSamplingForRandomPoints) {
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<Real> u(-1, 1);
    constexpr int kSamples = 300;
    int regionCount[7] = {};
    Real worstExcess = 0;
    for (int trial = 0; trial < 120; ++trial) {
        const int shape = trial % 6;
        const Triangle tri = randomTriangle(rng, shape);
        const Real size = tri.longestEdge();
        // The sliver is answered from its edges: its distance may exceed the exact one by its
        // height, the documented bound of that approximation.
        const bool sliver = shape == 5;
        const Real slack = sliver ? 2 * kThinness[5] * size : 0;
        // Face results are conditioned by the smallest height h of the triangle: a roundoff
        // of ε (|p| + size) in the edge vectors tilts the normal by ε (|p| + size) / h, and
        // moves the distance and the point rebuilt from the barycentric coordinates by up to
        // ε (|p| + size) size / h (the documented accuracy).
        const Real minHeight = triangleCross(tri.a, tri.b, tri.c).norm() / size;
        const Vec3 centroid = (tri.a + tri.b + tri.c) / 3;
        const Real samplingError = size / kSamples;
        const Vec3 normal = triangleCross(tri.a, tri.b, tri.c).normalized();
        for (int q = 0; q < 20; ++q) {
            // Half the points anywhere around the triangle, half right over its face (which
            // a thin triangle would otherwise almost never see).
            Vec3 p = centroid + 1.5 * size * Vec3(u(rng), u(rng), u(rng));
            if (q % 2 == 1) {
                const Real wa = 0.5 * (1 + u(rng)), wb = 0.5 * (1 + u(rng)) * (1 - wa);
                p = wa * tri.a + wb * tri.b + (1 - wa - wb) * tri.c + size * u(rng) * normal;
            }
            const TriangleClosestPoint cp = closestPointOnTriangle(p, tri.a, tri.b, tri.c);
            const Real dist = (p - cp.point).norm();
            const Real sampled = sampledDistance(p, tri, kSamples);
            // No sample is closer than the closest point, up to the documented accuracy; the
            // nearest sample is at most the sampling error farther.
            const Real scale = p.norm() + size;
            const Real conditioning = kEps8 * scale * size / minHeight;
            EXPECT_GE(sampled, dist - conditioning - slack) << "shape " << shape;
            EXPECT_LE(sampled, dist + samplingError);
            worstExcess = std::max(worstExcess, (sampled - dist) / samplingError);
            const Real rebuildTol = 1e-12 * size + conditioning;
            expectRegionConsistent(p, tri, cp, 1e-12 * (size + dist), rebuildTol, sliver);
            ++regionCount[static_cast<int>(cp.region)];
        }
    }
    // Every region was exercised.
    for (int r = 0; r < 7; ++r)
        EXPECT_GT(regionCount[r], 0) << "region " << r;
    std::printf("closest point: worst (sampled - exact) = %.3f of the sampling error\n",
                worstExcess);
}

TEST(ClosestPointOnTriangle, PointsInThePlaneAndOnTheBoundary) {
    const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 1, 0);
    struct Case {
        Vec3 p;
        TriangleRegion region;
        Vec3 point;
    };
    const Case cases[] = {
        {Vec3(0.5, 0.25, 0), TriangleRegion::Face, Vec3(0.5, 0.25, 0)},
        {Vec3(0.5, 0.25, -3), TriangleRegion::Face, Vec3(0.5, 0.25, 0)},
        {Vec3(1, -1, 0.5), TriangleRegion::Edge0, Vec3(1, 0, 0)},
        {Vec3(1.5, 1, 0), TriangleRegion::Edge1, Vec3(1.2, 0.4, 0)},
        {Vec3(-2, 0.5, 1), TriangleRegion::Edge2, Vec3(0, 0.5, 0)},
        {Vec3(-1, -1, 0), TriangleRegion::Vertex0, a},
        {Vec3(3, -0.1, 0), TriangleRegion::Vertex1, b},
        {Vec3(-0.1, 2, 0), TriangleRegion::Vertex2, c},
    };
    for (const Case& k : cases) {
        const TriangleClosestPoint cp = closestPointOnTriangle(k.p, a, b, c);
        EXPECT_EQ(cp.region, k.region) << k.p.transpose();
        EXPECT_LT((cp.point - k.point).norm(), 1e-15) << k.p.transpose();
    }
    // On a vertex or an edge, the distance is zero whatever the region reported.
    for (const Vec3& p : {a, b, c, Vec3(1, 0, 0), Vec3(1, 0.5, 0)}) {
        const TriangleClosestPoint cp = closestPointOnTriangle(p, a, b, c);
        EXPECT_LT((cp.point - p).norm(), 1e-15);
    }
}

TEST(ClosestPointOnTriangle, DegenerateTrianglesFallBackToTheirEdges) {
    // Collinear corners: the closest point of the segment [a, c].
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
    const TriangleClosestPoint cp = closestPointOnTriangle(Vec3(0.5, 1, 0), a, b, c);
    EXPECT_LT((cp.point - Vec3(0.5, 0, 0)).norm(), 1e-15);
    EXPECT_TRUE(isEdgeRegion(cp.region));
    const TriangleClosestPoint end = closestPointOnTriangle(Vec3(3, 1, 0), a, b, c);
    EXPECT_EQ(end.point, c);
    EXPECT_EQ(end.region, TriangleRegion::Vertex2);
    // All three corners at one point.
    const TriangleClosestPoint dot = closestPointOnTriangle(Vec3(1, 2, 3), a, a, a);
    EXPECT_EQ(dot.point, a);
    EXPECT_TRUE(isVertexRegion(dot.region));
    // A sliver of height 1e-12 over a base of 2 (below the 1e-8 sine): answered from its
    // edges, within its height of the exact closest point (0.3, 0.3e-12, 0) ... (0.3, 0, 0).
    const Vec3 s(1, 1e-12, 0);
    const TriangleClosestPoint sl = closestPointOnTriangle(Vec3(0.3, 0, 5), a, c, s);
    EXPECT_LT((sl.point - Vec3(0.3, 0, 0)).norm(), 1e-12);
}

// The cheap plane test of the sphere–mesh narrow phase may reject a triangle only when the
// closest point finds it out of reach too (sphereMeshContacts drops it either way), and it
// must reject the clear cases or it saves nothing. Spheres whose radius is the plane distance
// of their centre times 1 ± 1e-12 ... 1 ± 1e-2, over the six shapes (slivers included), with
// the centre above the face, beside an edge or beyond a corner.
TEST(SphereBeyondTrianglePlane, RejectsOnlyTrianglesTheClosestPointFindsOutOfReach) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<Real> u(-1, 1);
    constexpr std::array<Real, 5> kRelative{1e-12, 1e-9, 1e-6, 1e-4, 1e-2};
    int rejected = 0, clear = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const int shape = trial % 6;
        const Triangle tri = randomTriangle(rng, shape);
        const Vec3 n = triangleCross(tri.a, tri.b, tri.c).normalized();
        // A point of the triangle's plane around it (barycentric weights in [-0.5, 1.5]),
        // lifted off the plane.
        const Real wa = 0.5 + u(rng), wb = 0.5 + u(rng);
        const Vec3 inPlane = wa * tri.a + wb * tri.b + (1 - wa - wb) * tri.c;
        const Real height = 0.01 + 0.2 * std::abs(u(rng));
        const Vec3 centre = inPlane + (u(rng) < 0 ? -height : height) * n;
        const Real planeDistance = std::abs(n.dot(centre - tri.a));
        const TriangleClosestPoint cp = closestPointOnTriangle(centre, tri.a, tri.b, tri.c);
        const Vec3 ab = tri.b - tri.a, ac = tri.c - tri.a;
        const bool wellShaped = ab.cross(ac).norm() > 0.01 * ab.norm() * ac.norm();
        for (const Real relative : kRelative)
            for (const Real sign : {-1.0, 1.0}) {
                const Real radius = planeDistance * (1 + sign * relative);
                const bool reject = sphereBeyondTrianglePlane(centre, radius, tri.a,
                                                              triangleShape(tri.a, tri.b, tri.c));
                if (reject) {
                    ++rejected;
                    EXPECT_GE((centre - cp.point).squaredNorm(), radius * radius)
                        << "trial " << trial << " shape " << shape << " relative " << relative;
                }
                // Clear of the plane by far more than the test's margin (a millionth of the
                // distances, here at most about 1e-5 m against 1e-4 m) on a generic triangle
                // that is no sliver: the test must reject.
                if (shape == 0 && wellShaped && sign < 0 && relative == 1e-2) {
                    ++clear;
                    EXPECT_TRUE(reject) << "trial " << trial;
                }
            }
    }
    EXPECT_GT(clear, 2000);
    EXPECT_GT(rejected, clear);
}

} // namespace closest_point_on_triangle_test
} // namespace abrade
