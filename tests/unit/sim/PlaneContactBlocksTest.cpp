// The sphere–plane contacts run in vectorised blocks of 64 (ContactStage.cpp): whatever lane and
// block a contact falls in, touching or not, of whichever pair of materials, its load is that of
// the scalar law sphereWallStep with its own history, and a lone normal contact is Hertz's.

#include "abrade/law/HertzMindlin.hpp"
#include "abrade/law/Material.hpp"
#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace abrade {
namespace plane_contact_blocks_test {

const Material kGranite{"granite", 28e9, 0.25, 0.5, 2650, false};
const Material kSoft{"soft", 1e9, 0.3, 0.3, 1200, false};
constexpr Real kRadius = 5e-3, kTimeStep = 1e-6;
constexpr int kSpheres = 150; // three blocks: 64, 64 and 22 floor contacts, and the wall's

struct Plane {
    Vec3 point, normal;
    MaterialId material;
};

// Sphere i: 12 mm from its neighbours along y (no sphere–sphere contact), its overlap with the
// floor z = 0 between −3 and +9 µm, every fifth one also against the wall x = 0, moving up or
// down, sideways and spinning at rates that differ from sphere to sphere, so that contacts start
// and end during the run. Materials alternate.
struct Scene {
    Simulation sim;
    std::vector<Plane> planes;
    std::vector<MaterialId> sphereMaterial;

    Scene() : sim(settings()) {
        const MaterialId granite = sim.addMaterial(kGranite), soft = sim.addMaterial(kSoft);
        planes = {{Vec3::Zero(), Vec3::UnitZ(), granite}, {Vec3::Zero(), Vec3::UnitX(), soft}};
        for (const Plane& p : planes)
            sim.addPlane(p.point, p.normal, p.material);
        for (int i = 0; i < kSpheres; ++i) {
            const Real floorOverlap = ((i % 7) * 2 - 3) * 1e-6;
            const Real x = i % 5 == 0 ? kRadius - ((i % 3) * 3 - 2) * 1e-6 : 0.1;
            const MaterialId m = i % 2 == 0 ? granite : soft;
            const BodyId b = sim.addSphere(Vec3(x, 0.012 * i, kRadius - floorOverlap), kRadius, m);
            sphereMaterial.push_back(m);
            const Vec3 v(0.05 * ((i % 3) - 1), 0.03 * ((i % 4) - 1.5), 0.02 * ((i % 5) - 2));
            const Vec3 w(20.0 * ((i % 6) - 2.5), 10.0 * ((i % 5) - 2), 5.0 * ((i % 3) - 1));
            sim.setMotion(b, Motion::Prescribed, v, i % 4 == 0 ? Vec3::Zero() : w);
        }
    }

    static SimulationSettings settings() {
        SimulationSettings s;
        s.fixedTimeStep = kTimeStep;
        s.skin = 2e-3; // every floor sphere is a candidate, touching or not
        return s;
    }
};

// Each candidate's load, history (shear spring, ΣS, ΣW) and output (F_n, S, δ) after every step,
// against sphereWallStep run on the same positions with a history of its own per (sphere,
// plane), cut when the contact does not touch. The same arithmetic in another order of
// evaluation would differ by roundoff; a lane or a history out of place differs by newtons.
TEST(PlaneContactBlocks, EveryContactMatchesTheScalarLawWithItsOwnHistory) {
    Scene scene;
    Simulation& sim = scene.sim;
    std::vector<std::array<ShearHistory, 2>> history(kSpheres);
    std::vector<std::array<ContactOutput, 2>> output(kSpheres);
    std::vector<std::array<bool, 2>> wasTouching(kSpheres, {false, false});
    int touching = 0, notTouching = 0, started = 0, ended = 0;
    const auto near = [](Real a, Real b, Real scale) { return std::abs(a - b) <= 1e-12 * scale; };
    for (int step = 0; step < 300; ++step) {
        const std::vector<Vec3> position(sim.bodies().position.begin(),
                                         sim.bodies().position.end());
        sim.step();
        std::size_t candidates = 0;
        for (int i = 0; i < kSpheres; ++i) {
            Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
            for (std::size_t w = 0; w < scene.planes.size(); ++w) {
                const Plane& p = scene.planes[w];
                const Real overlap = kRadius - p.normal.dot(position[i] - p.point);
                if (overlap > -1e-3) ++candidates; // well within the skin: in the list
                ShearHistory& h = history[i][w];
                const bool touches = overlap > 0;
                if (touches != wasTouching[i][w]) ++(touches ? started : ended);
                wasTouching[i][w] = touches;
                if (!touches) {
                    h.shearForce.setZero(); // the spring is cut; ΣS and ΣW stay
                    output[i][w] = ContactOutput{};
                    if (overlap > -1e-3) ++notTouching;
                    continue;
                }
                ++touching;
                const SphereWallResponse r =
                    sphereWallStep(p.normal, overlap, kRadius, sim.bodies().velocity[i],
                                   sim.bodies().angularVelocity[i], Vec3::Zero(), kTimeStep,
                                   mixMaterials(sim.materials()[p.material],
                                                sim.materials()[scene.sphereMaterial[i]]),
                                   h);
                output[i][w] = ContactOutput{r.normalForce, r.sliding, overlap};
                force += r.force;
                torque += r.torque;
            }
            const Real scale = force.norm() + 1e-9;
            ASSERT_LT((sim.bodies().contactForce[i] - force).norm(), 1e-12 * scale)
                << "sphere " << i << ", step " << step;
            ASSERT_LT((sim.bodies().contactTorque[i] - torque).norm(), 1e-12 * scale * kRadius)
                << "sphere " << i << ", step " << step;
        }
        const ContactSet& contacts = sim.wallContacts();
        ASSERT_EQ(contacts.size(), candidates) << "step " << step;
        for (std::size_t k = 0; k < contacts.size(); ++k) {
            const int i = contacts.first[k], w = contacts.second[k];
            const ShearHistory& h = contacts.history[k];
            const ShearHistory& expected = history[std::size_t(i)][std::size_t(w)];
            const ContactOutput& o = contacts.output[k];
            const ContactOutput& expectedOut = output[std::size_t(i)][std::size_t(w)];
            const Real force = expectedOut.normalForce + 1e-9;
            const std::string where = "sphere " + std::to_string(i) + ", plane " +
                                      std::to_string(w) + ", step " + std::to_string(step);
            ASSERT_LT((h.shearForce - expected.shearForce).norm(), 1e-12 * force) << where;
            ASSERT_TRUE(
                near(h.slidingDistance, expected.slidingDistance, expected.slidingDistance + 1e-18))
                << where;
            ASSERT_TRUE(
                near(h.frictionalWork, expected.frictionalWork, expected.frictionalWork + 1e-18))
                << where;
            ASSERT_TRUE(near(o.normalForce, expectedOut.normalForce, force)) << where;
            ASSERT_TRUE(near(o.sliding, expectedOut.sliding, expectedOut.sliding + 1e-18)) << where;
            ASSERT_TRUE(near(o.overlap, expectedOut.overlap, kRadius)) << where;
        }
    }
    // The blocks held touching and untouching candidates, and contacts began and ended.
    EXPECT_GT(touching, 100 * 300);
    EXPECT_GT(notTouching, 20 * 300);
    EXPECT_GT(started, 10);
    EXPECT_GT(ended, 10);
}

// Spheres at rest pressed 1-130 µm into the floor, materials alternating, in three blocks: each
// carries F = 4/3 E* √(r δ) δ along the normal (physics.md §1, R* = r for a plane), with
// 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ and E = 2G(1 + ν), and no torque.
TEST(PlaneContactBlocks, ContactsAtRestCarryTheHertzForce) {
    Simulation sim(Scene::settings());
    const MaterialId granite = sim.addMaterial(kGranite), soft = sim.addMaterial(kSoft);
    sim.addPlane(Vec3::Zero(), Vec3::UnitZ(), granite);
    std::vector<Real> overlaps;
    for (int i = 0; i < kSpheres; ++i) {
        overlaps.push_back((1 + (i * 37) % 130) * 1e-6);
        const BodyId b = sim.addSphere(Vec3(0, 0.012 * i, kRadius - overlaps.back()), kRadius,
                                       i % 2 == 0 ? granite : soft);
        sim.setMotion(b, Motion::Prescribed);
    }
    sim.step();
    const auto compliance = [](const Material& m) {
        const Real youngs = 2 * m.shearModulus * (1 + m.poisson);
        return (1 - m.poisson * m.poisson) / youngs;
    };
    for (int i = 0; i < kSpheres; ++i) {
        const Real eStar = 1 / (compliance(kGranite) + compliance(i % 2 == 0 ? kGranite : kSoft));
        const Real hertz = 4.0 / 3.0 * eStar * std::sqrt(kRadius * overlaps[i]) * overlaps[i];
        const Vec3 f = sim.bodies().contactForce[i];
        EXPECT_NEAR(f.z(), hertz, 1e-12 * hertz) << "sphere " << i;
        EXPECT_EQ(f.x(), 0) << "sphere " << i;
        EXPECT_EQ(f.y(), 0) << "sphere " << i;
        EXPECT_EQ(sim.bodies().contactTorque[i].norm(), 0) << "sphere " << i;
    }
}

} // namespace plane_contact_blocks_test
} // namespace abrade
