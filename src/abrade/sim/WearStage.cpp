/// What the wear model (wear/ClumpWear) needs from the engine: the frictional work done at
/// each sphere's contacts, and the reshaping of a clump that has lost volume.

#include "abrade/sim/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace abrade {

void Simulation::consumeFrictionalWork(std::span<Real> perSphere) {
    if (perSphere.size() != m_spheres.size())
        throw std::invalid_argument("consumeFrictionalWork: one entry per sphere expected");
    m_droppedWork.resize(m_spheres.size(), 0);
    for (std::size_t s = 0; s < perSphere.size(); ++s) {
        perSphere[s] += m_droppedWork[s];
        m_droppedWork[s] = 0;
    }
    ContactSet& contacts = m_sphereContacts;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
        Real& work = contacts.history.frictionalWork[k];
        if (work == 0) continue;
        perSphere[std::size_t(contacts.first[k])] += 0.5 * work;
        perSphere[std::size_t(contacts.second[k])] += 0.5 * work;
        work = 0;
    }
}

void Simulation::reshapeBody(BodyId body, std::span<const Sphere> members,
                             const MassProperties& props) {
    if (body < 0 || std::size_t(body) >= m_bodies.size())
        throw std::invalid_argument("reshapeBody: unknown body id");
    BodyStore& b = m_bodies;
    if (members.size() != std::size_t(b.sphereCount[body]))
        throw std::invalid_argument("reshapeBody: the member count of a body cannot change");
    bool anyLeft = false;
    for (const Sphere& m : members) {
        if (!(m.radius >= 0) || !std::isfinite(m.radius) || !m.centre.allFinite())
            throw std::invalid_argument("reshapeBody: a member needs a finite radius >= 0");
        anyLeft = anyLeft || m.radius > 0;
    }
    if (!anyLeft) throw std::invalid_argument("reshapeBody: no member sphere left");
    if (!(props.mass > 0) || !(props.principalMoments.minCoeff() > 0) ||
        !props.centroid.allFinite())
        throw std::invalid_argument("reshapeBody: a body needs a positive mass and inertia");

    // The candidate lists stay valid while every member lies inside its sphere at the last
    // build grown by the skin: a reshaped member's shift plus any growth of its radius counts
    // against the skin like a displacement. A member merged into its parent (radius 0) must
    // leave its contacts: the lists are rebuilt.
    const SphereId first = b.firstSphere[body];
    Real reshape = 0;
    bool merged = false;
    for (std::size_t k = 0; k < members.size(); ++k) {
        const std::size_t s = std::size_t(first) + k;
        const Real oldRadius = m_spheres.geometry[s].radius;
        merged = merged || (members[k].radius == 0 && oldRadius > 0);
        reshape = std::max(reshape, (members[k].centre - m_spheres.localPosition[s]).norm() +
                                        std::max(Real(0), members[k].radius - oldRadius));
    }
    b.reshapeSinceBuild[body] += reshape;

    // The new body frame: origin at the new centroid, axes the new principal axes (columns
    // of props.principalAxes, a proper rotation in the old body frame). The pose at the last
    // build is carried into the new frame, so the skin test still measures each member's
    // rigid travel since then.
    const Quat axes(props.principalAxes);
    auto intoNewFrame = [&](Vec3& position, Quat& orientation) {
        const Vec3 shift = orientation * props.centroid;
        position += shift;
        orientation = (orientation * axes).normalized();
        return shift;
    };
    intoNewFrame(b.positionAtBuild[body], b.orientationAtBuild[body]);
    const Vec3 omega = b.angularVelocity[body];
    const Vec3 shift = intoNewFrame(b.position[body], b.orientation[body]);
    const Quat newOrientation = b.orientation[body];
    b.velocity[body] += omega.cross(shift); // the material point now at the centroid
    b.mass[body] = props.mass;
    b.inverseMass[body] = 1 / props.mass;
    b.principalInertia[body] = props.principalMoments;
    b.inverseInertia[body] = props.principalMoments.cwiseInverse();
    b.angularMomentum[body] =
        newOrientation *
        Vec3(props.principalMoments.cwiseProduct(newOrientation.conjugate() * omega));

    const Mat3 toNewFrame = props.principalAxes.transpose();
    Real reach = 0, bound = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
        const SphereId s = first + SphereId(k);
        const Vec3 local = toNewFrame * (members[k].centre - props.centroid);
        m_spheres.localPosition[std::size_t(s)] = local;
        m_spheres.geometry[std::size_t(s)].radius = members[k].radius;
        if (members[k].radius == 0) continue; // merged: takes part in nothing
        reach = std::max(reach, local.norm());
        bound = std::max(bound, local.norm() + members[k].radius);
    }
    b.memberReach[body] = reach;
    b.boundingRadius[body] = bound;
    // The placement's copy of the body-frame centres of its contact members.
    const auto active = std::lower_bound(m_activeBodies.begin(), m_activeBodies.end(), body);
    if (active != m_activeBodies.end() && *active == body) {
        const std::size_t k = std::size_t(active - m_activeBodies.begin());
        for (std::int32_t m = m_memberStart[k]; m < m_memberStart[k + 1]; ++m)
            m_contactMemberLocal[std::size_t(m)] =
                m_spheres.localPosition[std::size_t(m_contactMembers[std::size_t(m)])];
    }
    placeMembers(body);
    // The skin is checked before the next forces; a merged member needs a build (histories
    // are carried by key). The new mass enters the time step at its next periodic estimate.
    m_bodiesReshaped = true;
    if (merged) m_prepared = false;
}

} // namespace abrade
