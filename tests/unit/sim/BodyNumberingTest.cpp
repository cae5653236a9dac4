/// The engine's results do not depend on how the bodies are numbered, beyond the order of the
/// sums over a sphere's contacts: what `abrade bench` relies on when it numbers a state's
/// spheres along bisectionOrder (core/SpatialOrder.hpp) instead of in the file's order.

#include "abrade/core/SeededRandom.hpp"
#include "abrade/core/SpatialOrder.hpp"
#include "abrade/sim/Simulation.hpp"
#include "support/SimulationFixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace abrade {
namespace body_numbering_test {

// A packing squeezed in a closed box of six planes, numbered layer by layer like the bench
// states: 8 × 8 × 3 spheres of radius 5.6–6.0 mm on a lattice of 11.4 mm, jittered by 0.1 mm,
// 5.8 mm from the walls, so that neighbours and walls overlap by up to about 0.7 mm and push
// each other about, the contacts lasting.
constexpr Real kCell = 11.4e-3, kMargin = 5.8e-3;
constexpr int kSide = 8, kLayers = 3;

struct Packing {
    std::vector<Vec3> centres;
    std::vector<Real> radii;
};

Packing squeezedLattice() {
    Packing p;
    SeededRandom random(2026122533);
    for (int z = 0; z < kLayers; ++z)
        for (int y = 0; y < kSide; ++y)
            for (int x = 0; x < kSide; ++x) {
                p.centres.push_back(Vec3::Constant(kMargin) + kCell * Vec3(x, y, z) +
                                    0.1e-3 * random.unitVector());
                p.radii.push_back(random.uniform(5.6e-3, 6.0e-3));
            }
    return p;
}

// Runs the packing with its spheres added in `order` and returns each sphere's final centre,
// indexed as in the packing, and the number of touching contacts.
std::pair<std::vector<Vec3>, std::size_t> run(const Packing& p,
                                              const std::vector<std::int32_t>& order) {
    SimulationSettings settings = test::fixedSkinAndStep(0.5e-3, 2e-7);
    settings.gravity = Vec3(0, 0, -9.81);
    settings.damping = 0.7;
    Simulation sim(settings);
    const MaterialId m = sim.addMaterial(test::granite());
    const Real side = 2 * kMargin + (kSide - 1) * kCell;
    const Real height = 2 * kMargin + (kLayers - 1) * kCell;
    for (const std::int32_t i : order)
        sim.addSphere(p.centres[std::size_t(i)], p.radii[std::size_t(i)], m);
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), m);
    sim.addPlane(Vec3::Zero(), Vec3(1, 0, 0), m);
    sim.addPlane(Vec3(side, 0, 0), Vec3(-1, 0, 0), m);
    sim.addPlane(Vec3::Zero(), Vec3(0, 1, 0), m);
    sim.addPlane(Vec3(0, side, 0), Vec3(0, -1, 0), m);
    sim.addPlane(Vec3(0, 0, height), Vec3(0, 0, -1), m);
    sim.run(300);
    std::vector<Vec3> centre(p.centres.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        centre[std::size_t(order[k])] = sim.bodies().position[k];
    return {centre, sim.stats().sphereContacts};
}

TEST(BodyNumbering, TheMotionDoesNotDependOnTheNumbering) {
    const Packing p = squeezedLattice();
    std::vector<std::int32_t> layers(p.centres.size());
    for (std::size_t i = 0; i < layers.size(); ++i)
        layers[i] = std::int32_t(i);
    const std::vector<std::int32_t> bisection = bisectionOrder(p.centres);
    ASSERT_NE(bisection, layers);
    const auto [inLayers, contactsInLayers] = run(p, layers);
    const auto [bisected, contactsBisected] = run(p, bisection);
    EXPECT_EQ(contactsBisected, contactsInLayers);
    Real moved = 0, apart = 0;
    for (std::size_t i = 0; i < p.centres.size(); ++i) {
        moved = std::max(moved, (inLayers[i] - p.centres[i]).norm());
        apart = std::max(apart, (bisected[i] - inLayers[i]).norm());
    }
    // The spheres moved by most of their overlaps (0.43 mm at most), and the two numberings
    // agree to rounding: the order of the sums changes the last bits (a position of 5 cm is
    // 7e-18 m to a bit), which the packing grows step by step (apart 5e-17 m after 300
    // steps, 1e-14 after 1000, 7e-10 after 2000: hence 300). A sphere given another's force,
    // or a pair counted twice or missed, would move it by about as much as the spheres moved.
    EXPECT_GT(moved, 1e-5);
    EXPECT_LT(apart, 1e-9 * moved);
    std::printf("%zu contacts; largest move %.3g m, largest difference between the numberings "
                "%.3g m\n",
                contactsInLayers, moved, apart);
}

} // namespace body_numbering_test
} // namespace abrade
