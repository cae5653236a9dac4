// The sphere–sphere contacts run in vectorised blocks of 64, whose touching lanes the scatter
// visits by the bits of a word (ContactStage.cpp): whatever lane, block and partition a pair
// falls in, touching or not, each sphere carries exactly the Hertz forces of its touching pairs.

#include "abrade/law/Material.hpp"
#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

} // namespace pair_contact_blocks_test
} // namespace abrade
