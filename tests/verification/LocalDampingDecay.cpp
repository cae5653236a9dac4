/// Local damping (physics.md §2) on a one-degree-of-freedom Hertz oscillator: the energy
/// above equilibrium at successive turning points must fall by exactly (1−α)/(1+α), and the
/// damping work the simulation measures (Simulation::dampingWorkOfLastStep) must be the
/// energy lost.

#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace abrade {
namespace local_damping_decay_test {

// Why the ratio is exact. One degree of freedom x with a conservative force f(x) = −U'(x),
// U(x0) = 0 at the equilibrium, and local damping: m ẍ = f − α |f| sgn(ẋ). Between two
// turning points A and B, sgn(ẋ) is fixed. From A to x0 the force points along the
// motion (f ẋ > 0): the damped force is (1−α) f, so the kinetic energy at x0 is
// (1−α)(U_A − U(x0)) = (1−α) U_A. From x0 to B it opposes the motion: the damped force is
// (1+α) f, and the body stops when (1+α) U_B = (1−α) U_A. Hence
//     U_B / U_A = (1−α)/(1+α)
// for any potential, at every half cycle. Here x is the overlap δ of a sphere pressed on
// a plane by a constant force F: U(δ) = (2/5) h (δ^2.5 − δ0^2.5) − F (δ − δ0) with
// h = (4/3) E* √R* (F_n = h δ^1.5) and δ0 = (F/h)^(2/3).

constexpr Real kRadius = 0.01, kShear = 28e9, kPoisson = 0.25, kDensity = 2650;
constexpr Real kLoad = 100; // N
// δ0 = 4.7 µm, k_n(δ0) = 3.2e7 N/m on 22 g: a period of 165 µs, 1650 steps of 1e-7 s.
constexpr Real kTimeStep = 1e-7;
constexpr int kTurningPoints = 6; // after the release; α = 0.7 leaves U_6 = 3e-5 U_0

/// A damping coefficient and the overlap the clump is released from, at rest.
struct DecayCase {
    Real alpha;
    Real releaseOverlap; ///< in units of δ0
};

Real equilibriumOverlap(Real h) {
    return std::pow(kLoad / h, 2.0 / 3.0);
}

/// h = (4/3) E* √R* of the sphere on the rigid plane: E* = E/(1−ν²) of the sphere alone.
Real hertzConstant() {
    const Real eStar = 2 * kShear * (1 + kPoisson) / (1 - kPoisson * kPoisson);
    return (4.0 / 3.0) * eStar * std::sqrt(kRadius);
}

/// Two touching spheres of kRadius stacked on the z axis around `position`, with their mass
/// and principal inertia (the z axis the symmetry axis).
BodyDescription stackedPair(const Vec3& position, MaterialId material) {
    BodyDescription d;
    d.members = {{Vec3(0, 0, -kRadius), kRadius}, {Vec3(0, 0, kRadius), kRadius}};
    const Real m = kDensity * (4.0 / 3.0) * std::numbers::pi * std::pow(kRadius, 3);
    d.mass = 2 * m;
    const Real lateral = 2 * (m * kRadius * kRadius + 0.4 * m * kRadius * kRadius);
    d.principalInertia = Vec3(lateral, lateral, 2 * 0.4 * m * kRadius * kRadius);
    d.position = position;
    d.material = material;
    return d;
}

/// What a release measured: the overlaps at the turning points (the release first), and at
/// the end the overlap, the kinetic energy and the damping work summed over the steps.
struct DecayRun {
    std::vector<Real> overlaps;
    Real finalOverlap = 0, finalKineticEnergy = 0, dampingWork = 0;
};

DecayRun releasedClump(const DecayCase& c) {
    const Real release = c.releaseOverlap * equilibriumOverlap(hertzConstant());
    SimulationSettings settings;
    settings.damping = c.alpha;
    settings.fixedTimeStep = kTimeStep;
    Simulation sim(settings);
    const MaterialId rock =
        sim.addMaterial(Material{"rock", kShear, kPoisson, 0.5, kDensity, false});
    const MaterialId wall = sim.addMaterial(Material{"rigid", 0, 0, 0.5, 0, true});
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), wall);
    // Two spheres stacked on the z axis: only the lower one touches, the contact force
    // passes through the centroid, so no torque and no tangential load: one degree of
    // freedom, on the clump code path.
    const BodyId body = sim.addBody(stackedPair(Vec3(0, 0, 2 * kRadius - release), rock));
    sim.setAppliedLoad(body, Vec3(0, 0, -kLoad));
    sim.trackDampingWork(true);

    DecayRun run;
    std::vector<Real>& overlaps = run.overlaps;
    overlaps.push_back(release);
    std::vector<Real> history; // δ of every step
    while (int(overlaps.size()) <= kTurningPoints && history.size() < 100'000) {
        sim.step();
        run.dampingWork += sim.dampingWorkOfLastStep();
        EXPECT_EQ(sim.wallContacts().size(), 1u);
        history.push_back(sim.wallContacts().output[0].overlap);
        const std::size_t n = history.size();
        if (n < 3) continue;
        const Real a = history[n - 3], b = history[n - 2], c = history[n - 1];
        if ((b - a) * (c - b) >= 0) continue;
        // The rate changed sign: the extremum of the parabola through the three samples.
        overlaps.push_back(b - (c - a) * (c - a) / (8 * (c - 2 * b + a)));
    }
    const BodyStore& b = sim.bodies();
    EXPECT_EQ(b.velocity[body].head<2>().norm(), 0.0) << "the motion must stay vertical";
    EXPECT_EQ(b.angularVelocity[body].norm(), 0.0) << "no torque, no spin";
    run.finalOverlap = history.back();
    run.finalKineticEnergy = 0.5 * b.mass[body] * b.velocity[body].squaredNorm();
    return run;
}

/// U(δ) − U(δ0) of the sphere pressed by the load.
Real energyAboveEquilibrium(Real delta) {
    const Real h = hertzConstant();
    const Real delta0 = equilibriumOverlap(h);
    return 0.4 * h * (std::pow(delta, 2.5) - std::pow(delta0, 2.5)) - kLoad * (delta - delta0);
}

class LocalDampingDecay : public ::testing::TestWithParam<DecayCase> {};

TEST_P(LocalDampingDecay, TurningPointEnergyFallsByTheExactRatio) {
    const Real alpha = GetParam().alpha;
    const std::vector<Real> overlaps = releasedClump(GetParam()).overlaps;
    ASSERT_EQ(int(overlaps.size()), kTurningPoints + 1);

    const Real delta0 = equilibriumOverlap(hertzConstant());
    const auto energy = energyAboveEquilibrium;
    const Real want = (1 - alpha) / (1 + alpha);
    Real worst = 0;
    for (int i = 1; i <= kTurningPoints; ++i) {
        // Turning points alternate on either side of the equilibrium.
        EXPECT_EQ(overlaps[i] > delta0, i % 2 == 1) << "turning point " << i;
        ASSERT_GT(overlaps[i], 0) << "the contact must stay closed";
        const Real ratio = energy(overlaps[i]) / energy(overlaps[i - 1]);
        worst = std::max(worst, std::abs(ratio / want - 1));
        EXPECT_NEAR(ratio / want, 1.0, 0.01) << "half cycle " << i;
    }
    std::printf("local damping alpha = %.1f: U ratio at %d turning points within %.3g of "
                "(1-alpha)/(1+alpha) = %.6f\n",
                alpha, kTurningPoints, worst, want);
}

// Energy balance: what the release had above the equilibrium and is no longer there, as
// potential or kinetic energy, is what the damping took out. Measured: within 4e-7 at
// α = 0.7 and 0.3; with the damping load's work taken against the on-step velocity estimate
// (v + ½ a Δt, the one that sets its sign) instead of the mean velocity over the step, 3e-3.
TEST_P(LocalDampingDecay, TheDampingWorkIsTheEnergyLost) {
    const DecayRun run = releasedClump(GetParam());
    const Real lost = energyAboveEquilibrium(run.overlaps.front()) -
                      energyAboveEquilibrium(run.finalOverlap) - run.finalKineticEnergy;
    if (GetParam().alpha == 0) {
        EXPECT_EQ(run.dampingWork, 0.0);
        return;
    }
    std::printf("alpha = %.1f: damping work %.6g J, energy lost %.6g J (%.2g)\n", GetParam().alpha,
                run.dampingWork, lost, run.dampingWork / lost - 1);
    EXPECT_NEAR(run.dampingWork / lost, 1.0, 1e-5);
}

// Under a constant load F from rest, with no contact, the damping takes α|F| all the way
// (the velocity never changes sign): the body accelerates at (1−α)F/m, and over t the damping
// takes α F · ½ (1−α)(F/m) t², which the leapfrog's mean velocities sum to exactly. The same
// for a torque T about a principal axis with I for m. This covers the paths the oscillator
// does not: a lone sphere (translation and rotation) and a clump's rotation.
TEST(LocalDampingWork, UnderAConstantLoadTheDampingTakesAlphaOfItsWork) {
    constexpr Real alpha = 0.7, dt = 1e-6, force = 2.0, torque = 3e-3;
    constexpr int steps = 1000;
    SimulationSettings settings;
    settings.damping = alpha;
    settings.fixedTimeStep = dt;
    Simulation sim(settings);
    const MaterialId rock =
        sim.addMaterial(Material{"rock", kShear, kPoisson, 0.5, kDensity, false});
    // Far apart: no contact. The clump's torque is about its principal z axis.
    const BodyId sphere = sim.addSphere(Vec3::Zero(), kRadius, rock);
    const BodyId clump = sim.addBody(stackedPair(Vec3(1, 0, 0), rock));
    sim.setAppliedLoad(sphere, Vec3(force, 0, 0), Vec3(0, torque, 0));
    sim.setAppliedLoad(clump, Vec3::Zero(), Vec3(0, 0, torque));
    sim.trackDampingWork(true);
    Real work = 0;
    for (int i = 0; i < steps; ++i) {
        sim.step();
        work += sim.dampingWorkOfLastStep();
    }
    ASSERT_EQ(sim.sphereContacts().size(), 0u);
    const Real t = steps * dt;
    const auto taken = [&](Real load, Real inertia) {
        return alpha * load * 0.5 * (1 - alpha) * load / inertia * t * t;
    };
    const Real sphereInertia = 0.4 * sim.bodies().mass[sphere] * kRadius * kRadius;
    const Real want = taken(force, sim.bodies().mass[sphere]) + taken(torque, sphereInertia) +
                      taken(torque, sim.bodies().principalInertia[clump].z());
    std::printf("constant loads: damping work %.9g J against %.9g J (%.2g)\n", work, want,
                work / want - 1);
    EXPECT_NEAR(work / want, 1.0, 1e-9);
}

// Released just touching (δ = 0). The control α = 0 keeps its energy (ratio 1), so it
// would come back to δ = 0 and leave the plane: it starts at δ0/2 instead.
INSTANTIATE_TEST_SUITE_P(Alpha, LocalDampingDecay,
                         ::testing::Values(DecayCase{0.7, 0.0}, DecayCase{0.3, 0.0},
                                           DecayCase{0.0, 0.5}));

} // namespace local_damping_decay_test
} // namespace abrade
