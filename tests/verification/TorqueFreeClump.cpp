/// Torque-free rotation of an asymmetric clump (physics.md §3): conservation of kinetic
/// energy and angular momentum over 10⁶ steps, the intermediate-axis flip against the
/// period of Euler's equations (Jacobi elliptic functions), and the stability of the
/// major and minor axes.

#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace abrade {
namespace torque_free_clump_test {

constexpr Real kSphereRadius = 5e-3, kDensity = 2650;
// |ω| ≈ 10 rad/s with dt = 1e-5 s: ω dt ≈ 1e-4 rad per step, a typical DEM rotation
// per step (a 5 mm ballast sphere at 4e-6 s turns by this at 25 rad/s).
constexpr Real kTimeStep = 1e-5;

/// Four non-overlapping spheres at (±12, 0, 0) mm and (0, ±6, 0) mm: the coordinate
/// axes are principal and the moments are exact sums (no overlap to count twice).
BodyDescription asymmetricClump() {
    BodyDescription d;
    const Real a = 12e-3, b = 6e-3;
    d.members = {{Vec3(a, 0, 0), kSphereRadius},
                 {Vec3(-a, 0, 0), kSphereRadius},
                 {Vec3(0, b, 0), kSphereRadius},
                 {Vec3(0, -b, 0), kSphereRadius}};
    const Real m = kDensity * (4.0 / 3.0) * std::numbers::pi * std::pow(kSphereRadius, 3);
    const Real own = 0.4 * m * kSphereRadius * kSphereRadius; // each sphere about its centre
    d.mass = 4 * m;
    d.principalInertia = Vec3(2 * m * b * b + 4 * own, 2 * m * a * a + 4 * own,
                              2 * m * (a * a + b * b) + 4 * own); // I1 < I2 < I3
    return d;
}

Simulation freeSimulation() {
    SimulationSettings settings;
    settings.fixedTimeStep = kTimeStep;
    return Simulation(settings);
}

MaterialId addRock(Simulation& sim) {
    return sim.addMaterial(Material{"rock", 28e9, 0.25, 0.5, kDensity, false});
}

/// Angular velocity in the body (principal) frame.
Vec3 bodyOmega(const Simulation& sim, BodyId body) {
    return sim.bodies().orientation[body].conjugate() * sim.bodies().angularVelocity[body];
}

/// World angular momentum recomputed from the orientation and ω: L = R I Rᵀ ω. Unlike
/// the stored momentum (which only torque kicks change), this sees every error of the
/// rotation update.
Vec3 momentumFromOmega(const Simulation& sim, BodyId body) {
    const Quat& q = sim.bodies().orientation[body];
    return q * Vec3(sim.bodies().principalInertia[body].cwiseProduct(bodyOmega(sim, body)));
}

TEST(TorqueFreeClump, KeepsEnergyAndMomentumOverAMillionSteps) {
    Simulation sim = freeSimulation();
    BodyDescription d = asymmetricClump();
    d.material = addRock(sim);
    d.orientation = Quat(Eigen::AngleAxis<Real>(0.7, Vec3(1, 2, 3).normalized()));
    d.angularVelocity = Vec3(3, -5, 7); // |ω| = 9.1 rad/s, generic in the body frame too
    const BodyId body = sim.addBody(d);
    ASSERT_LT(d.angularVelocity.norm() * kTimeStep, 1e-4);

    const Real energy0 = sim.stats().kineticEnergy;
    const Vec3 stored0 = sim.bodies().angularMomentum[body];
    const Vec3 momentum0 = momentumFromOmega(sim, body);
    ASSERT_LT((stored0 - momentum0).norm(), 1e-14 * momentum0.norm());
    const Vec3 bodyOmega0 = bodyOmega(sim, body);
    Real energyDrift = 0, storedDrift = 0, momentumDrift = 0, tumble = 0;
    for (int sample = 0; sample < 1000; ++sample) {
        sim.run(1000);
        energyDrift = std::max(energyDrift, std::abs(sim.stats().kineticEnergy / energy0 - 1));
        storedDrift = std::max(storedDrift, (sim.bodies().angularMomentum[body] - stored0).norm() /
                                                stored0.norm());
        momentumDrift = std::max(momentumDrift, (momentumFromOmega(sim, body) - momentum0).norm() /
                                                    momentum0.norm());
        tumble = std::max(tumble, (bodyOmega(sim, body) - bodyOmega0).norm() / bodyOmega0.norm());
    }
    EXPECT_EQ(sim.stepCount(), 1'000'000);
    EXPECT_LT(energyDrift, 1e-6);
    EXPECT_LT(storedDrift, 1e-6);
    EXPECT_LT(momentumDrift, 1e-6);
    // The body must really have tumbled: its body-frame ω went far from the initial one.
    EXPECT_GT(tumble, 0.5);
    std::printf("torque-free clump, 1e6 steps: max |dE/E| %.3g, max |dL/L| %.3g (stored) "
                "%.3g (from q, omega)\n",
                energyDrift, storedDrift, momentumDrift);
}

/// Complete elliptic integral of the first kind K(k) from the complementary modulus
/// k' = √(1−k²): K = π / (2 AGM(1, k')) (Abramowitz & Stegun 17.6).
Real ellipticK(Real complementary) {
    Real a = 1, b = complementary;
    while (std::abs(a - b) > 1e-15 * a) {
        const Real m = 0.5 * (a + b);
        b = std::sqrt(a * b);
        a = m;
    }
    return std::numbers::pi / (2 * a);
}

/// The torque-free motion of a body with I1 < I2 < I3 in Jacobi elliptic functions
/// (Landau & Lifshitz, Mechanics §37). With 2E = Σ I_i ω_i² and L² = Σ I_i² ω_i², for
/// L² > 2E I2: ω2 ∝ sn(τ, k), τ = t √((I3−I2)(L²−2E I1)/(I1 I2 I3)) and
/// k'² = 1 − k² = (I3−I1)(L²−2E I2)/((I3−I2)(L²−2E I1)); for L² < 2E I2 the roles of
/// I1 and I3 are exchanged. sn changes sign every 2K(k) of τ.
struct EllipticMotion {
    Real rate;                 ///< dτ/dt, 1/s
    Real complementaryModulus; ///< k'
    /// Time between sign changes of ω2, s.
    Real flipInterval() const { return 2 * ellipticK(complementaryModulus) / rate; }
};

EllipticMotion ellipticMotion(const Vec3& inertia, const Vec3& omega) {
    // Each invariant difference as Σ I_i (I_i − I_j) ω_i²: no cancellation near the axis.
    auto excess = [&](int j) {
        Real s = 0;
        for (int i = 0; i < 3; ++i)
            s += inertia[i] * (inertia[i] - inertia[j]) * omega[i] * omega[i];
        return s; // L² − 2E I_j
    };
    const Real i1 = inertia[0], i2 = inertia[1], i3 = inertia[2];
    if (excess(1) > 0)
        return {std::sqrt((i3 - i2) * excess(0) / (i1 * i2 * i3)),
                std::sqrt((i3 - i1) * excess(1) / ((i3 - i2) * excess(0)))};
    return {std::sqrt((i2 - i1) * -excess(2) / (i1 * i2 * i3)),
            std::sqrt((i3 - i1) * -excess(1) / ((i2 - i1) * -excess(2)))};
}

constexpr Real kOmega = 10;          // rad/s about the chosen axis: ω dt = 1e-4
constexpr Real kPerturbation = 0.01; // relative size of the other two components

/// Starts the clump spinning about body axis `axis` at kOmega with kPerturbation·kOmega
/// on the two other axes, in a generic orientation.
struct SpinningClump {
    Simulation sim = freeSimulation();
    BodyId body = 0;
    Vec3 omega0; ///< body frame

    explicit SpinningClump(int axis) {
        BodyDescription d = asymmetricClump();
        d.material = addRock(sim);
        d.orientation = Quat(Eigen::AngleAxis<Real>(1.1, Vec3(-2, 1, 4).normalized()));
        omega0 = Vec3::Constant(kPerturbation * kOmega);
        omega0[axis] = kOmega;
        d.angularVelocity = d.orientation * omega0;
        body = sim.addBody(d);
    }
    const Vec3& inertia() const { return sim.bodies().principalInertia[body]; }
};

TEST(TorqueFreeClump, IntermediateAxisFlipsWithTheEllipticPeriod) {
    SpinningClump c(1);
    const Vec3& inertia = c.inertia();
    const EllipticMotion exact = ellipticMotion(inertia, c.omega0);
    const Real interval = exact.flipInterval();
    const Real lambda = kOmega * std::sqrt((inertia[1] - inertia[0]) * (inertia[2] - inertia[1]) /
                                           (inertia[0] * inertia[2]));
    // Starting near the top of sn (τ ≈ K), ω2 changes sign at about ½ and 3/2 intervals.
    const std::int64_t steps = std::int64_t(1.7 * interval / kTimeStep);
    std::vector<Real> crossings;
    Real previous = bodyOmega(c.sim, c.body)[1], lowest = previous;
    for (std::int64_t i = 0; i < steps; ++i) {
        c.sim.step();
        const Real now = bodyOmega(c.sim, c.body)[1];
        lowest = std::min(lowest, now);
        if ((now < 0) != (previous < 0)) // linear interpolation within the step
            crossings.push_back(c.sim.time() - kTimeStep * now / (now - previous));
        previous = now;
    }
    ASSERT_EQ(crossings.size(), 2u) << "ω2 must change sign twice in 1.7 intervals";
    // It flips all the way over: ω2 reaches close to −ω2(0) (exactly −ω2(0) only at k = 1).
    EXPECT_LT(lowest, -0.99 * kOmega);
    const Real measured = crossings[1] - crossings[0];
    EXPECT_NEAR(measured / interval, 1.0, 1e-3);
    // Near the separatrix K ≈ ln(4/k') and the rate tends to λ: the linearised estimate
    // 2 ln(4/k')/λ of the interval is good to O(k'²) and O(ε²), here about 1%.
    EXPECT_NEAR(measured * lambda / (2 * std::log(4 / exact.complementaryModulus)), 1.0, 0.02);
    std::printf("intermediate-axis flip: interval %.7g s, elliptic %.7g s (relative error "
                "%.3g); linearised growth rate lambda = %.4g /s\n",
                measured, interval, measured / interval - 1, lambda);
}

/// Spin about a stable axis: the other components stay on the ellipse the invariants
/// allow, and the main one stays within O(ε²) of its initial value.
void expectStable(int axis) {
    SpinningClump c(axis);
    const Vec3& inertia = c.inertia();
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    // 2E I_a − L² = Σ_k I_k (I_a − I_k) ω_k² is conserved and only involves the two other
    // components (both terms ≥ 0 about the major axis, ≤ 0 about the minor one), so it
    // bounds each of them.
    auto term = [&](int k) { return inertia[k] * (inertia[axis] - inertia[k]); };
    const Real invariant =
        term(i) * c.omega0[i] * c.omega0[i] + term(j) * c.omega0[j] * c.omega0[j];
    Vec3 bound = Vec3::Zero();
    for (int k : {i, j})
        bound[k] = std::sqrt(invariant / term(k));
    // One period of the linearised oscillation Ω = ω √((I_a−I_i)(I_a−I_j)/(I_i I_j)).
    const Real precession = kOmega * std::sqrt(term(i) * term(j)) / (inertia[i] * inertia[j]);
    const std::int64_t steps = std::int64_t(2 * std::numbers::pi / precession / kTimeStep);
    Real mainChange = 0;
    Vec3 largest = Vec3::Zero();
    for (std::int64_t n = 0; n < steps; ++n) {
        c.sim.step();
        const Vec3 w = bodyOmega(c.sim, c.body);
        mainChange = std::max(mainChange, std::abs(w[axis] / kOmega - 1));
        largest = largest.cwiseMax(w.cwiseAbs());
    }
    EXPECT_LT(mainChange, 10 * kPerturbation * kPerturbation);
    for (int k : {i, j}) {
        // Never beyond the bound, and reaching it within the period: the full ellipse.
        EXPECT_NEAR(largest[k] / bound[k], 1.0, 1e-6) << "component " << k;
    }
    std::printf("spin about axis %d: max |dw/w| of the main component %.3g; other components "
                "peak at their invariant bounds within %.2g, %.2g\n",
                axis + 1, mainChange, largest[i] / bound[i] - 1, largest[j] / bound[j] - 1);
}

TEST(TorqueFreeClump, MinorAxisSpinIsStable) {
    expectStable(0);
}

TEST(TorqueFreeClump, MajorAxisSpinIsStable) {
    expectStable(2);
}

} // namespace torque_free_clump_test
} // namespace abrade
