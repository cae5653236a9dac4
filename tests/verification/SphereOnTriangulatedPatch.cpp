/// A sphere on a flat triangulated patch must feel what it feels on an analytical plane of
/// the same material: the same Hertz normal force over a face, an edge or a vertex; no jump
/// in normal or tangential force as it slides or rolls across edges (the shear spring is
/// handed on from face to edge to face, and across contact-list rebuilds); and a patch moving
/// under it drags it by friction, from the velocities of its vertices, as a moving plane does.
/// Each case runs the same motion twice, once on the patch and once on the plane, and
/// compares step by step.

#include "abrade/contact/SphereMeshContacts.hpp"
#include "abrade/sim/Simulation.hpp"

#include "../unit/contact/MeshFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace abrade {
namespace sphere_on_triangulated_patch_test {

// Granite-like particles and walls of the same material (physics.md §1, §6).
const Material kGranite{"granite", 28e9, 0.25, 0.5, 2650, false};
constexpr Real kRadius = 10e-3;  // sphere, m
constexpr Real kCell = 8e-3;     // patch grid cell: triangles 8 mm × 8 mm / 2
constexpr Real kTimeStep = 1e-6; // s, a tenth of the Rayleigh step (10.5 µs)
// Mesh and plane must agree to this, relative to the load, for the same prescribed motion.
// The differences are the roundoff of the closest-point distance, ~ε·X (X the coordinates,
// up to 1 m here) over the overlap (2e-5 m): 1e-11, so 1e-9 leaves a margin and still
// catches any lost spring (a jump of μF_n) or any force counted twice.
constexpr Real kAgreement = 1e-9;

/// The tolerance of a comparison of two *free* motions, relative to the load: the two runs
/// see contact geometry that differs by roundoff ε·X each step, their positions drift apart
/// as a random walk (ε·X·√steps), and a Hertz–Mindlin contact turns a position difference
/// into a force difference of about (k/F)·Δx ≈ 1.5 Δx/δ (k_n/F_n = 1.5/δ, k_s/F_n ≈ 1.3/δ).
/// Ten times that estimate, and never below kAgreement. A lost spring is still a jump of
/// μF_n = 0.5 of the load.
Real freeMotionTolerance(Real coordinates, Real overlap, int steps) {
    const Real drift = std::numeric_limits<Real>::epsilon() * coordinates * std::sqrt(steps);
    return std::max(kAgreement, 10 * 1.5 * drift / overlap);
}

/// Where the patch (built in z = 0) and its plane are: world = rotation · local + shift.
struct Frame {
    std::string name;
    Mat3 rotation;
    Vec3 shift;

    Vec3 normal() const { return rotation * Vec3::UnitZ(); }
    Vec3 point(const Vec3& local) const { return rotation * local + shift; }
    Vec3 direction(const Vec3& local) const { return rotation * local; }
};

std::vector<Frame> frames() {
    return {{"flat", Mat3::Identity(), Vec3::Zero()},
            {"turned", test::genericRotation(), Vec3(0.37, -0.81, 0.52)}};
}

enum class WallKind { Plane, Mesh };

/// A patch of 24 × 24 cells (±96 mm) with vertices of valence 4 and 8, or the plane it lies
/// in, and one sphere of radius kRadius at `centre` (world).
struct Scene {
    Simulation sim;
    BodyId sphere = 0;

    Scene(WallKind kind, const Frame& frame, const Vec3& centre, const Vec3& velocity)
        : sim(settings()) {
        const MaterialId granite = sim.addMaterial(kGranite);
        if (kind == WallKind::Plane)
            sim.addPlane(frame.shift, frame.normal(), granite);
        else
            sim.addMesh(test::transformed(test::flatGrid(-12, 12, -12, 12, kCell), frame.rotation,
                                          frame.shift),
                        granite);
        sphere = sim.addSphere(centre, kRadius, granite, velocity);
    }

    static SimulationSettings settings() {
        SimulationSettings s;
        s.fixedTimeStep = kTimeStep;
        return s;
    }
    const Vec3& force() const { return sim.bodies().contactForce[std::size_t(sphere)]; }
    const Vec3& torque() const { return sim.bodies().contactTorque[std::size_t(sphere)]; }
    const Vec3& position() const { return sim.bodies().position[std::size_t(sphere)]; }
    const Vec3& velocity() const { return sim.bodies().velocity[std::size_t(sphere)]; }
    const Vec3& spin() const { return sim.bodies().angularVelocity[std::size_t(sphere)]; }
};

/// E* of granite on granite: G/(1 − ν) (docs/engine.md).
Real effectiveModulus() {
    return kGranite.shearModulus / (1 - kGranite.poisson);
}

/// Hertz normal force of a sphere on a wall of its own material, R* = r (physics.md §1).
Real hertzForce(Real overlap) {
    return (4.0 / 3.0) * effectiveModulus() * std::sqrt(kRadius) * std::pow(overlap, 1.5);
}

/// The overlap at which the Hertz force equals `load`.
Real equilibriumOverlap(Real load) {
    return std::pow(load / ((4.0 / 3.0) * effectiveModulus() * std::sqrt(kRadius)), 2.0 / 3.0);
}

struct PatchPoint {
    std::string name;
    Vec3 local;          // in the patch plane z = 0
    MeshFeature feature; // what the point is on (a face point may be reported for an edge)
};

// Prescribed approach along −n at 10 mm/s for 2000 steps (20 µm, δ/r = 2e-3), then hold.
TEST(SphereOnTriangulatedPatch, NormalForceIsTheSameOverFacesEdgesAndVerticesAsOnAPlane) {
    const std::vector<PatchPoint> points{
        {"face interior", Vec3(2.9e-3, 1.3e-3, 0), MeshFeature::Face},
        {"grid edge", Vec3(4e-3, 0, 0), MeshFeature::Edge},
        {"diagonal edge", Vec3(4e-3, 4e-3, 0), MeshFeature::Edge},
        {"vertex of valence 8", Vec3(0, 0, 0), MeshFeature::Vertex},
        {"vertex of valence 4", Vec3(8e-3, 0, 0), MeshFeature::Vertex}};
    constexpr Real kSpeed = 0.01;
    constexpr int kApproach = 2000, kHold = 100;
    Real worstPlane = 0, worstHertz = 0;
    for (const Frame& frame : frames()) {
        for (const PatchPoint& p : points) {
            Real normalForce[2] = {0, 0};
            Vec3 finalPosition[2];
            for (const WallKind kind : {WallKind::Plane, WallKind::Mesh}) {
                const Vec3 start = frame.point(p.local) + kRadius * frame.normal();
                Scene scene(kind, frame, start, Vec3::Zero());
                scene.sim.setMotion(scene.sphere, Motion::Prescribed, -kSpeed * frame.normal());
                scene.sim.run(kApproach);
                scene.sim.setMotion(scene.sphere, Motion::Prescribed, Vec3::Zero());
                scene.sim.run(kHold);
                const int k = kind == WallKind::Mesh;
                finalPosition[k] = scene.position();
                if (kind == WallKind::Plane) {
                    ASSERT_EQ(scene.sim.wallContacts().size(), 1u);
                    normalForce[k] = scene.sim.wallContacts().output[0].normalForce;
                } else {
                    const MeshContactList& list = scene.sim.meshContacts();
                    ASSERT_EQ(list.contactCount(), 1u) << frame.name << ", " << p.name;
                    normalForce[k] = list.contacts(0)[0].output.normalForce;
                    // The contact is where it was meant to be: on that face, edge or vertex.
                    const MeshWall& wall = scene.sim.meshes()[0];
                    std::vector<MeshContact> found =
                        test::contactsWithAll(wall.mesh, wall.topology, scene.position(), kRadius);
                    ASSERT_EQ(found.size(), 1u);
                    // (1e-12 m: the roundoff of 2000 prescribed steps at coordinates ~1 m.)
                    EXPECT_LT((found[0].point - frame.point(p.local)).norm(), 1e-12)
                        << frame.name << ", " << p.name;
                    if (p.feature == MeshFeature::Face) {
                        EXPECT_EQ(found[0].feature, p.feature);
                    }
                }
                // Pure normal approach: the shear force is roundoff.
                EXPECT_LT(
                    (scene.force() - scene.force().dot(frame.normal()) * frame.normal()).norm(),
                    1e-12 * scene.force().norm());
            }
            // Same prescribed steps, same position, to the bit.
            ASSERT_EQ(finalPosition[0], finalPosition[1]);
            const Real overlap =
                kRadius - frame.normal().dot(finalPosition[1] - frame.point(p.local));
            ASSERT_NEAR(overlap, kApproach * kSpeed * kTimeStep, 1e-12);
            const Real hertz = hertzForce(overlap);
            const Real vsPlane = std::abs(normalForce[1] / normalForce[0] - 1);
            const Real vsHertz = std::abs(normalForce[1] / hertz - 1);
            worstPlane = std::max(worstPlane, vsPlane);
            worstHertz = std::max(worstHertz, vsHertz);
            EXPECT_LT(vsPlane, kAgreement) << frame.name << ", " << p.name;
            EXPECT_LT(vsHertz, kAgreement) << frame.name << ", " << p.name;
        }
    }
    std::printf("normal force on the patch over faces, edges, vertices: max relative difference "
                "%.2e from the plane, %.2e from Hertz (tolerance %.0e)\n",
                worstPlane, worstHertz, kAgreement);
}

/// Step-by-step comparison of the contact loads of two runs, relative to a load scale.
struct Comparison {
    Real worstForce = 0;  // max |F_patch − F_plane| / scale
    Real worstTorque = 0; // max |T_patch − T_plane| / (scale · r)
    void add(const Scene& plane, const Scene& patch, Real scale) {
        worstForce = std::max(worstForce, (patch.force() - plane.force()).norm() / scale);
        worstTorque =
            std::max(worstTorque, (patch.torque() - plane.torque()).norm() / (scale * kRadius));
    }
};

// Prescribed sliding with spin at constant overlap, starting 2 µm before a grid line, along a
// line through a vertex of valence 4 that crosses grid lines and diagonals: the first edge is
// crossed while the spring is still loading, the later ones while it slides; the skin (1 mm)
// is crossed about 80 times.
TEST(SphereOnTriangulatedPatch, SlidingAcrossEdgesUnderLoadMatchesThePlane) {
    constexpr Real kOverlap = 2e-5, kSpeed = 0.2;
    constexpr int kSteps = 200000; // 40 mm
    const Vec3 along = Vec3(1, 0.6, 0).normalized();
    // On the line y = 0.6 (x − 8 mm), through the vertex (8 mm, 0).
    const Vec3 startLocal(-8e-3 - 2e-6, 0.6 * (-16e-3 - 2e-6), 0);
    for (const Frame& frame : frames()) {
        const Vec3 n = frame.normal(), d = frame.direction(along);
        const Vec3 start = frame.point(startLocal) + (kRadius - kOverlap) * n;
        // Half rolling (slip speed v/2) and a twist about the normal.
        const Vec3 spin = 0.5 * (kSpeed / kRadius) * n.cross(d) + 2.0 * n;
        Scene plane(WallKind::Plane, frame, start, Vec3::Zero());
        Scene patch(WallKind::Mesh, frame, start, Vec3::Zero());
        for (Scene* s : {&plane, &patch})
            s->sim.setMotion(s->sphere, Motion::Prescribed, kSpeed * d, spin);
        const Real load = hertzForce(kOverlap);
        Comparison cmp;
        int triangleChanges = 0;
        bool firstChangeWhileSticking = false;
        std::int32_t lastTriangle = -1;
        for (int i = 0; i < kSteps; ++i) {
            plane.sim.step();
            patch.sim.step();
            cmp.add(plane, patch, load);
            ASSERT_EQ(patch.sim.meshContacts().contactCount(), 1u) << "step " << i;
            const MeshWallContact& c = patch.sim.meshContacts().contacts(0)[0];
            if (c.triangle != lastTriangle && lastTriangle >= 0) {
                const Real limit = kGranite.friction * c.output.normalForce;
                const Real spring = c.history.shearForce.norm();
                if (triangleChanges == 0)
                    firstChangeWhileSticking = spring > 0.1 * limit && spring < 0.9 * limit;
                ++triangleChanges;
            }
            lastTriangle = c.triangle;
        }
        EXPECT_TRUE(firstChangeWhileSticking) << frame.name;
        EXPECT_GE(triangleChanges, 10) << frame.name;
        EXPECT_GE(patch.sim.buildCount(), 40) << frame.name;
        EXPECT_EQ(patch.sim.buildCount(), plane.sim.buildCount()) << frame.name;
        // At the end the contact slides: |F_s| = μ F_n.
        const Vec3 f = patch.force();
        const Real fn = f.dot(n);
        EXPECT_NEAR((f - fn * n).norm(), kGranite.friction * fn, 1e-9 * fn);
        EXPECT_LT(cmp.worstForce, kAgreement) << frame.name;
        EXPECT_LT(cmp.worstTorque, kAgreement) << frame.name;
        std::printf("sliding over %d triangle changes, %lld builds (%s): max |dF|/F_n %.2e, "
                    "max |dT|/(F_n r) %.2e (tolerance %.0e)\n",
                    triangleChanges, static_cast<long long>(patch.sim.buildCount()),
                    frame.name.c_str(), cmp.worstForce, cmp.worstTorque, kAgreement);
    }
}

/// Mean of a series over its last `window` entries.
Real tailMean(const std::vector<Real>& series, std::size_t window) {
    Real sum = 0;
    for (std::size_t i = series.size() - window; i < series.size(); ++i)
        sum += series[i];
    return sum / Real(window);
}

// A free sphere under a constant load P, launched without spin, across about 40 edges: it
// slides for 32 µs, then rolls at 5/7 of its initial speed (friction spins it up; angular
// momentum about the contact point is conserved). No damping: once rolling, the Mindlin
// spring and the sphere oscillate (period 85 µs, ±0.2 m/s), so the rolling speed is the mean
// over the last 20 ms (235 periods: the oscillation leaves < 1e-3 in the mean).
TEST(SphereOnTriangulatedPatch, FreeSphereRollingOverEdgesMatchesThePlane) {
    constexpr Real kLoad = 100, kSpeed = 0.5;
    constexpr int kSteps = 60000, kWindow = 20000; // 60 ms, 21 mm of rolling
    const Vec3 along = Vec3(1, 0.37, 0).normalized();
    const Real overlap = equilibriumOverlap(kLoad);
    for (const Frame& frame : frames()) {
        const Vec3 n = frame.normal(), d = frame.direction(along);
        const Vec3 start = frame.point(-10e-3 * along) + (kRadius - overlap) * n;
        Scene plane(WallKind::Plane, frame, start, kSpeed * d);
        Scene patch(WallKind::Mesh, frame, start, kSpeed * d);
        for (Scene* s : {&plane, &patch})
            s->sim.setAppliedLoad(s->sphere, -kLoad * n);
        Comparison cmp;
        Real worstPosition = 0;
        std::vector<Real> speed, slip;
        for (int i = 0; i < kSteps; ++i) {
            plane.sim.step();
            patch.sim.step();
            cmp.add(plane, patch, kLoad);
            worstPosition = std::max(worstPosition, (patch.position() - plane.position()).norm());
            speed.push_back(patch.velocity().dot(d) / kSpeed);
            // Velocity of the contact point, v − ω × (r n): zero when rolling.
            slip.push_back((patch.velocity() - patch.spin().cross(kRadius * n)).dot(d) / kSpeed);
        }
        const Real rolling = tailMean(speed, kWindow), meanSlip = tailMean(slip, kWindow);
        EXPECT_NEAR(rolling, 5.0 / 7.0, 1e-3) << frame.name;
        EXPECT_NEAR(meanSlip, 0, 1e-3) << frame.name;
        const Real tolerance = freeMotionTolerance(frame.shift.norm() + 0.1, overlap, kSteps);
        EXPECT_LT(cmp.worstForce, tolerance) << frame.name;
        EXPECT_LT(cmp.worstTorque, tolerance) << frame.name;
        EXPECT_LT(worstPosition, kAgreement * kRadius) << frame.name;
        std::printf("rolling (%s): mean v/v0 %.6f (5/7 = %.6f), mean slip %.1e, max |dF|/P "
                    "%.2e, max |dT|/(P r) %.2e (tolerance %.1e), max |dx|/r %.2e\n",
                    frame.name.c_str(), rolling, 5.0 / 7.0, meanSlip, cmp.worstForce,
                    cmp.worstTorque, tolerance, worstPosition / kRadius);
    }
}

// A sphere at rest under a load P on a patch whose vertices all move at V: friction
// accelerates it at μP/m while it slides (0.64 ms), then it rolls on the moving surface at
// 2V/7 (angular momentum about the contact point is conserved in the wall frame), again
// with a spring oscillation (period 0.18 ms, ±16 %): mean over the last 5 ms (27 periods).
TEST(SphereOnTriangulatedPatch, MovingPatchDragsASphereLikeAMovingPlane) {
    constexpr Real kLoad = 1, kWallSpeed = 0.1;
    constexpr int kSteps = 10000, kWindow = 5000, kEarly = 300; // early: 0.3 ms, still sliding
    const Real overlap = equilibriumOverlap(kLoad);
    for (const Frame& frame : frames()) {
        const Vec3 n = frame.normal(), d = frame.direction(Vec3(0.6, 0.8, 0));
        const Vec3 start = frame.point(Vec3(1e-3, 2e-3, 0)) + (kRadius - overlap) * n;
        Scene plane(WallKind::Plane, frame, start, Vec3::Zero());
        Scene patch(WallKind::Mesh, frame, start, Vec3::Zero());
        plane.sim.setPlaneVelocity(0, kWallSpeed * d);
        const std::vector<Vec3> velocities(patch.sim.meshVertices(0).size(), kWallSpeed * d);
        patch.sim.setMeshVertexVelocities(0, velocities);
        for (Scene* s : {&plane, &patch})
            s->sim.setAppliedLoad(s->sphere, -kLoad * n);
        const Real mass = patch.sim.bodies().mass[0];
        Comparison cmp;
        Real worstVelocity = 0;
        std::vector<Real> speed;
        for (int i = 0; i < kSteps; ++i) {
            plane.sim.step();
            patch.sim.step();
            cmp.add(plane, patch, kLoad);
            worstVelocity = std::max(worstVelocity, (patch.velocity() - plane.velocity()).norm());
            speed.push_back(patch.velocity().dot(d) / kWallSpeed);
        }
        const Real sliding = kGranite.friction * kLoad / mass * (kEarly * kTimeStep);
        const Real early = speed[kEarly - 1] * kWallSpeed / sliding;
        EXPECT_NEAR(early, 1, 0.01) << frame.name;
        const Real rolling = tailMean(speed, kWindow);
        EXPECT_NEAR(rolling, 2.0 / 7.0, 0.01 * 2.0 / 7.0) << frame.name;
        // The patch moved by kSteps·V·Δt, vertex by vertex (to the roundoff of the sums).
        const Vec3 moved = patch.sim.meshVertices(0)[0] - frame.point(Vec3(-12, -12, 0) * kCell);
        EXPECT_LT((moved - kSteps * kTimeStep * kWallSpeed * d).norm(),
                  kSteps * std::numeric_limits<Real>::epsilon() * 2);
        const Real tolerance = freeMotionTolerance(frame.shift.norm() + 0.1, overlap, kSteps);
        EXPECT_LT(cmp.worstForce, tolerance) << frame.name;
        EXPECT_LT(worstVelocity, kAgreement * kWallSpeed) << frame.name;
        std::printf("moving patch (%s): early v / (mu P t / m) %.5f, mean v/V %.5f (2/7 = "
                    "%.5f), max |dF|/P %.2e (tolerance %.1e), max |dv|/V %.2e\n",
                    frame.name.c_str(), early, rolling, 2.0 / 7.0, cmp.worstForce, tolerance,
                    worstVelocity / kWallSpeed);
    }
}

} // namespace sphere_on_triangulated_patch_test
} // namespace abrade
