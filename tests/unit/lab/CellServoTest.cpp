// The membrane servo on one sphere touching a membrane facet lightly. Its inward caps: the
// facet's three vertices, far underloaded, move in at the contact speed in a shear test and at
// the wrapping speed in an isotropic stage (wrappingSettings); the vertices without contacts
// wrap in at the wrapping speed in both. Its follow speed: a sphere moving at v and spinning at
// ω adds (v + ω × r) · n, the normal speed of its surface at the contact, to the speed of each
// vertex of the touched facet, and nothing to the others. With many contacts the follow
// speeds are the contacts' weighted mean, the same to the last bit on one and on two threads
// (a summation order that changed with the threads fails it at 24 vertices: tried).

#include "abrade/lab/CellServo.hpp"
#include "abrade/core/ParallelFor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace abrade {
namespace cell_servo_test {

constexpr Real kRadius = 0.15, kHeight = 0.45, kSphere = 0.005;
constexpr int kAround = 16, kRows = 8;

struct TouchedFacet {
    Simulation sim;
    TriaxialCell cell;
    std::array<std::int32_t, 3> vertices;
    BodyId sphere = 0;
    Vec3 contactPoint = Vec3::Zero(); ///< the facet's centroid
};

// A fixed sphere overlapping by `overlap` the centre of the membrane facet nearest the
// mid-height point on the x axis, after one step that finds the contact and its force.
TouchedFacet touchedFacet(Real overlap) {
    SimulationSettings settings;
    settings.fixedTimeStep = 1e-7;
    TouchedFacet f{Simulation(settings), {}, {}};
    const MaterialId m = f.sim.addMaterial(Material{"ballast", 28e9, 0.25, 0.5, 2650, false});
    f.cell = addTriaxialCell(f.sim, kRadius, kHeight, kAround, kRows, m, m);
    const auto x = f.sim.meshVertices(f.cell.membrane);
    const auto& triangles = f.sim.meshes()[std::size_t(f.cell.membrane)].mesh.triangles;
    Real nearest = std::numeric_limits<Real>::infinity();
    Vec3 centre = Vec3::Zero(), normal = Vec3::Zero();
    for (const auto& t : triangles) {
        const Vec3 c = (x[t[0]] + x[t[1]] + x[t[2]]) / 3;
        const Real d = (c - Vec3(kRadius, 0, kHeight / 2)).norm();
        if (d >= nearest) continue;
        nearest = d;
        centre = c;
        normal = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).normalized(); // outward
        f.vertices = t;
    }
    f.contactPoint = centre;
    const BodyId sphere = f.sphere =
        f.sim.addSphere(centre - (kSphere - overlap) * normal, kSphere, m);
    f.sim.setMotion(sphere, Motion::Fixed);
    f.sim.step();
    return f;
}

// The vertex velocities the servo sets for confining pressure `pressure`.
std::span<const Vec3> servoVelocities(TouchedFacet& f, const ServoSettings& settings,
                                      Real pressure) {
    MembraneServo servo(f.cell, settings);
    servo.drive(f.sim, pressure, 0);
    return f.sim.meshes()[std::size_t(f.cell.membrane)].vertexVelocities;
}

TEST(MembraneServo, AnUnderloadedVertexMovesInAtTheContactSpeedInShearAndAtTheWrapSpeedInAStage) {
    TouchedFacet f = touchedFacet(1e-8);
    ASSERT_EQ(f.sim.meshContacts().groupCount(), 1);
    ASSERT_EQ(f.sim.meshContacts().contacts(0).size(), 1u);
    ServoSettings settings;
    settings.membraneWrapSpeed = 0.02;
    settings.membraneContactSpeed = 0.1;
    const Real pressure = 1e5; // far more than the light contact carries
    const std::span<const Vec3> shear = servoVelocities(f, settings, pressure);
    const std::vector<Vec3> inShear(shear.begin(), shear.end());
    const std::span<const Vec3> stage = servoVelocities(f, wrappingSettings(settings), pressure);
    const auto x = f.sim.meshVertices(f.cell.membrane);
    // The servoed rings; the end rings follow their neighbours.
    for (std::size_t v = kAround; v < std::size_t(kRows * kAround); ++v) {
        const bool touched = std::ranges::find(f.vertices, std::int32_t(v)) != f.vertices.end();
        const Vec3 radial(x[v].x(), x[v].y(), 0);
        // Inward, and at the cap.
        EXPECT_LT(inShear[v].dot(radial), 0) << v;
        EXPECT_LT(stage[v].dot(radial), 0) << v;
        EXPECT_NEAR(inShear[v].norm(),
                    touched ? settings.membraneContactSpeed : settings.membraneWrapSpeed, 1e-12)
            << v;
        EXPECT_NEAR(stage[v].norm(), settings.membraneWrapSpeed, 1e-12) << v;
    }
}

TEST(MembraneServo, AVertexFollowsTheNormalSpeedOfTheParticleSurfaceItTouches) {
    // A pressure far below the contact's load, so that every touched vertex moves out, where
    // the servo has no cap, at rest and moving alike.
    const Real pressure = 1;
    TouchedFacet f = touchedFacet(1e-6);
    const ServoSettings settings;
    const std::span<const Vec3> at = servoVelocities(f, settings, pressure);
    const std::vector<Vec3> atRest(at.begin(), at.end());
    // The same contacts and forces, the sphere now moving out and spinning about z.
    const Vec3 velocity(0.05, 0.01, 0), spin(0, 0, 3);
    f.sim.setMotion(f.sphere, Motion::Prescribed, velocity, spin);
    const Vec3 surface =
        velocity + spin.cross(f.contactPoint - f.sim.bodies().position[std::size_t(f.sphere)]);
    const std::span<const Vec3> followed = servoVelocities(f, settings, pressure);
    for (std::size_t v = kAround; v < std::size_t(kRows * kAround); ++v) {
        const bool touched = std::ranges::find(f.vertices, std::int32_t(v)) != f.vertices.end();
        const Vec3 n = atRest[v].normalized(); // the vertex normal, up to its sign
        const Vec3 expected = touched ? Vec3(surface.dot(n) * n) : Vec3::Zero();
        EXPECT_NEAR((followed[v] - atRest[v] - expected).norm(), 0.0, 1e-12) << v;
        if (touched) {
            EXPECT_GT(atRest[v].dot(f.contactPoint), 0) << v; // outward
            EXPECT_GT(std::abs(surface.dot(n)), 0.5 * velocity.norm()) << v;
        }
    }
}

// A membrane with a sphere pressed into every facet of its middle half, each moving and
// spinning differently, after one step: more contact groups than kSerialBelow, so the
// servo's pass over the contacts is split between the threads when there are two.
Simulation pressedMembrane(int threads, TriaxialCell& cell) {
    SimulationSettings settings;
    settings.fixedTimeStep = 1e-7;
    settings.threads = threads;
    Simulation sim(settings);
    const MaterialId m = sim.addMaterial(Material{"ballast", 28e9, 0.25, 0.5, 2650, false});
    cell = addTriaxialCell(sim, kRadius, kHeight, kAround, kRows, m, m);
    const auto x = sim.meshVertices(cell.membrane);
    const auto triangles = sim.meshes()[std::size_t(cell.membrane)].mesh.triangles;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const auto& t = triangles[i];
        const Vec3 centre = (x[t[0]] + x[t[1]] + x[t[2]]) / 3;
        if (std::abs(centre.z() - kHeight / 2) > kHeight / 4) continue;
        const Vec3 normal = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).normalized();
        const Real overlap = 1e-7 * Real(1 + i % 5);
        const BodyId sphere = sim.addSphere(centre - (kSphere - overlap) * normal, kSphere, m);
        sim.setMotion(sphere, Motion::Prescribed, Vec3(0.01 * Real(i % 3), 0.02, -0.01),
                      Vec3(0, Real(i % 4), 2));
    }
    sim.step();
    return sim;
}

// With 128 contacts the servo's pass over them runs on two threads. Its velocities are the
// same to the last bit as on one, and each touched vertex follows the particles at
// u_v = Σ w² k_n (v + ω × r)·n / Σ w² k_n over its contacts, summed here from the contact
// list: the velocities less those with every sphere stopped (the same contacts and forces).
TEST(MembraneServo, ManyContactsOnTwoThreadsGiveTheFollowSpeedsOfOneThread) {
    TriaxialCell cellOne, cellTwo;
    Simulation one = pressedMembrane(1, cellOne);
    Simulation two = pressedMembrane(2, cellTwo);
    const MeshContactList& contacts = two.meshContacts();
    ASSERT_GE(contacts.groupCount(), kSerialBelow); // the loop goes parallel
    ASSERT_EQ(contacts.contactCount(), std::size_t(contacts.groupCount()));
    const ServoSettings settings;
    // Below the contacts' loads: the touched vertices move out, where the servo has no cap.
    const Real pressure = 1;
    MembraneServo servoOne(cellOne, settings), servoTwo(cellTwo, settings);
    servoOne.drive(one, pressure, 0);
    servoTwo.drive(two, pressure, 0);
    const auto& velocitiesOne = one.meshes()[std::size_t(cellOne.membrane)].vertexVelocities;
    const auto& velocities = two.meshes()[std::size_t(cellTwo.membrane)].vertexVelocities;
    ASSERT_EQ(velocitiesOne.size(), velocities.size());
    for (std::size_t v = 0; v < velocities.size(); ++v)
        EXPECT_TRUE(velocitiesOne[v] == velocities[v]) << v;
    const std::vector<Vec3> moving(velocities.begin(), velocities.end());

    // The particle surface's velocity at each contact point, weighted by w² k_n per corner.
    const auto x = two.meshVertices(cellTwo.membrane);
    const auto& triangles = two.meshes()[std::size_t(cellTwo.membrane)].mesh.triangles;
    const BodyStore& bodies = two.bodies();
    std::vector<Vec3> weightedSurface(x.size(), Vec3::Zero());
    std::vector<Real> weight(x.size(), 0);
    for (std::int32_t g = 0; g < contacts.groupCount(); ++g) {
        const std::size_t b = std::size_t(two.sphereBodies()[std::size_t(contacts.sphere(g))]);
        for (const MeshWallContact& c : contacts.contacts(g)) {
            const auto& t = triangles[std::size_t(c.triangle)];
            const Vec3 point = c.barycentric[0] * x[t[0]] + c.barycentric[1] * x[t[1]] +
                               c.barycentric[2] * x[t[2]];
            const Vec3 surface =
                bodies.velocity[b] + bodies.angularVelocity[b].cross(point - bodies.position[b]);
            const Real k = 1.5 * c.output.normalForce / c.output.overlap;
            for (std::size_t corner = 0; corner < 3; ++corner) {
                const Real w2k = c.barycentric[corner] * c.barycentric[corner] * k;
                weightedSurface[std::size_t(t[corner])] += w2k * surface;
                weight[std::size_t(t[corner])] += w2k;
            }
        }
    }
    for (BodyId b = 0; b < BodyId(bodies.size()); ++b)
        two.setMotion(b, Motion::Prescribed, Vec3::Zero(), Vec3::Zero());
    servoTwo.drive(two, pressure, 0);
    std::size_t touched = 0;
    Real largest = 0, largestError = 0;
    for (std::size_t v = kAround; v < std::size_t(kRows * kAround); ++v) {
        if (weight[v] == 0) continue;
        ++touched;
        const Vec3 n = velocities[v].normalized(); // outward along the vertex normal
        const Vec3 expected = (weightedSurface[v] / weight[v]).dot(n) * n;
        const Real error = (moving[v] - velocities[v] - expected).norm();
        EXPECT_NEAR(error, 0.0, 1e-12) << v;
        largest = std::max(largest, expected.norm());
        largestError = std::max(largestError, error);
    }
    std::printf("%zu touched vertices: follow speeds up to %.3g m/s, off by %.2g at most\n",
                touched, largest, largestError);
    EXPECT_GT(touched, std::size_t(kAround));
    EXPECT_GT(largest, 0.01); // the spheres' speeds reach the membrane
}

// The servo's sums and drive run on parts of whole rings, at least two a part (one part per
// thread, fewer when the rings run short): on 2, 3 and 5 threads the velocities are those of
// one thread to the last bit, and with the top platen moving the end rings follow their
// neighbours radially and ride with the platens axially (0 at the bottom, the platen's speed
// at the top: kRows = 8 divides it exactly).
TEST(MembraneServo, EveryPartOfTheRingsGivesTheVelocitiesOfOneThreadAndEndRingsFollow) {
    const Real topSpeed = -0.01, pressure = 1;
    const ServoSettings settings;
    const auto velocitiesOn = [&](int threads) {
        TriaxialCell cell;
        Simulation sim = pressedMembrane(threads, cell);
        MembraneServo servo(cell, settings);
        servo.drive(sim, pressure, topSpeed);
        const auto& v = sim.meshes()[std::size_t(cell.membrane)].vertexVelocities;
        return std::vector<Vec3>(v.begin(), v.end());
    };
    const std::vector<Vec3> one = velocitiesOn(1);
    ASSERT_EQ(one.size(), std::size_t((kRows + 1) * kAround));
    for (const int threads : {2, 3, 5}) {
        const std::vector<Vec3> many = velocitiesOn(threads);
        for (std::size_t v = 0; v < one.size(); ++v)
            EXPECT_TRUE(many[v] == one[v]) << threads << " threads, vertex " << v;
    }
    const std::size_t top = std::size_t(kRows * kAround);
    int outward = 0;
    for (std::size_t k = 0; k < std::size_t(kAround); ++k) {
        EXPECT_EQ(one[k].z(), 0) << k;
        EXPECT_EQ(one[k].head<2>(), one[kAround + k].head<2>()) << k;
        EXPECT_EQ(one[top + k].z(), topSpeed) << k;
        EXPECT_EQ(one[top + k].head<2>(), one[top - kAround + k].head<2>()) << k;
        outward += one[k].head<2>().norm() > 0;
    }
    EXPECT_EQ(outward, kAround); // the end rings move radially, not only axially
}

} // namespace cell_servo_test
} // namespace abrade
