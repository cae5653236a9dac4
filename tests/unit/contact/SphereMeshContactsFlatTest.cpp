// Sphere against flat patches: one contact wherever the sphere is, with the same overlap,
// normal and Hertz force over a face, an edge or a vertex.

#include "abrade/contact/SphereMeshContacts.hpp"

#include "MeshFixtures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>
#include <random>
#include <string>

namespace abrade {
namespace sphere_mesh_contacts_flat_test {

constexpr Real kCell = 0.1;
// Hertz normal force h_n δ^1.5 (physics.md §1); the stiffness value does not matter.
constexpr Real kHertzStiffness = 1e9;
// Roundoff of a coordinate of magnitude ~1: 64 ulps.
constexpr Real kRoundoff = 64 * std::numeric_limits<Real>::epsilon();

// A flat patch built in z = 0 and moved by `rotation`, `shift`; `interior` says which local
// (x, y) points are at least the sphere radius from its boundary.
struct FlatPatch {
    std::string name;
    TriangleMesh local;
    Mat3 rotation;
    Vec3 shift;
    std::function<bool(const Vec3&, Real)> interior;

    TriangleMesh world() const { return test::transformed(local, rotation, shift); }
    Vec3 toWorld(const Vec3& x) const { return rotation * x + shift; }
    Vec3 normal() const { return rotation * Vec3::UnitZ(); }
};

std::vector<FlatPatch> flatPatches() {
    const Real side = 12 * kCell;
    auto inSquare = [side](const Vec3& x, Real r) {
        return x.x() >= r && x.x() <= side - r && x.y() >= r && x.y() <= side - r;
    };
    const Real disc = test::ringPatchInnerRadius(kCell);
    auto inDisc = [disc](const Vec3& x, Real r) { return x.head<2>().norm() <= disc - r; };
    const TriangleMesh grid = test::flatGrid(0, 12, 0, 12, kCell);
    const TriangleMesh ring = test::ringPatch(kCell, 42);
    const Mat3 rot = test::genericRotation();
    const Vec3 shift(0.37, -0.81, 0.52);
    return {{"grid", grid, Mat3::Identity(), Vec3::Zero(), inSquare},
            {"grid turned", grid, rot, shift, inSquare},
            {"ring", ring, Mat3::Identity(), Vec3::Zero(), inDisc},
            {"ring turned", ring, rot, shift, inDisc}};
}

// The largest errors seen, relative to what they are compared with.
struct WorstErrors {
    Real overlap = 0;
    Real normal = 0;
    Real force = 0;
    Real point = 0;
    int checks = 0;
    void print(const char* what) const {
        std::printf("%s: %d placements, worst relative errors: overlap %.2e, normal %.2e, "
                    "Hertz force %.2e, point %.2e\n",
                    what, checks, overlap, normal, force, point);
    }
};

// A sphere of radius r centred h above the surface point `foot` of a flat patch with unit
// normal n must have exactly one contact: overlap r − h, normal n, point `foot`.
void expectOneFlatContact(const TriangleMesh& mesh, const MeshTopology& topology, const Vec3& foot,
                          const Vec3& n, Real r, Real h, WorstErrors& worst) {
    const Vec3 centre = foot + h * n;
    const std::vector<MeshContact> contacts = test::contactsWithAll(mesh, topology, centre, r);
    ASSERT_EQ(contacts.size(), 1u) << "foot " << foot.transpose() << ", r " << r << ", h " << h;
    const MeshContact& c = contacts[0];
    const Real delta = r - h;
    const Real overlapError = std::abs(c.overlap - delta) / delta;
    const Real normalError = (c.normal - n).norm();
    const Real force = kHertzStiffness * std::pow(c.overlap, 1.5);
    const Real expectedForce = kHertzStiffness * std::pow(delta, 1.5);
    const Real forceError = std::abs(force - expectedForce) / expectedForce;
    const Real pointError = (c.point - foot).norm() / r;
    EXPECT_LE(overlapError, 1e-12);
    EXPECT_LE(normalError, 1e-12);
    EXPECT_LE(forceError, 1e-9);
    EXPECT_LE(pointError, 1e-12);
    // The barycentric coordinates rebuild the point from the owning triangle's corners.
    const auto& tri = mesh.triangles[static_cast<std::size_t>(c.triangle)];
    Vec3 rebuilt = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
        rebuilt += c.barycentric[k] * mesh.vertices[static_cast<std::size_t>(tri[k])];
    EXPECT_LE((rebuilt - c.point).norm(), 1e-12 * r);
    worst.overlap = std::max(worst.overlap, overlapError);
    worst.normal = std::max(worst.normal, normalError);
    worst.force = std::max(worst.force, forceError);
    worst.point = std::max(worst.point, pointError);
    ++worst.checks;
}

TEST(SphereMeshContactsFlat, FaceEdgeAndVertexGiveTheSameSingleContact) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<Real> along(0.05, 0.95);
    WorstErrors faces, edges, vertices;
    for (const FlatPatch& patch : flatPatches()) {
        SCOPED_TRACE(patch.name);
        const TriangleMesh mesh = patch.world();
        const MeshTopology topology(mesh);
        const Vec3 n = patch.normal();
        // (r, h): a sphere spanning ~5 triangles and one spanning ~7 with a deep overlap.
        for (const auto& [r, h] : {std::pair{2.5 * kCell, 2.0 * kCell}, {3.5 * kCell, kCell}}) {
            for (const auto& tri : patch.local.triangles) {
                const Vec3 foot = (patch.local.vertices[static_cast<std::size_t>(tri[0])] +
                                   patch.local.vertices[static_cast<std::size_t>(tri[1])] +
                                   patch.local.vertices[static_cast<std::size_t>(tri[2])]) /
                                  3;
                if (patch.interior(foot, r))
                    expectOneFlatContact(mesh, topology, patch.toWorld(foot), n, r, h, faces);
            }
            for (std::int32_t e = 0; e < topology.edgeCount(); ++e) {
                const Vec3& x0 = patch.local.vertices[topology.edgeVertices(e)[0]];
                const Vec3& x1 = patch.local.vertices[topology.edgeVertices(e)[1]];
                for (const Real t : {0.5, along(rng)}) {
                    const Vec3 foot = x0 + t * (x1 - x0);
                    if (patch.interior(foot, r))
                        expectOneFlatContact(mesh, topology, patch.toWorld(foot), n, r, h, edges);
                }
            }
            for (const Vec3& x : patch.local.vertices) {
                if (patch.interior(x, r))
                    expectOneFlatContact(mesh, topology, patch.toWorld(x), n, r, h, vertices);
            }
        }
    }
    faces.print("over face centroids");
    edges.print("over edges");
    vertices.print("over vertices");
}

TEST(SphereMeshContactsFlat, RingPatchIsAValidFlatDisc) {
    // The irregular fixture itself: every triangle counter-clockwise (+z) and no overlaps,
    // i.e. the triangle areas add up to the area of the outer polygon.
    const TriangleMesh mesh = test::ringPatch(kCell, 42);
    Real area = 0;
    for (const auto& tri : mesh.triangles) {
        const Vec3 n = triangleCross(mesh.vertices[static_cast<std::size_t>(tri[0])],
                                     mesh.vertices[static_cast<std::size_t>(tri[1])],
                                     mesh.vertices[static_cast<std::size_t>(tri[2])]);
        EXPECT_GT(n.z(), 0);
        area += 0.5 * n.z();
    }
    const std::size_t outer = mesh.vertices.size() - 48;
    Real polygon = 0;
    for (std::size_t i = 0; i < 48; ++i) {
        const Vec3& p = mesh.vertices[outer + i];
        const Vec3& q = mesh.vertices[outer + (i + 1) % 48];
        polygon += 0.5 * (p.x() * q.y() - q.x() * p.y());
    }
    EXPECT_NEAR(area, polygon, 1e-13);
    // The disc the tests treat as interior is inside the outer polygon.
    for (std::size_t i = 0; i < 48; ++i) {
        const Vec3& p = mesh.vertices[outer + i];
        const Vec3& q = mesh.vertices[outer + (i + 1) % 48];
        const Real t = std::clamp(-p.dot(q - p) / (q - p).squaredNorm(), 0.0, 1.0);
        EXPECT_GE((p + t * (q - p)).norm(), test::ringPatchInnerRadius(kCell));
    }
}

TEST(SphereMeshContactsFlat, RandomPositionsOverAnIrregularPatchGiveOneContact) {
    const FlatPatch patch = flatPatches()[3]; // ring, turned
    const TriangleMesh mesh = patch.world();
    const MeshTopology topology(mesh);
    const Vec3 n = patch.normal();
    const Real r = 3 * kCell; // several triangle sizes: ~30 triangles within reach
    const Real disc = test::ringPatchInnerRadius(kCell) - r;
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<Real> unit(0, 1);
    WorstErrors anywhere, onEdges, onVertices;
    for (int i = 0; i < 5000; ++i) {
        const Real rho = disc * std::sqrt(unit(rng));
        const Real phi = 2 * std::numbers::pi * unit(rng);
        const Vec3 foot(rho * std::cos(phi), rho * std::sin(phi), 0);
        const Real h = r * (0.05 + 0.9 * unit(rng));
        expectOneFlatContact(mesh, topology, patch.toWorld(foot), n, r, h, anywhere);
    }
    // Random points exactly on edges and at vertices, where several triangles report.
    for (int i = 0; i < 2000; ++i) {
        const auto e = static_cast<std::int32_t>(unit(rng) * topology.edgeCount());
        const Vec3& x0 = patch.local.vertices[topology.edgeVertices(e)[0]];
        const Vec3& x1 = patch.local.vertices[topology.edgeVertices(e)[1]];
        const Vec3 foot = x0 + unit(rng) * (x1 - x0);
        const Real h = r * (0.05 + 0.9 * unit(rng));
        if (foot.head<2>().norm() <= disc)
            expectOneFlatContact(mesh, topology, patch.toWorld(foot), n, r, h, onEdges);
        const auto v = static_cast<std::size_t>(unit(rng) * patch.local.vertices.size());
        if (patch.local.vertices[v].head<2>().norm() <= disc) {
            expectOneFlatContact(mesh, topology, patch.toWorld(patch.local.vertices[v]), n, r, h,
                                 onVertices);
        }
    }
    anywhere.print("random over the ring patch");
    onEdges.print("random on its edges");
    onVertices.print("random at its vertices");
    EXPECT_GT(onEdges.checks, 500);
    EXPECT_GT(onVertices.checks, 500);
}

TEST(SphereMeshContactsFlat, SlidingAcrossEdgesAndTheHighValenceVertexIsSmooth) {
    const FlatPatch patch = flatPatches()[3];
    const TriangleMesh mesh = patch.world();
    const MeshTopology topology(mesh);
    const Vec3 n = patch.normal();
    const Real r = 3 * kCell;
    const Real h = 0.8 * r;
    const Real tolerance = kRoundoff * (patch.shift.norm() + r);
    // Through the valence-20 centre at a generic angle, and along the edge from the centre
    // to its first neighbour (every step exactly on an edge line), both continued across.
    const Vec3 generic(std::cos(0.3), std::sin(0.3), 0);
    const Vec3 alongEdge = patch.local.vertices[1].normalized();
    constexpr int kSteps = 4000;
    for (const Vec3& dir : {generic, alongEdge}) {
        Real previousOverlap = r - h;
        Vec3 previousNormal = n;
        Real worstJump = 0;
        for (int i = 0; i <= kSteps; ++i) {
            const Vec3 foot = (-2 * kCell + 4 * kCell * i / kSteps) * dir;
            const Vec3 centre = patch.toWorld(foot) + h * n;
            const auto contacts = test::contactsWithAll(mesh, topology, centre, r);
            ASSERT_EQ(contacts.size(), 1u) << "step " << i;
            const Real jump = std::max(std::abs(contacts[0].overlap - previousOverlap),
                                       (contacts[0].normal - previousNormal).norm());
            EXPECT_LE(jump, tolerance) << "step " << i;
            EXPECT_LE(std::abs(contacts[0].overlap - (r - h)), tolerance) << "step " << i;
            worstJump = std::max(worstJump, jump);
            previousOverlap = contacts[0].overlap;
            previousNormal = contacts[0].normal;
        }
        std::printf("sliding on the flat patch: worst step-to-step change %.2e (bound %.2e)\n",
                    worstJump, tolerance);
    }
}

} // namespace sphere_mesh_contacts_flat_test
} // namespace abrade
