// The membrane servo on one sphere touching a membrane facet lightly. Its inward caps: the
// facet's three vertices, far underloaded, move in at the contact speed in a shear test and at
// the wrapping speed in an isotropic stage (wrappingSettings); the vertices without contacts
// wrap in at the wrapping speed in both. Its follow speed: a sphere moving at v and spinning at
// ω adds (v + ω × r) · n, the normal speed of its surface at the contact, to the speed of each
// vertex of the touched facet, and nothing to the others. With many contacts, the velocities
// are the same to the last bit on one and on two threads (a summation order that changed
// with the threads fails it at 24 vertices: tried).

#include "abrade/lab/CellServo.hpp"
#include "abrade/sim/ParallelFor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(MembraneServo, ItsVelocitiesDoNotDependOnTheNumberOfThreads) {
    TriaxialCell cellOne, cellTwo;
    Simulation one = pressedMembrane(1, cellOne);
    Simulation two = pressedMembrane(2, cellTwo);
    ASSERT_GE(two.meshContacts().groupCount(), kSerialBelow); // the loop goes parallel
    ASSERT_EQ(two.meshContacts().contactCount(), std::size_t(two.meshContacts().groupCount()));
    const ServoSettings settings;
    // Below the contacts' loads: the touched vertices move out, where the servo has no cap.
    const Real pressure = 1;
    MembraneServo(cellOne, settings).drive(one, pressure, 0);
    MembraneServo(cellTwo, settings).drive(two, pressure, 0);
    const auto& velocitiesOne = one.meshes()[std::size_t(cellOne.membrane)].vertexVelocities;
    const auto& velocitiesTwo = two.meshes()[std::size_t(cellTwo.membrane)].vertexVelocities;
    ASSERT_EQ(velocitiesOne.size(), velocitiesTwo.size());
    std::size_t following = 0; // vertices whose speed is neither cap: they follow a contact
    for (std::size_t v = 0; v < velocitiesOne.size(); ++v) {
        EXPECT_TRUE(velocitiesOne[v] == velocitiesTwo[v]) << v;
        const Real speed = velocitiesOne[v].norm();
        following += std::abs(speed - settings.membraneContactSpeed) > 1e-9 &&
                     std::abs(speed - settings.membraneWrapSpeed) > 1e-9;
    }
    EXPECT_GT(following, std::size_t(kAround));
}

} // namespace cell_servo_test
} // namespace abrade
