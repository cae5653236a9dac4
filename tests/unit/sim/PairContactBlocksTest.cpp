// The sphere–sphere contacts run in vectorised blocks of 64, whose touching lanes the scatter
// visits by the bits of a word (ContactStage.cpp): whatever lane, block and partition a pair
// falls in, touching or not, each sphere carries exactly the Hertz forces of its touching pairs.

#include "abrade/core/SeededRandom.hpp"
#include "abrade/law/Material.hpp"
#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <vector>

namespace abrade {
namespace pair_contact_blocks_test {

const Material kGranite{"granite", 28e9, 0.25, 0.5, 2650, false};
const Material kSoft{"soft", 1e9, 0.3, 0.3, 1200, false};
constexpr Real kRadius = 5e-3;
// 700 spheres in a row along x: 699 candidate pairs, two partitions (ForcePartitions), so ten
// blocks of 64 and two short ones.
constexpr int kSpheres = 700;

// The overlap of pair (i, i + 1), between −4 and +9 µm in an irregular pattern: about a third of
// the lanes of every block do not touch, in runs of one to three.
Real pairOverlap(int i) {
    return Real((i * 7) % 13 - 4) * 1e-6;
}

Real compliance(const Material& m) {
    const Real youngs = 2 * m.shearModulus * (1 + m.poisson);
    return (1 - m.poisson * m.poisson) / youngs;
}

// Spheres at rest, one material or two alternating (the blocks' uniform and general paths), on
// one thread or two. Each touching pair pushes its spheres apart along x by
// F = 4/3 E* √(R* δ) δ with R* = r/2 and 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ (physics.md §1), δ
// measured from the positions as stored (on the axis, |Δx| is exact), and gives no torque.
TEST(PairContactBlocks, EverySphereCarriesTheHertzForcesOfItsTouchingPairs) {
    for (const bool twoMaterials : {false, true})
        for (const int threads : {1, 2}) {
            SCOPED_TRACE(::testing::Message()
                         << (twoMaterials ? "two materials, " : "one, ") << threads << " threads");
            SimulationSettings settings;
            settings.fixedTimeStep = 1e-7;
            settings.skin = 1e-3; // every neighbour a candidate, touching or not
            settings.threads = threads;
            Simulation sim(settings);
            const MaterialId granite = sim.addMaterial(kGranite),
                             soft = twoMaterials ? sim.addMaterial(kSoft) : granite;
            std::vector<const Material*> material;
            Real x = 0;
            for (int i = 0; i < kSpheres; ++i) {
                const bool isSoft = twoMaterials && i % 2 == 1;
                const BodyId b = sim.addSphere(Vec3(x, 0, 0), kRadius, isSoft ? soft : granite);
                sim.setMotion(b, Motion::Prescribed);
                material.push_back(isSoft ? &kSoft : &kGranite);
                x += 2 * kRadius - pairOverlap(i);
            }
            sim.step();
            ASSERT_EQ(sim.sphereContacts().size(), std::size_t(kSpheres - 1));
            std::vector<Real> expected(kSpheres, 0);
            int touching = 0;
            for (int i = 0; i + 1 < kSpheres; ++i) {
                const Real gap = sim.bodies().position[i + 1].x() - sim.bodies().position[i].x();
                const Real overlap = 2 * kRadius - gap;
                if (!(overlap > 0)) continue;
                ++touching;
                const Real eStar = 1 / (compliance(*material[i]) + compliance(*material[i + 1]));
                const Real hertz = 4.0 / 3.0 * eStar * std::sqrt(0.5 * kRadius * overlap) * overlap;
                expected[i] -= hertz;
                expected[i + 1] += hertz;
            }
            EXPECT_GT(touching, kSpheres / 2);
            EXPECT_LT(touching, kSpheres - 100);
            for (int i = 0; i < kSpheres; ++i) {
                const Vec3 f = sim.bodies().contactForce[i];
                const Real scale = std::abs(expected[i]) + 1e-3; // N; contacts carry ~1-100 N
                EXPECT_NEAR(f.x(), expected[i], 1e-12 * scale) << "sphere " << i;
                EXPECT_EQ(f.y(), 0) << "sphere " << i;
                EXPECT_EQ(f.z(), 0) << "sphere " << i;
                EXPECT_EQ(sim.bodies().contactTorque[i].norm(), 0) << "sphere " << i;
            }
        }
}

// Pairs of spheres apart from each other, in every direction, each sphere with its own velocity
// and spin: one step from no history gives each pair the force and torques of physics.md §1,
// computed here with vectors: F_n = 4/3 E* √(R* δ) δ along n (A to B), the spring −k_s Δu with
// k_s = 8 G* √(R* δ) and Δu the tangential part of the contact point's relative velocity times
// Δt, capped at μ F_n; the torque on each sphere is its arm (r − δ/2 along ±n) × its force. The
// lanes that carry a sphere's coordinates, velocity and spin into the law are checked in every
// direction: a swapped component moves a force out of its tolerance.
TEST(PairContactBlocks, PairsMovingInEveryDirectionCarryTheMindlinForcesAndTorquesOfAStep) {
    constexpr int kPairs = 150; // one partition of 150 pairs: blocks of 64, 64 and 22
    constexpr Real kStep = 1e-7;
    for (const bool twoMaterials : {false, true}) {
        SCOPED_TRACE(twoMaterials ? "two materials" : "one material");
        SimulationSettings settings;
        settings.fixedTimeStep = kStep;
        settings.skin = 1e-4;
        settings.gravity = Vec3::Zero();
        Simulation sim(settings);
        const MaterialId granite = sim.addMaterial(kGranite),
                         soft = twoMaterials ? sim.addMaterial(kSoft) : granite;
        const Material& second = twoMaterials ? kSoft : kGranite;
        SeededRandom random(20261225);
        struct Pair {
            Vec3 normal;
            Real overlap, ra, rb;
        };
        std::vector<Pair> pairs;
        for (int p = 0; p < kPairs; ++p) {
            // 5 cm apart on a line: no sphere reaches another pair's.
            const Vec3 centre(0.05 * p, 0, 0);
            Pair pair{random.unitVector(), random.uniform(-2e-6, 8e-6), random.uniform(4e-3, 6e-3),
                      random.uniform(4e-3, 6e-3)};
            const Vec3 other = centre + (pair.ra + pair.rb - pair.overlap) * pair.normal;
            for (const auto& [at, radius, material] :
                 {std::tuple{centre, pair.ra, granite}, std::tuple{other, pair.rb, soft}}) {
                const Vec3 velocity = random.uniform(0, 10) * random.unitVector();
                const Vec3 spin = random.uniform(0, 2000) * random.unitVector();
                BodyDescription d;
                d.members = {Sphere{Vec3::Zero(), radius}};
                d.mass = 1e-3, d.principalInertia = Vec3::Constant(1e-8);
                d.position = at, d.velocity = velocity, d.angularVelocity = spin;
                d.material = material;
                sim.addBody(d);
            }
            pairs.push_back(pair);
        }
        const std::vector<Vec3> velocity(sim.bodies().velocity.begin(),
                                         sim.bodies().velocity.end());
        const std::vector<Vec3> spin(sim.bodies().angularVelocity.begin(),
                                     sim.bodies().angularVelocity.end());
        const std::vector<Vec3> position(sim.bodies().position.begin(),
                                         sim.bodies().position.end());
        sim.step();
        ASSERT_EQ(sim.sphereContacts().size(), std::size_t(kPairs));
        const Real eStar = 1 / (compliance(kGranite) + compliance(second));
        const Real gStar = 1 / ((2 - kGranite.poisson) / kGranite.shearModulus +
                                (2 - second.poisson) / second.shearModulus);
        const Real friction = std::min(kGranite.friction, second.friction);
        int touching = 0, sliding = 0;
        for (int p = 0; p < kPairs; ++p) {
            const int a = 2 * p, b = a + 1;
            const Pair& pair = pairs[std::size_t(p)];
            const Vec3 d = position[b] - position[a];
            const Real overlap = pair.ra + pair.rb - d.norm();
            Vec3 force = Vec3::Zero(), torqueA = Vec3::Zero(), torqueB = Vec3::Zero();
            if (overlap > 0) {
                ++touching;
                const Vec3 n = d.normalized();
                const Real armA = pair.ra - 0.5 * overlap, armB = pair.rb - 0.5 * overlap;
                const Real contact = std::sqrt(pair.ra * pair.rb / (pair.ra + pair.rb) * overlap);
                const Real normal = 4.0 / 3.0 * eStar * contact * overlap;
                const Vec3 relative = velocity[b] + spin[b].cross(-armB * n) -
                                      (velocity[a] + spin[a].cross(armA * n));
                const Vec3 du = (relative - relative.dot(n) * n) * kStep;
                Vec3 shear = -8 * gStar * contact * du;
                if (shear.norm() > friction * normal) {
                    ++sliding;
                    shear *= friction * normal / shear.norm();
                }
                force = normal * n + shear;
                torqueA = (armA * n).cross(-force);
                torqueB = (-armB * n).cross(force);
            }
            const Real scale = force.norm() + 1e-6;
            const Real arm = pair.ra + pair.rb;
            const BodyStore& bodies = sim.bodies();
            EXPECT_LT((bodies.contactForce[a] + force).norm(), 1e-9 * scale) << "pair " << p;
            EXPECT_LT((bodies.contactForce[b] - force).norm(), 1e-9 * scale) << "pair " << p;
            EXPECT_LT((bodies.contactTorque[a] - torqueA).norm(), 1e-9 * scale * arm)
                << "pair " << p;
            EXPECT_LT((bodies.contactTorque[b] - torqueB).norm(), 1e-9 * scale * arm)
                << "pair " << p;
        }
        std::printf("%d touching, %d sliding\n", touching, sliding);
        // Both sides of the cap and of the touch test, in each block.
        EXPECT_GT(touching, kPairs * 6 / 10);
        EXPECT_LT(touching, kPairs * 9 / 10);
        EXPECT_GT(sliding, 10);
        EXPECT_LT(sliding, touching - 10);
    }
}

} // namespace pair_contact_blocks_test
} // namespace abrade
