// Sphere against bent surfaces: a convex ridge and a box (one contact on the nearest edge or
// vertex, checked against the exact distance), concave corners (one contact per face), and
// the properties of the output (order, appending, a centre on the surface).

#include "abrade/contact/SphereMeshContacts.hpp"

#include "MeshFixtures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>
#include <random>

namespace abrade {
namespace sphere_mesh_contacts_shape_test {

constexpr Real kCell = 0.1;
constexpr Real kRoundoff = 64 * std::numeric_limits<Real>::epsilon();

std::int32_t edgeId(const MeshTopology& topology, std::int32_t v0, std::int32_t v1) {
    for (std::int32_t e = 0; e < topology.edgeCount(); ++e) {
        if (topology.edgeVertices(e)[0] == std::min(v0, v1) &&
            topology.edgeVertices(e)[1] == std::max(v0, v1))
            return e;
    }
    return MeshTopology::kNone;
}

// The exact closest point of the box [0, 1]³ to an outside point, in box coordinates, and
// the feature it is on (how many coordinates were clamped).
struct BoxPoint {
    Vec3 point;
    MeshFeature feature;
};
BoxPoint exactBoxPoint(const Vec3& x) {
    const Vec3 p = x.cwiseMax(0.0).cwiseMin(1.0);
    const int clamped = (p.array() != x.array()).count();
    return {p, clamped == 1 ? MeshFeature::Face
                            : (clamped == 2 ? MeshFeature::Edge : MeshFeature::Vertex)};
}

TEST(SphereMeshContactsShape, SlidingOverAConvexRidgeFollowsTheExactDistance) {
    // A roof of two planes at ±20° meeting on the y axis, turned into a generic position.
    // A centre moving on a horizontal line at height H over the ridge is at distance
    // sqrt(x² + H²) from the ridge line while |x| ≤ H tan α, and |x| sin α + H cos α from
    // the nearer plane beyond: one contact all along, continuous in overlap and normal.
    const Real alpha = 20 * std::numbers::pi / 180;
    const Mat3 rot = test::genericRotation();
    const Vec3 shift(0.2, 0.4, -0.3);
    const TriangleMesh mesh = test::transformed(
        test::gridMesh(-10, 10, 0, 10, kCell,
                       [alpha](Real u, Real v) {
                           return Vec3(u * std::cos(alpha), v, -std::abs(u) * std::sin(alpha));
                       }),
        rot, shift);
    const MeshTopology topology(mesh);
    const Real r = 0.3, height = 0.2;
    const Real band = height * std::tan(alpha);
    constexpr int kSteps = 6000;
    const Real step = 0.6 / kSteps;
    int faceSteps = 0, edgeSteps = 0;
    Real worstOverlap = 0, worstNormal = 0;
    Real previousOverlap = 0;
    Vec3 previousNormal = Vec3::Zero();
    for (int i = 0; i <= kSteps; ++i) {
        const Real x = -0.3 + i * step;
        const Vec3 local(x, 0.53, height); // between ridge vertices
        const bool onRidge = std::abs(x) <= band;
        const Real dist = onRidge ? std::hypot(x, height)
                                  : std::abs(x) * std::sin(alpha) + height * std::cos(alpha);
        const Vec3 normalLocal = onRidge
                                     ? Vec3(x, 0, height) / dist
                                     : Vec3(std::copysign(std::sin(alpha), x), 0, std::cos(alpha));
        const auto contacts = test::contactsWithAll(mesh, topology, rot * local + shift, r);
        ASSERT_EQ(contacts.size(), 1u) << "x = " << x;
        const MeshContact& c = contacts[0];
        worstOverlap = std::max(worstOverlap, std::abs(c.overlap - (r - dist)) / (r - dist));
        worstNormal = std::max(worstNormal, (c.normal - rot * normalLocal).norm());
        EXPECT_EQ(c.feature, onRidge ? MeshFeature::Edge : MeshFeature::Face) << "x = " << x;
        (c.feature == MeshFeature::Edge ? edgeSteps : faceSteps) += 1;
        if (i > 0) {
            // Lipschitz bounds of the exact functions: |Δδ| ≤ |Δx|, |Δn| ≤ |Δx| / dist.
            EXPECT_LE(std::abs(c.overlap - previousOverlap), step * (1 + 1e-9));
            EXPECT_LE((c.normal - previousNormal).norm(), step / height * (1 + 1e-9));
        }
        previousOverlap = c.overlap;
        previousNormal = c.normal;
    }
    EXPECT_LE(worstOverlap, 1e-12);
    EXPECT_LE(worstNormal, 1e-12);
    // The edge region is |x| ≤ H tan α: 2 · 0.0728 / 0.6 of the steps.
    EXPECT_NEAR(edgeSteps, 2 * band / step, 2);
    std::printf("ridge: %d edge and %d face steps, worst overlap error %.2e, normal %.2e\n",
                edgeSteps, faceSteps, worstOverlap, worstNormal);
}

TEST(SphereMeshContactsShape, ConvexBoxEdgeAndCornerGiveOneContact) {
    const TriangleMesh mesh = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const MeshTopology topology(mesh);
    const Real r = 0.3, dist = 0.2;
    // Over the edge x = z = 1 (corners 5 = (1,0,1) and 7 = (1,1,1)), on the bisector and off.
    for (const Vec3& dir : {Vec3(1, 0, 1).normalized(), Vec3(0.3, 0, 1).normalized()}) {
        const auto contacts =
            test::contactsWithAll(mesh, topology, Vec3(1, 0.4, 1) + dist * dir, r);
        ASSERT_EQ(contacts.size(), 1u);
        EXPECT_EQ(contacts[0].feature, MeshFeature::Edge);
        EXPECT_EQ(contacts[0].featureIndex, edgeId(topology, 5, 7));
        EXPECT_LE((contacts[0].normal - dir).norm(), kRoundoff);
        EXPECT_NEAR(contacts[0].overlap, r - dist, kRoundoff);
        EXPECT_LE((contacts[0].point - Vec3(1, 0.4, 1)).norm(), kRoundoff);
    }
    // Near the corner (1, 1, 1) = vertex 7, along the diagonal and off it.
    for (const Vec3& dir : {Vec3(1, 1, 1).normalized(), Vec3(1, 2, 3).normalized()}) {
        const auto contacts = test::contactsWithAll(mesh, topology, Vec3(1, 1, 1) + dist * dir, r);
        ASSERT_EQ(contacts.size(), 1u);
        EXPECT_EQ(contacts[0].feature, MeshFeature::Vertex);
        EXPECT_EQ(contacts[0].featureIndex, 7);
        EXPECT_LE((contacts[0].normal - dir).norm(), kRoundoff);
        EXPECT_NEAR(contacts[0].overlap, r - dist, kRoundoff);
    }
}

TEST(SphereMeshContactsShape, RandomPointsAroundATurnedBoxMatchTheExactDistance) {
    const Mat3 rot = test::genericRotation();
    const Vec3 shift(-0.6, 0.25, 0.9);
    const TriangleMesh mesh =
        test::transformed(test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1)), rot, shift);
    const MeshTopology topology(mesh);
    const Real r = 0.3;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<Real> u(-r, 1 + r);
    int tested = 0;
    int byFeature[3] = {};
    Real worstOverlap = 0, worstNormal = 0;
    while (tested < 4000) {
        const Vec3 local(u(rng), u(rng), u(rng));
        const bool inside = (local.array() >= 0).all() && (local.array() <= 1).all();
        const BoxPoint exact = exactBoxPoint(local);
        const Real dist = (local - exact.point).norm();
        // Outside the box and within reach, with an overlap and a distance of at least 1e-3.
        if (inside || dist > r - 1e-3 || dist < 1e-3) continue;
        const auto contacts = test::contactsWithAll(mesh, topology, rot * local + shift, r);
        ASSERT_EQ(contacts.size(), 1u) << local.transpose();
        const MeshContact& c = contacts[0];
        EXPECT_EQ(c.feature, exact.feature) << local.transpose();
        worstOverlap = std::max(worstOverlap, std::abs(c.overlap - (r - dist)) / (r - dist));
        worstNormal = std::max(worstNormal, (c.normal - rot * (local - exact.point) / dist).norm());
        ++byFeature[static_cast<int>(exact.feature)];
        ++tested;
    }
    EXPECT_LE(worstOverlap, 1e-12);
    EXPECT_LE(worstNormal, 1e-12);
    std::printf("box: %d face, %d edge, %d vertex contacts; worst overlap error %.2e, "
                "normal %.2e\n",
                byFeature[0], byFeature[1], byFeature[2], worstOverlap, worstNormal);
}

TEST(SphereMeshContactsShape, SlidingPastABoxCornerIsContinuous) {
    // Along a line over the edge x = z = 1 and on past the corner (1, 1, 1): edge, then
    // vertex, against the exact distance, with |Δδ| ≤ |Δs| at every step.
    const TriangleMesh mesh = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const MeshTopology topology(mesh);
    const Real r = 0.3;
    constexpr int kSteps = 4000;
    const Vec3 start(1.1, 0.6, 1.15), end(1.1, 1.3, 1.15);
    const Real step = (end - start).norm() / kSteps;
    Real previous = 0, worst = 0;
    int vertexSteps = 0;
    for (int i = 0; i <= kSteps; ++i) {
        const Vec3 centre = start + (end - start) * (Real(i) / kSteps);
        const BoxPoint exact = exactBoxPoint(centre);
        const Real dist = (centre - exact.point).norm();
        const auto contacts = test::contactsWithAll(mesh, topology, centre, r);
        if (dist >= r) {
            EXPECT_TRUE(contacts.empty());
            continue;
        }
        ASSERT_EQ(contacts.size(), 1u) << "step " << i;
        EXPECT_EQ(contacts[0].feature, exact.feature);
        worst = std::max(worst, std::abs(contacts[0].overlap - (r - dist)));
        if (i > 0 && previous > 0) {
            EXPECT_LE(std::abs(contacts[0].overlap - previous), step);
        }
        previous = contacts[0].overlap;
        vertexSteps += contacts[0].feature == MeshFeature::Vertex;
    }
    EXPECT_LE(worst, kRoundoff);
    EXPECT_GT(vertexSteps, 100);
}

TEST(SphereMeshContactsShape, ConcaveInnerCornerGivesOneContactPerFace) {
    // Floor z = 0 (x ≥ 0) and wall x = 0 (z ≥ 0), one connected mesh sharing the crease.
    const TriangleMesh mesh = test::gridMesh(-10, 10, 0, 10, kCell, [](Real u, Real v) {
        return u >= 0 ? Vec3(u, v, 0) : Vec3(0, v, -u);
    });
    const MeshTopology topology(mesh);
    const Real r = 0.3;
    // (h1, h2) = distances to the wall and the floor: the sphere short of the crease, and
    // reaching over it.
    for (const auto& [h1, h2] : {std::pair{0.25, 0.22}, {0.15, 0.2}}) {
        const auto contacts = test::contactsWithAll(mesh, topology, Vec3(h1, 0.5, h2), r);
        ASSERT_EQ(contacts.size(), 2u) << h1 << " " << h2;
        for (const MeshContact& c : contacts) {
            EXPECT_EQ(c.feature, MeshFeature::Face);
            const bool floor = c.normal.z() > 0.5;
            EXPECT_LE((c.normal - (floor ? Vec3::UnitZ() : Vec3::UnitX())).norm(), kRoundoff);
            EXPECT_NEAR(c.overlap, r - (floor ? h2 : h1), kRoundoff);
        }
        EXPECT_NE(contacts[0].normal.z() > 0.5, contacts[1].normal.z() > 0.5);
    }
}

TEST(SphereMeshContactsShape, InsideABoxCornerGivesThreeContacts) {
    const TriangleMesh mesh = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const MeshTopology topology(mesh);
    const auto contacts = test::contactsWithAll(mesh, topology, Vec3(0.2, 0.25, 0.15), 0.3);
    ASSERT_EQ(contacts.size(), 3u);
    Vec3 normalSum = Vec3::Zero();
    Real overlapSum = 0;
    for (const MeshContact& c : contacts) {
        EXPECT_EQ(c.feature, MeshFeature::Face);
        normalSum += c.normal;
        overlapSum += c.overlap;
    }
    EXPECT_LE((normalSum - Vec3(1, 1, 1)).norm(), kRoundoff);
    EXPECT_NEAR(overlapSum, 0.1 + 0.05 + 0.15, kRoundoff);
}

TEST(SphereMeshContactsShape, ShallowConcaveCreaseGivesTwoContactsOnlyOverBothFaces) {
    // Face 1 is z = 0 for x ≥ 0; face 2 rises at θ = 5° for x < 0. A centre at height H
    // projects into both faces for 0 ≤ x ≤ H tan θ: there both are local minima (the
    // documented behaviour of the rule at a concave crease), elsewhere only one is.
    const Real theta = 5 * std::numbers::pi / 180;
    const TriangleMesh mesh = test::gridMesh(-10, 10, 0, 10, kCell, [theta](Real u, Real v) {
        return u >= 0 ? Vec3(u, v, 0) : Vec3(u * std::cos(theta), v, -u * std::sin(theta));
    });
    const MeshTopology topology(mesh);
    const Real r = 0.3, height = 0.2;
    const Real band = height * std::tan(theta);
    const Vec3 n2(std::sin(theta), 0, std::cos(theta));
    auto overlap2 = [&](Real x) { return r - (x * std::sin(theta) + height * std::cos(theta)); };
    const auto both = test::contactsWithAll(mesh, topology, Vec3(0.5 * band, 0.5, height), r);
    ASSERT_EQ(both.size(), 2u);
    for (const MeshContact& c : both) {
        const bool first = c.normal.z() == 1.0;
        EXPECT_LE((c.normal - (first ? Vec3::UnitZ() : n2)).norm(), kRoundoff);
        EXPECT_NEAR(c.overlap, first ? r - height : overlap2(0.5 * band), kRoundoff);
    }
    const auto over1 = test::contactsWithAll(mesh, topology, Vec3(1.5 * band, 0.5, height), r);
    ASSERT_EQ(over1.size(), 1u);
    EXPECT_NEAR(over1[0].overlap, r - height, kRoundoff);
    const auto over2 = test::contactsWithAll(mesh, topology, Vec3(-0.5 * band, 0.5, height), r);
    ASSERT_EQ(over2.size(), 1u);
    EXPECT_NEAR(over2[0].overlap, overlap2(-0.5 * band), kRoundoff);
}

TEST(SphereMeshContactsShape, VertexAtANearlyStraightCornerIsNotCountedTwice) {
    // Vertex 0 at the origin; triangle 0 has a corner of 180° − 1e-5 rad there, three more
    // triangles close the fan below. A centre 0.1 above (0, 1e-6) is over triangle 0's face.
    // Its direction leans 1e-5 along +y, which is within the tolerance of perpendicular to
    // both corner edges (1e-5 · sin 1e-5 = 1e-10), so only the face test of the vertex rule
    // tells that the vertex is not a second minimum, 1e-6 from the face one.
    const Real dphi = 1e-5;
    TriangleMesh mesh;
    mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-std::cos(dphi), std::sin(dphi), 0),
                     Vec3(-1, -1, 0), Vec3(1, -1, 0)};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
    const MeshTopology topology(mesh);
    const auto contacts = test::contactsWithAll(mesh, topology, Vec3(0, 1e-6, 0.1), 0.2);
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_EQ(contacts[0].feature, MeshFeature::Face);
    EXPECT_EQ(contacts[0].featureIndex, 0);
    EXPECT_NEAR(contacts[0].overlap, 0.1, kRoundoff);
}

TEST(SphereMeshContactsShape, ResultIgnoresCandidateOrderAndRepeats) {
    const TriangleMesh flat =
        test::transformed(test::ringPatch(kCell, 3), test::genericRotation(), Vec3(0.1, 0.2, 0.3));
    const TriangleMesh box = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const Vec3 n = test::genericRotation() * Vec3::UnitZ();
    std::mt19937_64 rng(11);
    // Over the valence-20 vertex (many reports merged into one), and in a box corner.
    const std::pair<const TriangleMesh*, Vec3> cases[] = {{&flat, flat.vertices[0] + 0.2 * n},
                                                          {&box, Vec3(0.2, 0.25, 0.15)}};
    for (const auto& [mesh, centre] : cases) {
        const MeshTopology topology(*mesh);
        const auto reference = test::contactsWithAll(*mesh, topology, centre, 0.3);
        for (int trial = 0; trial < 20; ++trial) {
            std::vector<std::int32_t> candidates = test::allTriangles(*mesh);
            candidates.insert(candidates.end(), candidates.begin(),
                              candidates.begin() + static_cast<std::ptrdiff_t>(trial % 5));
            std::shuffle(candidates.begin(), candidates.end(), rng);
            std::vector<MeshContact> got;
            sphereMeshContacts(*mesh, topology, centre, 0.3, candidates, got);
            ASSERT_EQ(got.size(), reference.size());
            for (std::size_t i = 0; i < got.size(); ++i) {
                EXPECT_EQ(got[i].normal, reference[i].normal);
                EXPECT_EQ(got[i].overlap, reference[i].overlap);
                EXPECT_EQ(got[i].point, reference[i].point);
                EXPECT_EQ(got[i].triangle, reference[i].triangle);
                EXPECT_EQ(got[i].barycentric, reference[i].barycentric);
                EXPECT_EQ(got[i].feature, reference[i].feature);
                EXPECT_EQ(got[i].featureIndex, reference[i].featureIndex);
            }
        }
    }
}

TEST(SphereMeshContactsShape, AppendsAfterExistingContacts) {
    const TriangleMesh mesh = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const MeshTopology topology(mesh);
    std::vector<MeshContact> out(2);
    out[0].featureIndex = 123;
    out[1].featureIndex = 456;
    const std::vector<std::int32_t> candidates = test::allTriangles(mesh);
    sphereMeshContacts(mesh, topology, Vec3(0.2, 0.25, 0.15), 0.3, candidates, out);
    ASSERT_EQ(out.size(), 5u);
    EXPECT_EQ(out[0].featureIndex, 123);
    EXPECT_EQ(out[1].featureIndex, 456);
    // Only the candidates are looked at: none gives none.
    sphereMeshContacts(mesh, topology, Vec3(0.2, 0.25, 0.15), 0.3, {}, out);
    EXPECT_EQ(out.size(), 5u);
}

TEST(SphereMeshContactsShape, CentreOnTheSurfaceGivesOneFullOverlapContact) {
    const TriangleMesh mesh = test::flatGrid(0, 6, 0, 6, kCell);
    const MeshTopology topology(mesh);
    const Real r = 0.2;
    // A vertex (index 3 · 7 + 3), an edge midpoint and a face point.
    for (const Vec3& centre : {mesh.vertices[24], Vec3(0.35, 0.3, 0), Vec3(0.33, 0.31, 0)}) {
        const auto contacts = test::contactsWithAll(mesh, topology, centre, r);
        ASSERT_EQ(contacts.size(), 1u) << centre.transpose();
        EXPECT_EQ(contacts[0].overlap, r);
        EXPECT_EQ(std::abs(contacts[0].normal.z()), 1.0);
    }
}

TEST(SphereMeshContactsShape, NoContactOutOfReach) {
    const TriangleMesh mesh = test::boxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
    const MeshTopology topology(mesh);
    EXPECT_TRUE(test::contactsWithAll(mesh, topology, Vec3(1.2, 0.5, 0.5), 0.19).empty());
    EXPECT_TRUE(test::contactsWithAll(mesh, topology, Vec3(1.2, 1.2, 1.2), 0.34).empty());
    EXPECT_EQ(test::contactsWithAll(mesh, topology, Vec3(1.2, 1.2, 1.2), 0.35).size(), 1u);
}

} // namespace sphere_mesh_contacts_shape_test
} // namespace abrade
