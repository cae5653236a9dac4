#include "abrade/wear/ClumpWear.hpp"

#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"
#include "abrade/shape/UnionMassProperties.hpp"
#include "support/SimulationFixtures.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

namespace clump_wear_test {

using namespace abrade;

using test::granite;

// A soft rock for the sliding tests: its Hertz overlap under the load (0.6 mm) is large
// against the depth a recession event takes off (a few µm), so the load stays steady.
Material softRock() {
    return Material{"soft", 28e6, 0.25, 0.5, 2650, false};
}

BodyDescription clumpOf(std::vector<Sphere> members, Real density, const Vec3& position) {
    const MassProperties props = unionMassProperties(members, density);
    // Members in the principal frame, origin at the centroid.
    for (Sphere& m : members)
        m.centre = props.principalAxes.transpose() * (m.centre - props.centroid);
    BodyDescription d;
    d.members = members;
    d.mass = props.mass;
    d.principalInertia = props.principalMoments;
    d.position = position + props.centroid;
    d.orientation = Quat(props.principalAxes);
    return d;
}

/// A two-sphere clump (a small sphere below a larger parent) sliding at constant speed
/// across a large fixed sphere, its height servo-controlled to a constant normal force.
struct SlidingPair {
    static constexpr Real kLoad = 50;      // N
    static constexpr Real kSpeed = 0.1;    // m/s
    static constexpr Real kDistance = 5e-3; // m
    Simulation sim{SimulationSettings{}};
    BodyId slider = -1, base = -1;

    explicit SlidingPair(int threads = 1) : sim(settings(threads)) {
        const MaterialId m = sim.addMaterial(softRock());
        base = sim.addSphere(Vec3(0, 0, -1.0), 1.0, m);
        sim.setMotion(base, Motion::Fixed);
        // Worn sphere r = 5 mm, bottom at z = 0 less a small overlap; parent r = 8 mm above.
        BodyDescription d =
            clumpOf({Sphere{Vec3(0, 0, 0.005 - 1e-6), 0.005}, Sphere{Vec3(0, 0, 0.012), 0.008}},
                    2650, Vec3(-0.5 * kDistance, 0, 0));
        d.material = m;
        slider = sim.addBody(d);
    }
    static SimulationSettings settings(int threads) {
        SimulationSettings s;
        s.threads = threads;
        return s;
    }
    /// Normal force on the slider now, N.
    Real normalForce() const {
        Real f = 0;
        const ContactSet& c = sim.sphereContacts();
        for (std::size_t k = 0; k < c.size(); ++k)
            f += c.output[k].normalForce;
        return f;
    }
    /// Sets the slider's velocity for the next step: kSpeed along x, and a vertical
    /// correction that closes 20% of the normal-force error in one step.
    void drive() {
        const Real f = normalForce();
        // Hertz: dF/dδ = 1.5 F/δ; while not yet touching, approach slowly.
        Real vz = -0.01;
        if (f > 0) {
            const Real delta = std::pow(f / kHertz(), 2.0 / 3.0);
            vz = -0.2 * (kLoad - f) / (1.5 * f / delta) / sim.timeStep();
        }
        sim.setMotion(slider, Motion::Prescribed, Vec3(kSpeed, 0, vz));
    }
    /// (4/3) E* √R* of the contact: F = kHertz δ^1.5.
    static Real kHertz() {
        const Real eStar = 28e6 / (1 - 0.25);
        const Real r = 0.005 * 1.0 / 1.005;
        return 4.0 / 3.0 * eStar * std::sqrt(r);
    }
};

TEST(ClumpWear, SlidingClumpLosesArchardVolumeOfTheDistanceSlid) {
    SlidingPair pair;
    // Settle onto the load and slide 1 mm, so that the contact slides grossly before wear
    // starts: the distance slid is then the distance travelled.
    const Real xStart = pair.sim.bodies().position[std::size_t(pair.slider)].x();
    int steps = 0;
    while (pair.sim.bodies().position[std::size_t(pair.slider)].x() - xStart < 1e-3) {
        pair.drive();
        if (steps++ < 4000)
            pair.sim.setMotion(pair.slider, Motion::Prescribed,
                               Vec3(0, 0, pair.sim.bodies().velocity[std::size_t(pair.slider)].z()));
        pair.sim.step();
    }
    ASSERT_NEAR(pair.normalForce(), SlidingPair::kLoad, 0.01 * SlidingPair::kLoad);
    ASSERT_GT(pair.sim.sphereContacts().output[0].sliding, 0);
    WearSettings settings;
    settings.coefficient = 8e-7;
    settings.batchFraction = 1e-3;
    settings.interval = 10; // small batches keep each event's loss of overlap small
    ClumpWear wear(pair.sim, settings);
    const Real initialMass = pair.sim.bodies().mass[std::size_t(pair.slider)];
    const Real worn0 = pair.sim.spheres().geometry[1].radius; // slider's first member
    // Slide kDistance, summing k μ F_n S from every step's contact outputs independently.
    Real independent = 0, slid = 0, leastForce = 1e9, largestForce = 0;
    const Real x0 = pair.sim.bodies().position[std::size_t(pair.slider)].x();
    while (pair.sim.bodies().position[std::size_t(pair.slider)].x() - x0 < SlidingPair::kDistance) {
        pair.drive();
        pair.sim.step();
        wear.afterStep(pair.sim);
        const ContactSet& c = pair.sim.sphereContacts();
        for (std::size_t k = 0; k < c.size(); ++k) {
            independent += settings.coefficient * 0.5 * c.output[k].normalForce * c.output[k].sliding;
            slid += c.output[k].sliding;
            if (c.output[k].normalForce > 0) {
                leastForce = std::min(leastForce, c.output[k].normalForce);
                largestForce = std::max(largestForce, c.output[k].normalForce);
            }
        }
    }
    wear.flush(pair.sim);
    const WearTotals t = wear.totals();
    const Real archard = settings.coefficient * 0.5 * SlidingPair::kLoad * SlidingPair::kDistance;
    // The load held within 4% while sliding (the servo lags each recession event by a few
    // steps); the work consumed is what the steps did.
    EXPECT_GT(leastForce, 0.96 * SlidingPair::kLoad);
    EXPECT_LT(largestForce, 1.04 * SlidingPair::kLoad);
    EXPECT_NEAR(t.requested, independent, 1e-9 * independent);
    EXPECT_NEAR(slid, SlidingPair::kDistance, 0.01 * SlidingPair::kDistance);
    std::printf("removed %.6g m3 = %.5f x k mu F_N d; %lld events; load %.3f to %.3f N\n",
                t.removed, t.removed / archard, static_cast<long long>(t.events), leastForce,
                largestForce);
    // The volume removed is Archard's k μ F_N d within 2%, pending nothing.
    EXPECT_NEAR(t.removed, archard, 0.02 * archard);
    EXPECT_EQ(t.pending, 0);
    EXPECT_GT(t.events, 50);
    // The slider lost its half as mass, and its worn member shrank.
    const Real lost = initialMass - pair.sim.bodies().mass[std::size_t(pair.slider)];
    EXPECT_NEAR(lost, 2650 * 0.5 * t.removed, 0.02 * 2650 * 0.5 * t.removed);
    EXPECT_LT(pair.sim.spheres().geometry[1].radius, worn0);
    EXPECT_GT(wear.wornVolume()[1], 0);
    EXPECT_EQ(wear.wornVolume()[2], 0); // the parent gave nothing
}

TEST(ClumpWear, ZeroCoefficientChangesNothing) {
    SlidingPair worn, plain;
    ClumpWear wear(worn.sim, WearSettings{});
    EXPECT_FALSE(wear.active());
    for (int i = 0; i < 3000; ++i) {
        worn.drive();
        plain.drive();
        worn.sim.step();
        wear.afterStep(worn.sim);
        plain.sim.step();
    }
    EXPECT_EQ(worn.sim.bodies().position[1], plain.sim.bodies().position[1]);
    EXPECT_EQ(wear.totals().requested, 0);
}

TEST(ClumpWear, ReshapedBodyKeepsTheOtherMembersAndTheirVelocities) {
    Simulation sim{SimulationSettings{}};
    const MaterialId m = sim.addMaterial(granite());
    std::vector<Sphere> members{Sphere{Vec3(0, 0, 0), 0.01}, Sphere{Vec3(0.012, 0, 0), 0.006},
                                Sphere{Vec3(0, 0.011, 0.003), 0.005}};
    BodyDescription d = clumpOf(members, 2650, Vec3(0.1, 0.2, 0.3));
    d.material = m;
    d.velocity = Vec3(0.3, -0.1, 0.2);
    d.angularVelocity = Vec3(2, -1, 3);
    const BodyId body = sim.addBody(d);
    sim.step();
    const SphereStore before = sim.spheres();
    const Vec3 omega = sim.bodies().angularVelocity[0];
    // Recede member 1 by 2% of its volume and reshape the body.
    std::vector<Sphere> local;
    for (std::size_t s = 0; s < 3; ++s)
        local.push_back(Sphere{before.localPosition[s], before.geometry[s].radius});
    const RecessionResult r = recedeSphere(local, 1, 0.02 * 4.0 / 3.0 * std::numbers::pi * 2.16e-7);
    std::vector<Sphere> after = local;
    after[1] = r.sphere;
    const MassProperties props = unionMassProperties(after, 2650, VoxelOptions{1e-4});
    const Vec3 oldPosition = sim.bodies().position[0];
    const Quat oldOrientation = sim.bodies().orientation[0];
    sim.reshapeBody(body, after, props);
    const SphereStore& now = sim.spheres();
    for (std::size_t s : {std::size_t(0), std::size_t(2)}) {
        EXPECT_LT((now.geometry[s].position - before.geometry[s].position).norm(), 1e-14);
        EXPECT_LT((now.motion[s].velocity - before.motion[s].velocity).norm(), 1e-13);
        EXPECT_EQ(now.geometry[s].radius, before.geometry[s].radius);
    }
    EXPECT_EQ(now.geometry[1].radius, r.sphere.radius);
    // The body frame is the new centroid and principal frame.
    EXPECT_LT((oldPosition + oldOrientation * props.centroid - sim.bodies().position[0]).norm(),
              1e-15);
    EXPECT_NEAR(sim.bodies().mass[0], props.mass, 1e-15 * props.mass);
    EXPECT_LT((sim.bodies().principalInertia[0] - props.principalMoments).norm(),
              1e-12 * props.principalMoments.norm());
    EXPECT_EQ(sim.bodies().angularVelocity[0], omega);
    // Member 1's world centre moved towards member 0 (its parent), by the recession.
    const Vec3 moved = now.geometry[1].position - before.geometry[1].position;
    const Vec3 towardsParent =
        (before.geometry[0].position - before.geometry[1].position).normalized();
    EXPECT_GT(moved.dot(towardsParent), 0.99 * moved.norm());
    // The run goes on, and rejects bad input.
    sim.step();
    EXPECT_THROW(sim.reshapeBody(body, std::vector<Sphere>(2, Sphere{Vec3::Zero(), 0.01}), props),
                 std::invalid_argument);
    EXPECT_THROW(sim.reshapeBody(body, std::vector<Sphere>(3, Sphere{Vec3::Zero(), 0}), props),
                 std::invalid_argument);
}

TEST(ClumpWear, DroppedContactsKeepTheirWorkForTheWearModel) {
    SlidingPair pair;
    for (int i = 0; i < 6000; ++i) {
        pair.drive();
        pair.sim.step();
    }
    // Lift the slider: once apart, the pair keeps its work; it leaves the contact list at a
    // later rebuild.
    pair.sim.setMotion(pair.slider, Motion::Prescribed, Vec3(0, 0, 1.0));
    while (pair.normalForce() > 0)
        pair.sim.step();
    Real done = 0;
    for (std::size_t k = 0; k < pair.sim.sphereContacts().size(); ++k)
        done += pair.sim.sphereContacts().history[k].frictionalWork;
    ASSERT_GT(done, 0);
    while (pair.sim.sphereContacts().size() > 0)
        pair.sim.step();
    std::vector<Real> work(pair.sim.sphereBodies().size(), 0);
    pair.sim.consumeFrictionalWork(work);
    EXPECT_NEAR(work[0], 0.5 * done, 1e-12 * done);
    EXPECT_NEAR(work[1], 0.5 * done, 1e-12 * done);
    EXPECT_EQ(work[2], 0);
    // Consumed once: a second call gives nothing.
    std::vector<Real> again(work.size(), 0);
    pair.sim.consumeFrictionalWork(again);
    EXPECT_EQ(again[0] + again[1] + again[2], 0);
}

TEST(ClumpWear, ResultsDoNotDependOnThreadsAndResumeBitForBit) {
    WearSettings settings;
    settings.coefficient = 2e-6;
    auto run = [&](SlidingPair& pair, ClumpWear& wear, int steps) {
        for (int i = 0; i < steps; ++i) {
            pair.drive();
            pair.sim.step();
            wear.afterStep(pair.sim);
        }
    };
    SlidingPair one(1), two(2);
    ClumpWear wearOne(one.sim, settings), wearTwo(two.sim, settings);
    run(one, wearOne, 3000);
    run(two, wearTwo, 3000);
    ASSERT_GT(wearOne.totals().events, 0);
    EXPECT_EQ(one.sim.bodies().position[1], two.sim.bodies().position[1]);
    EXPECT_EQ(wearOne.totals().removed, wearTwo.totals().removed);

    // Save both, run on, restore and run on again: the same state.
    const auto file = std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "clump-wear.ckpt";
    std::filesystem::create_directories(file.parent_path());
    CheckpointWriter writer;
    one.sim.save(writer);
    wearOne.save(writer);
    writer.write(file);
    run(one, wearOne, 1500);
    const CheckpointReader reader(file);
    SlidingPair resumed;
    resumed.sim = Simulation::restore(reader, 1);
    ClumpWear wearResumed = ClumpWear::restore(reader, resumed.sim, settings);
    run(resumed, wearResumed, 1500);
    EXPECT_EQ(resumed.sim.bodies().position[1], one.sim.bodies().position[1]);
    EXPECT_EQ(resumed.sim.bodies().mass[1], one.sim.bodies().mass[1]);
    EXPECT_EQ(wearResumed.totals().removed, wearOne.totals().removed);
    EXPECT_EQ(wearResumed.totals().pending, wearOne.totals().pending);
}

// With a batch that is never due on its own, a body recedes only when it realises everything:
// once every realise interval (10 passes of 100 steps), at a pass of its own, body b at the
// passes p with (p + b) % 10 == 0 and at every one of them, so the two bodies of the pair
// never at the same step. At
// the end a flush leaves nothing pending.
TEST(ClumpWear, EachBodyRealisesEverythingOnceAnIntervalAtItsOwnPass) {
    SlidingPair pair;
    WearSettings settings;
    settings.coefficient = 1e-7;
    settings.batchFraction = 1; // never due on its own
    settings.realiseInterval = 1000;
    ClumpWear wear(pair.sim, settings);
    std::array<std::int64_t, 2> realisations{0, 0}, events{0, 0};
    for (int i = 0; i < 3000; ++i) {
        pair.drive();
        pair.sim.step();
        wear.afterStep(pair.sim);
        const std::int64_t step = pair.sim.stepCount();
        for (std::size_t b = 0; b < 2; ++b) {
            const bool ownPass = step % 100 == 0 && (step / 100 + std::int64_t(b)) % 10 == 0;
            const std::int64_t now = wear.events(BodyId(b));
            // It recedes at its own passes, every one of them, and at no other step.
            EXPECT_EQ(now != events[b], ownPass) << "body " << b << " at step " << step;
            realisations[b] += now != events[b];
            events[b] = now;
        }
    }
    EXPECT_EQ(realisations[0], 3);
    EXPECT_EQ(realisations[1], 3);
    EXPECT_GT(wear.totals().pending, 0);
    wear.flush(pair.sim);
    EXPECT_EQ(wear.totals().pending, 0);
}

TEST(ClumpWear, RejectsBadSettings) {
    SlidingPair pair;
    WearSettings s;
    s.coefficient = -1;
    EXPECT_THROW(ClumpWear(pair.sim, s), std::invalid_argument);
    s = WearSettings{};
    s.batchFraction = 0;
    EXPECT_THROW(ClumpWear(pair.sim, s), std::invalid_argument);
    s = WearSettings{};
    s.interval = 0;
    EXPECT_THROW(ClumpWear(pair.sim, s), std::invalid_argument);
    s = WearSettings{};
    s.realiseInterval = 150; // not a multiple of the pass interval
    EXPECT_THROW(ClumpWear(pair.sim, s), std::invalid_argument);
}

} // namespace clump_wear_test
