// Loads of mesh walls: the barycentric split of contact forces onto vertices (in group order
// on any number of threads), the wall point velocity interpolated from vertex velocities, and
// the history rule in a concave corner (a new contact starts with no spring), over a convex
// ridge (the spring is handed on from face to edge to face) and across the triangles of a
// flat patch (the load of a plane).

#include "abrade/contact/ClosestPointOnTriangle.hpp"
#include "abrade/sim/Simulation.hpp"

#include "../contact/MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace abrade {
namespace mesh_wall_loads_test {

const Material kGranite{"granite", 28e9, 0.25, 0.5, 2650, false};
constexpr Real kRadius = 10e-3, kTimeStep = 1e-6, kCell = 8e-3;

SimulationSettings fixedStep() {
    SimulationSettings s;
    s.fixedTimeStep = kTimeStep;
    return s;
}

/// Hertz normal force and Mindlin shear stiffness of granite on granite with R* = r
/// (physics.md §1): E* = G/(1 − ν), G* = G/(2(2 − ν)).
Real hertzForce(Real overlap) {
    const Real eStar = kGranite.shearModulus / (1 - kGranite.poisson);
    return (4.0 / 3.0) * eStar * std::sqrt(kRadius * overlap) * overlap;
}
Real shearStiffness(Real overlap) {
    const Real gStar = kGranite.shearModulus / (2 * (2 - kGranite.poisson));
    return 8 * gStar * std::sqrt(kRadius * overlap);
}

/// Barycentric coordinates of p in the triangle (a, b, c), by least squares on its edges:
/// independent of the closest-point code.
Vec3 barycentricOf(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    Eigen::Matrix<Real, 3, 2> edges;
    edges.col(0) = b - a;
    edges.col(1) = c - a;
    const Eigen::Matrix<Real, 2, 1> w = edges.colPivHouseholderQr().solve(p - a);
    return Vec3(1 - w[0] - w[1], w[0], w[1]);
}

// A sphere held at a point of a flat patch with an approach and a sideways velocity, so that
// its force has a normal and a shear part: the force each vertex receives is −λ_k F for the
// corners of the contact's triangle and zero elsewhere, over a face, an edge or a vertex.
TEST(MeshWallLoads, VertexForcesSplitTheContactForceByBarycentricWeights) {
    struct Case {
        std::string name;
        Vec3 point;
    };
    const TriangleMesh patch = test::flatGrid(-3, 3, -3, 3, kCell);
    for (const Case& c : {Case{"face", Vec3(2.9e-3, 1.3e-3, 0)}, Case{"edge", Vec3(4e-3, 0, 0)},
                          Case{"vertex", Vec3(8e-3, 0, 0)}}) {
        Simulation sim(fixedStep());
        const MaterialId granite = sim.addMaterial(kGranite);
        sim.addMesh(patch, granite);
        // Three steps; the third, which is checked, finds the centre over the point.
        const Vec3 velocity(0.3, 0.5, -0.01), sideways(0.3, 0.5, 0);
        const Vec3 centre = c.point - 2 * kTimeStep * sideways + (kRadius - 1e-5) * Vec3::UnitZ();
        const BodyId b = sim.addSphere(centre, kRadius, granite);
        sim.setMotion(b, Motion::Prescribed, velocity);
        sim.run(3);
        ASSERT_EQ(sim.meshContacts().contactCount(), 1u) << c.name;
        const MeshWallContact& contact = sim.meshContacts().contacts(0)[0];
        const Vec3 force = sim.bodies().contactForce[0];
        ASSERT_GT(force.head<2>().norm(), 0.01 * force.norm()) << "a shear part is wanted";
        EXPECT_EQ(force, contact.force);
        // The contact point of the last step is below the centre before that step's drift.
        const Vec3 lastCentre = sim.bodies().position[0] - kTimeStep * velocity;
        const Vec3 point(lastCentre.x(), lastCentre.y(), 0);
        const auto& tri = patch.triangles[std::size_t(contact.triangle)];
        const Vec3 lambda =
            barycentricOf(point, patch.vertices[std::size_t(tri[0])],
                          patch.vertices[std::size_t(tri[1])], patch.vertices[std::size_t(tri[2])]);
        std::vector<Vec3> expected(patch.vertices.size(), Vec3::Zero());
        for (int k = 0; k < 3; ++k)
            expected[std::size_t(tri[k])] -= lambda[k] * force;
        const std::span<const Vec3> got = sim.meshVertexForces(0);
        Vec3 sum = Vec3::Zero();
        Real worst = 0;
        for (std::size_t v = 0; v < got.size(); ++v) {
            EXPECT_LT((got[v] - expected[v]).norm(), 1e-12 * force.norm())
                << c.name << ", vertex " << v;
            worst = std::max(worst, (got[v] - expected[v]).norm() / force.norm());
            sum += got[v];
        }
        std::printf("vertex forces (%s): max |f_v + lambda_v F| / |F| = %.1e, |sum f_v + F| / "
                    "|F| = %.1e\n",
                    c.name.c_str(), worst, (sum + force).norm() / force.norm());
        EXPECT_LT((sum + force).norm(), 1e-14 * force.norm()) << c.name;
        EXPECT_LT((sim.meshes()[0].force + force).norm(), 1e-15 * force.norm()) << c.name;
        // An edge point loads the edge's two ends only, half each; a vertex takes it all.
        if (c.name != "face") {
            Real shared = 0;
            for (std::size_t v = 0; v < got.size(); ++v)
                shared = std::max(shared, got[v].norm());
            EXPECT_NEAR(shared / force.norm(), c.name == "edge" ? 0.5 : 1.0, 1e-6) << c.name;
        }
    }
}

/// Distance from x to the closest point of the mesh.
Real distanceTo(const TriangleMesh& mesh, const Vec3& x) {
    Real best = std::numeric_limits<Real>::infinity();
    for (const auto& tri : mesh.triangles)
        best = std::min(best, (x - closestPointOnTriangle(x, mesh.vertices[std::size_t(tri[0])],
                                                          mesh.vertices[std::size_t(tri[1])],
                                                          mesh.vertices[std::size_t(tri[2])])
                                       .point)
                                  .norm());
    return best;
}

// 42 spheres on a 10 mm lattice, some touching their neighbours, on a bumpy patch: the vertex
// forces add up to the mesh's total, which balances the contact forces on the bodies
// (sphere–sphere forces cancel).
TEST(MeshWallLoads, VertexForcesSumToTheForcesOnTheSpheres) {
    auto height = [](Real u, Real v) { return 1e-3 * std::sin(u / 5e-3) * std::cos(v / 7e-3); };
    const TriangleMesh bumpy = test::gridMesh(
        -6, 6, -6, 6, kCell, [&](Real u, Real v) { return Vec3(u, v, height(u, v)); });
    Simulation sim(fixedStep());
    const MaterialId granite = sim.addMaterial(kGranite);
    sim.addMesh(bumpy, granite);
    std::mt19937_64 random(5);
    std::uniform_real_distribution<Real> unit(-1, 1);
    for (int i = 0; i < 42; ++i) {
        const Real r = 5e-3 + 1e-5 * unit(random);
        const Real x = 10e-3 * (i % 6 - 2.5), y = 10e-3 * (i / 6 - 3);
        // Lowered onto the triangulated surface (which sags below the smooth one by up to
        // 0.3 mm between vertices) to an overlap of 1–3 µm.
        const Real overlap = 2e-6 + 1e-6 * unit(random);
        Vec3 centre(x, y, height(x, y) + r + 1e-3);
        for (int k = 0; k < 4; ++k)
            centre.z() -= distanceTo(bumpy, centre) - (r - overlap);
        sim.addSphere(centre, r, granite, Vec3(unit(random), unit(random), 0) * 0.05);
    }
    sim.run(5);
    ASSERT_GE(sim.stats().wallContacts, 42u);
    ASSERT_GT(sim.stats().sphereContacts, 0u);
    Vec3 onBodies = Vec3::Zero(), vertices = Vec3::Zero();
    Real scale = 0;
    for (const Vec3& f : sim.bodies().contactForce) {
        onBodies += f;
        scale += f.norm();
    }
    for (const Vec3& f : sim.meshVertexForces(0))
        vertices += f;
    const Vec3& total = sim.meshes()[0].force;
    EXPECT_LT((vertices - total).norm(), 1e-14 * scale);
    EXPECT_LT((total + onBodies).norm(), 1e-13 * scale);
    std::printf("bumpy patch: %zu mesh contacts, |sum vertex - total| / sum|F| = %.1e, "
                "|total + sum on bodies| / sum|F| = %.1e\n",
                sim.meshContacts().contactCount(), (vertices - total).norm() / scale,
                (total + onBodies).norm() / scale);
}

// 200 spheres pressed onto a long strip, in the order of their ids along it, as the triaxial
// sample's bodies follow the membrane's rows: the contact groups then fall into chunks that
// each reach a stretch of the vertices, and every number of threads from 2 to 16 cuts the
// vertices elsewhere among those stretches. Each vertex's force must be the shares of its
// contacts summed in group order, to the bit, as one thread sums them.
TEST(MeshWallLoads, VertexForcesOnAnyNumberOfThreadsAreTheirContactsSharesInGroupOrder) {
    const TriangleMesh strip = test::flatGrid(0, 2, 0, 180, kCell);
    constexpr int kSpheres = 200;
    constexpr Real kSmall = 3e-3, kSpacing = 7e-3;
    const auto vertexForces = [&](int threads, std::size_t* chunks) {
        SimulationSettings settings = fixedStep();
        settings.threads = threads;
        Simulation sim(settings);
        const MaterialId granite = sim.addMaterial(kGranite);
        sim.addMesh(strip, granite);
        std::mt19937_64 random(11);
        std::uniform_real_distribution<Real> unit(-1, 1);
        for (int i = 0; i < kSpheres; ++i) {
            const Vec3 centre((i % 2 == 0 ? 5e-3 : 11e-3) + 1e-3 * unit(random), kSpacing * (i + 1),
                              kSmall - 2e-6 - 1e-6 * unit(random));
            sim.addSphere(centre, kSmall, granite, Vec3(unit(random), unit(random), -0.1) * 0.05);
        }
        sim.run(3);
        const MeshContactList& list = sim.meshContacts();
        EXPECT_GE(list.contactCount(), std::size_t(kSpheres));
        *chunks = std::size_t(list.chunkCount());
        std::vector<Vec3> expected(strip.vertices.size(), Vec3::Zero());
        for (std::int32_t g = 0; g < list.groupCount(); ++g)
            for (const MeshWallContact& c : list.contacts(g))
                for (int k = 0; k < 3; ++k)
                    expected[std::size_t(
                        strip.triangles[std::size_t(c.triangle)][std::size_t(k)])] -=
                        c.barycentric[k] * c.force;
        const std::span<const Vec3> got = sim.meshVertexForces(0);
        for (std::size_t v = 0; v < got.size(); ++v)
            EXPECT_TRUE(got[v] == expected[v]) << threads << " threads, vertex " << v;
        return std::vector<Vec3>(got.begin(), got.end());
    };
    std::size_t chunks = 0;
    const std::vector<Vec3> one = vertexForces(1, &chunks);
    ASSERT_GE(chunks, 3u);
    for (int threads = 2; threads <= 16; ++threads) {
        const std::vector<Vec3> many = vertexForces(threads, &chunks);
        EXPECT_TRUE(many == one) << threads << " threads";
    }
    std::printf("vertex forces of %d spheres in %zu chunks: the same bits on 1 to 16 threads\n",
                kSpheres, chunks);
}

// Vertices of a flat patch slide in its plane, each at its own random velocity; a sphere
// held still on it gets, after one step, the shear force k_s (Σ λ_k v_k) Δt of a wall point
// moving at the barycentric interpolation of its triangle's vertex velocities.
TEST(MeshWallLoads, WallPointVelocityIsTheBarycentricInterpolationOfVertexVelocities) {
    const TriangleMesh patch = test::flatGrid(-2, 2, -2, 2, kCell);
    std::mt19937_64 random(17);
    std::uniform_real_distribution<Real> unit(-0.1, 0.1);
    std::vector<Vec3> velocities;
    for (std::size_t v = 0; v < patch.vertices.size(); ++v)
        velocities.emplace_back(unit(random), unit(random), 0);
    constexpr Real kOverlap = 1e-5;
    for (const Vec3& point : {Vec3(2.9e-3, 1.3e-3, 0), Vec3(-5.1e-3, 6.2e-3, 0)}) {
        Simulation sim(fixedStep());
        const MaterialId granite = sim.addMaterial(kGranite);
        sim.addMesh(patch, granite);
        sim.setMeshVertexVelocities(0, velocities);
        const BodyId b =
            sim.addSphere(point + (kRadius - kOverlap) * Vec3::UnitZ(), kRadius, granite);
        sim.setMotion(b, Motion::Prescribed, Vec3::Zero());
        sim.step();
        ASSERT_EQ(sim.meshContacts().contactCount(), 1u);
        const auto& tri = patch.triangles[std::size_t(sim.meshContacts().contacts(0)[0].triangle)];
        const Vec3 lambda =
            barycentricOf(point, patch.vertices[std::size_t(tri[0])],
                          patch.vertices[std::size_t(tri[1])], patch.vertices[std::size_t(tri[2])]);
        Vec3 wall = Vec3::Zero();
        for (int k = 0; k < 3; ++k)
            wall += lambda[k] * velocities[std::size_t(tri[k])];
        const Vec3 expectedShear = shearStiffness(kOverlap) * wall * kTimeStep;
        const Vec3 force = sim.bodies().contactForce[0];
        const Vec3 shear(force.x(), force.y(), 0);
        EXPECT_LT((shear - expectedShear).norm(), 1e-12 * expectedShear.norm());
        std::printf("interpolated wall velocity: |F_s - k_s v_wall dt| / |F_s| = %.1e\n",
                    (shear - expectedShear).norm() / expectedShear.norm());
        EXPECT_NEAR(force.z(), hertzForce(kOverlap), 1e-12 * hertzForce(kOverlap));
    }
}

// A sphere slides under load along a floor into the inner corner of a 90° fold. The floor
// contact is sliding (|F_s| = μF_n) when the wall contact appears; the wall contact must
// start with no spring (its normal is 90° from the floor's), and the floor keeps its own.
TEST(MeshWallLoads, ASecondContactInAConcaveCornerStartsWithoutSpring) {
    const TriangleMesh fold = test::gridMesh(
        -5, 5, -3, 3, kCell, [](Real u, Real v) { return u <= 0 ? Vec3(u, v, 0) : Vec3(0, v, u); });
    constexpr Real kOverlap = 1e-5, kSpeed = 0.05;
    Simulation sim(fixedStep());
    const MaterialId granite = sim.addMaterial(kGranite);
    sim.addMesh(fold, granite);
    const BodyId b = sim.addSphere(Vec3(-kRadius - 5e-6, 0, kRadius - kOverlap), kRadius, granite);
    const Vec3 velocity = kSpeed * Vec3(1, 1, 0) / std::sqrt(2.0);
    sim.setMotion(b, Motion::Prescribed, velocity);
    int step = 0;
    while (sim.meshContacts().contactCount() < 2 && step < 1000) {
        sim.step();
        ++step;
    }
    ASSERT_EQ(sim.meshContacts().contactCount(), 2u);
    // 5 µm at 0.035 µm per step towards the wall; the floor spring saturated after ~80.
    EXPECT_GT(step, 100);
    for (int extra = 0; extra < 3; ++extra) {
        const std::span<const MeshWallContact> contacts = sim.meshContacts().contacts(0);
        ASSERT_EQ(contacts.size(), 2u);
        for (const MeshWallContact& c : contacts) {
            const Real spring = c.history.shearForce.norm();
            if (c.normal.z() > 0.99) { // the floor
                EXPECT_NEAR(spring, kGranite.friction * c.output.normalForce,
                            1e-12 * c.output.normalForce);
            } else { // the wall: grown from zero by k_s Δu each step since it appeared
                ASSERT_LT(c.normal.x(), -0.99);
                const Real perStep =
                    shearStiffness(c.output.overlap) * std::abs(velocity.y()) * kTimeStep;
                EXPECT_LT(spring, (extra + 1) * perStep * 1.01) << "after " << extra;
            }
        }
        sim.step();
    }
}

// A sphere slides at constant overlap up one face of a 10° roof, around the ridge (an edge
// contact whose normal turns by 20°) and down the other face. The contact slides all the
// way, so |F_s| = μF_n at every step: if the spring were lost at a face → edge → face
// change, |F_s| would fall to k_s Δu, 1 % of that.
TEST(MeshWallLoads, SpringIsHandedOnOverAConvexRidge) {
    const Real alpha = 10 * std::numbers::pi / 180;
    const TriangleMesh roof = test::gridMesh(-4, 4, -3, 3, kCell, [&](Real u, Real v) {
        return Vec3(u * std::cos(alpha), v, -std::abs(u) * std::sin(alpha));
    });
    constexpr Real kOverlap = 2e-5, kSpeed = 0.1, kFace = 3e-3;
    const Real h = kRadius - kOverlap, arc = 2 * alpha * h;
    const Vec3 n1(-std::sin(alpha), 0, std::cos(alpha)), n2(std::sin(alpha), 0, std::cos(alpha));
    const Vec3 t1(std::cos(alpha), 0, std::sin(alpha)), t2(std::cos(alpha), 0, -std::sin(alpha));
    // The centre path by arc length s: along face 1, around the ridge at distance h, along
    // face 2; at y = 1.7 mm, so that it also crosses the diagonals of two grid cells.
    const Vec3 side(0, 1.7e-3, 0);
    auto centreAt = [&](Real s) -> Vec3 {
        if (s < kFace) return side + h * n1 - (kFace - s) * t1;
        if (s < kFace + arc) {
            const Real theta = -alpha + (s - kFace) / h;
            return side + h * Vec3(std::sin(theta), 0, std::cos(theta));
        }
        return side + h * n2 + (s - kFace - arc) * t2;
    };
    Simulation sim(fixedStep());
    const MaterialId granite = sim.addMaterial(kGranite);
    sim.addMesh(roof, granite);
    const BodyId b = sim.addSphere(centreAt(0), kRadius, granite);
    const int steps = int((2 * kFace + arc) / (kSpeed * kTimeStep));
    Real worstSpring = 0, worstNormal = 0, lowest = 1;
    int changes = 0;
    std::int32_t lastTriangle = -1;
    for (int i = 0; i < steps; ++i) {
        const Vec3 next = centreAt((i + 1) * kSpeed * kTimeStep);
        sim.setMotion(b, Motion::Prescribed, (next - sim.bodies().position[0]) / kTimeStep);
        sim.step();
        ASSERT_EQ(sim.meshContacts().contactCount(), 1u) << "step " << i;
        const MeshWallContact& c = sim.meshContacts().contacts(0)[0];
        if (lastTriangle >= 0 && c.triangle != lastTriangle) ++changes;
        lastTriangle = c.triangle;
        const Real limit = kGranite.friction * c.output.normalForce;
        worstNormal =
            std::max(worstNormal, std::abs(c.output.normalForce / hertzForce(kOverlap) - 1));
        if (i < 100) continue; // the spring loads over the first ~80 steps
        const Real ratio = c.history.shearForce.norm() / limit;
        worstSpring = std::max(worstSpring, std::abs(ratio - 1));
        lowest = std::min(lowest, ratio);
    }
    EXPECT_GE(changes, 3);
    EXPECT_LT(worstNormal, 1e-9);
    EXPECT_LT(worstSpring, 1e-12);
    std::printf("convex ridge: %d triangle changes, max |F_n/Hertz - 1| %.1e, max ||F_s|/(mu "
                "F_n) - 1| %.1e (lowest ratio %.15f)\n",
                changes, worstNormal, worstSpring, lowest);
}

// A sphere pressed 10 µm into a flat patch of 1 cm cells slides at 1.04 m/s from 1 mm short of
// a cell edge, across the edge (about step 1000) onto the next cell's triangle, with a skin of
// 4 mm so that it reaches that triangle long before its list is built again. Across face,
// edge and face the overlap and the sliding spring carry on, so at every step its load is
// that of a twin on the plane z = 0, to the roundoff of the contact normal.
TEST(MeshWallLoads, ASphereSlidingAcrossAFlatPatchFeelsThePlaneAtEveryStep) {
    auto make = [](bool mesh) {
        SimulationSettings settings = fixedStep();
        settings.skin = 4e-3;
        auto sim = std::make_unique<Simulation>(settings);
        const MaterialId m = sim->addMaterial(kGranite);
        const BodyId ball = sim->addSphere(Vec3(0.05 - 1e-3, 0.043, kRadius - 10e-6), kRadius, m);
        sim->setMotion(ball, Motion::Prescribed, Vec3(1, 0.3, 0));
        if (mesh)
            sim->addMesh(test::flatGrid(0, 10, 0, 10, 0.01), m);
        else
            sim->addPlane(Vec3::Zero(), Vec3::UnitZ(), m);
        return sim;
    };
    const auto onMesh = make(true), onPlane = make(false);
    std::int32_t firstTriangle = -1;
    int crossedAt = -1, rebuiltAt = -1;
    for (int n = 0; n < 4500; ++n) {
        onMesh->step();
        onPlane->step();
        const Vec3 f = onMesh->bodies().contactForce[0];
        const Vec3 expected = onPlane->bodies().contactForce[0];
        ASSERT_GT(expected.z(), 0) << "step " << n;
        ASSERT_LT((f - expected).norm(), 1e-9 * expected.norm()) << "step " << n;
        const MeshContactList& groups = onMesh->meshContacts();
        ASSERT_EQ(groups.contactCount(), 1u) << "step " << n;
        for (std::int32_t g = 0; g < groups.groupCount(); ++g)
            for (const MeshWallContact& c : groups.contacts(g)) {
                if (firstTriangle < 0) firstTriangle = c.triangle;
                if (crossedAt < 0 && c.triangle != firstTriangle) crossedAt = n;
            }
        // The sphere alone moves: its list is rebuilt partly (docs/engine.md).
        if (rebuiltAt < 0 && onMesh->buildCount() + onMesh->partialBuildCount() > 1) rebuiltAt = n;
    }
    // It crossed onto another triangle, and did so before the lists were built again.
    EXPECT_GT(crossedAt, 900);
    EXPECT_GT(rebuiltAt, crossedAt);
}

} // namespace mesh_wall_loads_test
} // namespace abrade
