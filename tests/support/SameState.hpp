#pragma once
/// Test helpers: bitwise comparison of whole simulation states (the determinism and
/// checkpoint tests require equality to the last bit, not within a tolerance).

#include "abrade/sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace abrade::test {

/// Bitwise equality of two arrays of plain numbers (== would call −0 and 0 equal).
template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Bitwise equality of two values without padding.
template <class T> bool sameBits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// Bitwise equality of two contact sets' histories and outputs, column by column (a struct of
/// vectors, not compared as raw bytes).
inline bool sameBits(const HistoryColumns& a, const HistoryColumns& b) {
    return sameBits(a.shearX, b.shearX) && sameBits(a.shearY, b.shearY) &&
           sameBits(a.shearZ, b.shearZ) && sameBits(a.slidingDistance, b.slidingDistance) &&
           sameBits(a.frictionalWork, b.frictionalWork);
}
inline bool sameBits(const OutputColumns& a, const OutputColumns& b) {
    return sameBits(a.normalForce, b.normalForce) && sameBits(a.sliding, b.sliding) &&
           sameBits(a.overlap, b.overlap);
}

/// Every number of the mesh contacts of a step, in group order (MeshWallContact has padding,
/// so it is not compared as raw bytes): keys, candidates, contacts, loads.
inline std::vector<Real> flattenMeshContacts(const MeshContactList& list) {
    std::vector<Real> out;
    for (std::int32_t g = 0; g < list.groupCount(); ++g) {
        out.push_back(Real(list.groupKeys()[std::size_t(g)]));
        for (const std::int32_t t : list.candidates(g))
            out.push_back(Real(t));
        for (const MeshWallContact& c : list.contacts(g)) {
            for (const Vec3* v : {&c.normal, &c.barycentric, &c.force, &c.history.shearForce})
                out.insert(out.end(), v->data(), v->data() + 3);
            out.insert(out.end(),
                       {c.history.slidingDistance, c.history.frictionalWork, c.output.normalForce,
                        c.output.sliding, c.output.overlap, Real(c.triangle)});
        }
        const MeshContactList::Accumulator& load = list.load(g);
        out.insert(out.end(), load.force.data(), load.force.data() + 3);
        out.insert(out.end(), load.torque.data(), load.torque.data() + 3);
    }
    return out;
}

/// Expects bitwise equality of everything the public interface shows of two simulations,
/// part by part, so that a failure names the part that differs: clock, figures, time-step
/// estimate, bodies, member spheres, contact sets with keys, histories and outputs, mesh
/// contacts, planes and meshes.
inline void expectSameState(Simulation& a, Simulation& b, const std::string& label) {
    SCOPED_TRACE(label);
    EXPECT_EQ(a.stepCount(), b.stepCount());
    EXPECT_EQ(a.buildCount(), b.buildCount());
    EXPECT_TRUE(sameBits(a.time(), b.time()));
    EXPECT_TRUE(sameBits(a.timeStep(), b.timeStep()));
    EXPECT_TRUE(sameBits(a.criticalTimeStep(), b.criticalTimeStep()));
    static_assert(sizeof(SimulationStats) == 6 * 8); // no padding: memcmp compares values
    EXPECT_TRUE(sameBits(a.stats(), b.stats()));
    const BodyStore& x = a.bodies();
    const BodyStore& y = b.bodies();
    EXPECT_TRUE(sameBits(x.position, y.position));
    EXPECT_TRUE(sameBits(x.velocity, y.velocity));
    EXPECT_TRUE(sameBits(x.orientation, y.orientation));
    EXPECT_TRUE(sameBits(x.angularVelocity, y.angularVelocity));
    EXPECT_TRUE(sameBits(x.angularMomentum, y.angularMomentum));
    EXPECT_TRUE(sameBits(x.contactForce, y.contactForce));
    EXPECT_TRUE(sameBits(x.contactTorque, y.contactTorque));
    EXPECT_TRUE(sameBits(x.positionAtBuild, y.positionAtBuild));
    EXPECT_TRUE(sameBits(x.orientationAtBuild, y.orientationAtBuild));
    // Reading the spheres places the members of idle clumps where their bodies are.
    EXPECT_TRUE(sameBits(a.spheres().geometry, b.spheres().geometry));
    EXPECT_TRUE(sameBits(a.spheres().motion, b.spheres().motion));
    for (const auto& [p, q] : {std::pair{&a.sphereContacts(), &b.sphereContacts()},
                               std::pair{&a.wallContacts(), &b.wallContacts()}}) {
        EXPECT_TRUE(sameBits(p->keys, q->keys));
        EXPECT_TRUE(sameBits(p->history, q->history));
        EXPECT_TRUE(sameBits(p->output, q->output));
    }
    EXPECT_TRUE(
        sameBits(flattenMeshContacts(a.meshContacts()), flattenMeshContacts(b.meshContacts())));
    ASSERT_EQ(a.planes().size(), b.planes().size());
    for (std::size_t i = 0; i < a.planes().size(); ++i) {
        const PlaneWall &p = a.planes()[i], &q = b.planes()[i];
        EXPECT_TRUE(sameBits(p.point, q.point) && sameBits(p.velocity, q.velocity) &&
                    sameBits(p.force, q.force) && sameBits(p.travelSinceBuild, q.travelSinceBuild))
            << "plane " << i;
    }
    ASSERT_EQ(a.meshes().size(), b.meshes().size());
    for (std::size_t i = 0; i < a.meshes().size(); ++i) {
        const MeshWall &p = a.meshes()[i], &q = b.meshes()[i];
        EXPECT_TRUE(sameBits(p.mesh.vertices, q.mesh.vertices) &&
                    sameBits(p.vertexVelocities, q.vertexVelocities) &&
                    sameBits(p.vertexForces, q.vertexForces) && sameBits(p.force, q.force) &&
                    sameBits(p.verticesAtBuild, q.verticesAtBuild) &&
                    sameBits(p.displacementSinceBuild, q.displacementSinceBuild))
            << "mesh " << i;
    }
}

} // namespace abrade::test
