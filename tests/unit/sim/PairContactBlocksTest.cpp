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
#include <string>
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

// Spring f turned with the contact (physics.md §1): its part in the plane normal to n, turned
// about n by atan(twist) (the contact's rotation over the step, twist = ½ Δt n·(ω_a + ω_b)),
// keeping |f|; written here with Eigen's rotation, apart from law::rotateShear.
Vec3 turnedSpring(const Vec3& f, const Vec3& n, Real twist) {
    const Vec3 inPlane = f - f.dot(n) * n;
    if (!(inPlane.squaredNorm() > 0)) return Vec3::Zero();
    const Vec3 turned = Eigen::AngleAxis<Real>(std::atan(twist), n) * inPlane;
    return turned * (f.norm() / turned.norm());
}

// Pairs of spheres apart from each other, in every direction, each sphere moved at its own
// velocity and spin (prescribed): over steps in which pairs come into contact, slide, stick and
// part, each pair's force, torques, spring, ΣS, ΣW, F_n and S are those of physics.md §1,
// computed here with vectors: F_n = 4/3 E* √(R* δ) δ along n (A to B); the spring carried from
// the step before, turned with the contact, less k_s Δu with k_s = 8 G* √(R* δ) and Δu the
// tangential part of the contact point's relative velocity times Δt, capped at μ F_n, the cap's
// cut S = (|F_s,trial| − μF_n)/k_s added to ΣS and μF_n S to ΣW; a pair that parts loses its
// spring and keeps ΣS and ΣW. The torque on each sphere is its arm (r − δ/2 along ±n) × its
// force. So the lanes that carry a sphere's coordinates, velocity and spin into the law, and the
// history columns it reads and writes, are checked in every direction: a swapped component moves
// a figure out of its tolerance.
TEST(PairContactBlocks, PairsMovingInEveryDirectionCarryTheMindlinForcesAndSpringsOverSteps) {
    constexpr int kPairs = 150; // one partition of 150 pairs: blocks of 64, 64 and 22
    constexpr int kSteps = 6;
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
        std::vector<Real> radius;
        for (int p = 0; p < kPairs; ++p) {
            // 5 cm apart on a line: no sphere reaches another pair's.
            const Vec3 centre(0.05 * p, 0, 0);
            const Vec3 normal = random.unitVector();
            const Real overlap = random.uniform(-2e-6, 8e-6);
            const Real ra = random.uniform(4e-3, 6e-3), rb = random.uniform(4e-3, 6e-3);
            const Vec3 other = centre + (ra + rb - overlap) * normal;
            for (const auto& [at, r, material] :
                 {std::tuple{centre, ra, granite}, std::tuple{other, rb, soft}}) {
                const BodyId body = sim.addSphere(at, r, material);
                sim.setMotion(body, Motion::Prescribed, random.uniform(0, 10) * random.unitVector(),
                              random.uniform(0, 2000) * random.unitVector());
                radius.push_back(r);
            }
        }
        const Real eStar = 1 / (compliance(kGranite) + compliance(second));
        const Real gStar = 1 / ((2 - kGranite.poisson) / kGranite.shearModulus +
                                (2 - second.poisson) / second.shearModulus);
        const Real friction = std::min(kGranite.friction, second.friction);
        struct History {
            Vec3 spring = Vec3::Zero();
            Real slide = 0, work = 0;
        };
        std::vector<History> expected(kPairs);
        int touching = 0, sliding = 0, sticking = 0, parted = 0;
        for (int step = 0; step < kSteps; ++step) {
            // The law reads the positions and velocities the step starts from.
            const BodyStore& bodies = sim.bodies();
            const std::vector<Vec3> position(bodies.position.begin(), bodies.position.end());
            const std::vector<Vec3> velocity(bodies.velocity.begin(), bodies.velocity.end());
            const std::vector<Vec3> spin(bodies.angularVelocity.begin(),
                                         bodies.angularVelocity.end());
            sim.step();
            ASSERT_EQ(sim.sphereContacts().size(), std::size_t(kPairs));
            for (int p = 0; p < kPairs; ++p) {
                const int a = 2 * p, b = a + 1;
                const Real ra = radius[std::size_t(a)], rb = radius[std::size_t(b)];
                History& h = expected[std::size_t(p)];
                const Vec3 d = position[b] - position[a];
                const Real overlap = ra + rb - d.norm();
                Vec3 force = Vec3::Zero(), torqueA = Vec3::Zero(), torqueB = Vec3::Zero();
                Real normal = 0, slid = 0;
                if (overlap > 0) {
                    ++touching;
                    const Vec3 n = d.normalized();
                    const Real armA = ra - 0.5 * overlap, armB = rb - 0.5 * overlap;
                    const Real contact = std::sqrt(ra * rb / (ra + rb) * overlap);
                    normal = 4.0 / 3.0 * eStar * contact * overlap;
                    const Vec3 relative = velocity[b] + spin[b].cross(-armB * n) -
                                          (velocity[a] + spin[a].cross(armA * n));
                    const Vec3 du = (relative - relative.dot(n) * n) * kStep;
                    const Real stiffness = 8 * gStar * contact;
                    const Real twist = 0.5 * kStep * n.dot(spin[a] + spin[b]);
                    Vec3 spring = turnedSpring(h.spring, n, twist) - stiffness * du;
                    const Real limit = friction * normal;
                    if (spring.norm() > limit) {
                        ++sliding;
                        slid = (spring.norm() - limit) / stiffness;
                        spring *= limit / spring.norm();
                    } else if (h.spring.squaredNorm() > 0) {
                        ++sticking;
                    }
                    h.spring = spring;
                    h.slide += slid;
                    h.work += limit * slid;
                    force = normal * n + spring;
                    torqueA = (armA * n).cross(-force);
                    torqueB = (-armB * n).cross(force);
                } else if (h.spring.squaredNorm() > 0) {
                    ++parted;
                    h.spring = Vec3::Zero();
                }
                const std::string where =
                    "pair " + std::to_string(p) + ", step " + std::to_string(step);
                const Real scale = force.norm() + 1e-6;
                const Real arm = ra + rb;
                EXPECT_LT((bodies.contactForce[a] + force).norm(), 1e-9 * scale) << where;
                EXPECT_LT((bodies.contactForce[b] - force).norm(), 1e-9 * scale) << where;
                EXPECT_LT((bodies.contactTorque[a] - torqueA).norm(), 1e-9 * scale * arm) << where;
                EXPECT_LT((bodies.contactTorque[b] - torqueB).norm(), 1e-9 * scale * arm) << where;
                const ContactSet& contacts = sim.sphereContacts();
                const ShearHistory carried = contacts.history[std::size_t(p)];
                const ContactOutput out = contacts.output[std::size_t(p)];
                EXPECT_LT((carried.shearForce - h.spring).norm(), 1e-9 * scale) << where;
                EXPECT_NEAR(carried.slidingDistance, h.slide, 1e-9 * h.slide + 1e-24) << where;
                EXPECT_NEAR(carried.frictionalWork, h.work, 1e-9 * h.work + 1e-24) << where;
                EXPECT_NEAR(out.normalForce, normal, 1e-9 * scale) << where;
                EXPECT_NEAR(out.sliding, slid, 1e-9 * slid + 1e-24) << where;
            }
        }
        std::printf("over %d steps: %d touching, %d sliding, %d sticking with a carried spring, "
                    "%d parting with one\n",
                    kSteps, touching, sliding, sticking, parted);
        // Both sides of the cap and of the touch test, springs carried and cut.
        EXPECT_GT(touching, kSteps * kPairs * 5 / 10);
        EXPECT_LT(touching, kSteps * kPairs * 9 / 10);
        EXPECT_GT(sliding, 10 * kSteps);
        EXPECT_GT(sticking, 10 * kSteps);
        EXPECT_GT(parted, 0);
    }
}

} // namespace pair_contact_blocks_test
} // namespace abrade
