#include "abrade/sim/Simulation.hpp"

#include "abrade/law/RayleighTimeStep.hpp"
#include "abrade/sim/StateCheck.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace abrade {

Simulation::Simulation(const SimulationSettings& settings) : m_settings(settings) {
    if (!(settings.damping >= 0 && settings.damping < 1))
        throw std::invalid_argument("damping must lie in [0, 1)");
    if (settings.threads < 1) throw std::invalid_argument("threads must be >= 1");
    if (!(settings.maxStepTravel > 0)) throw std::invalid_argument("maxStepTravel must be > 0");
}

MaterialId Simulation::addMaterial(const Material& material) {
    m_materials.push_back(material);
    mixPairParams();
    return MaterialId(m_materials.size() - 1);
}

void Simulation::mixPairParams() {
    const std::size_t n = m_materials.size();
    m_pairParams.assign(n * n, PairParams{});
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = 0; b < n; ++b)
            if (!(m_materials[a].rigid && m_materials[b].rigid))
                m_pairParams[a * n + b] = mixMaterials(m_materials[a], m_materials[b]);
}

void Simulation::setFriction(MaterialId material, Real friction) {
    if (!(friction >= 0 && std::isfinite(friction)))
        throw std::invalid_argument("friction must be finite and >= 0");
    m_materials.at(material).friction = friction;
    mixPairParams();
}

void Simulation::setGravity(const Vec3& gravity) {
    m_settings.gravity = gravity;
}

void Simulation::setDampGravity(bool damped) {
    m_settings.dampGravity = damped;
}

void Simulation::trackDampingWork(bool on) {
    m_trackDampingWork = on;
    if (!on) m_bodyDampingWork.clear();
}

Real Simulation::dampingWorkOfLastStep() const {
    Real sum = 0;
    for (const Real work : m_bodyDampingWork)
        sum += work;
    return sum;
}

Real Simulation::medianSphereRadius() const {
    std::vector<Real> radii;
    radii.reserve(m_spheres.size());
    for (const SphereGeometry& g : m_spheres.geometry)
        if (g.radius > 0) radii.push_back(g.radius);
    if (radii.empty()) return 0;
    const auto middle = radii.begin() + std::ptrdiff_t(radii.size() / 2);
    std::nth_element(radii.begin(), middle, radii.end());
    return *middle;
}

void Simulation::setSkin(Real skin) {
    if (!(skin > 0 && std::isfinite(skin)))
        throw std::invalid_argument("skin must be finite and > 0");
    m_settings.skin = skin;
    // Rebuilt now, as at the end of a step, rather than by prepare(): a new skin changes the
    // candidates, not the time step.
    if (m_prepared) buildContacts();
}

void Simulation::setSafetyFactor(Real factor) {
    if (!(factor > 0 && factor <= 1))
        throw std::invalid_argument("safety factor must be in (0, 1]");
    // The same factor changes nothing: a state restored from a checkpoint keeps its step.
    if (factor == m_settings.safetyFactor) return;
    m_settings.safetyFactor = factor;
    if (m_prepared && !m_settings.fixedTimeStep) updateTimeStep();
}

BodyId Simulation::addBody(const BodyDescription& d) {
    if (d.members.empty()) throw std::invalid_argument("a body needs at least one sphere");
    if (d.material < 0 || std::size_t(d.material) >= m_materials.size())
        throw std::invalid_argument("unknown material id");
    const BodyId id = BodyId(m_bodies.size());
    if (m_spheres.size() == 0)
        m_uniformSphereMaterial = d.material;
    else if (m_uniformSphereMaterial != d.material)
        m_uniformSphereMaterial = -1;
    BodyStore& b = m_bodies;
    const Quat q = d.orientation.normalized();
    b.position.push_back(d.position);
    b.orientation.push_back(q);
    b.velocity.push_back(d.velocity);
    b.angularVelocity.push_back(d.angularVelocity);
    // L = R I Rᵀ ω in the world frame.
    const Vec3 bodyOmega = q.conjugate() * d.angularVelocity;
    b.angularMomentum.push_back(q * Vec3(d.principalInertia.cwiseProduct(bodyOmega)));
    if (!(d.mass > 0) || !(d.principalInertia.minCoeff() > 0))
        throw std::invalid_argument("a body needs a positive mass and principal inertia");
    b.mass.push_back(d.mass);
    b.inverseMass.push_back(1 / d.mass);
    b.principalInertia.push_back(d.principalInertia);
    b.inverseInertia.push_back(d.principalInertia.cwiseInverse());
    const bool lone = d.members.size() == 1 && d.members[0].centre.norm() == 0;
    b.isLoneSphere.push_back(lone ? 1 : 0);
    b.contactForce.push_back(Vec3::Zero());
    b.contactTorque.push_back(Vec3::Zero());
    b.appliedForce.push_back(Vec3::Zero());
    b.appliedTorque.push_back(Vec3::Zero());
    b.motion.push_back(Motion::Free);
    b.firstSphere.push_back(SphereId(m_spheres.size()));
    b.sphereCount.push_back(std::int32_t(d.members.size()));
    Real reach = 0, bound = 0;
    for (const Sphere& m : d.members) {
        if (!(m.radius > 0)) throw std::invalid_argument("sphere radius must be > 0");
        reach = std::max(reach, m.centre.norm());
        bound = std::max(bound, m.centre.norm() + m.radius);
        m_spheres.geometry.push_back(SphereGeometry{d.position + q * m.centre, m.radius});
        m_spheres.motion.push_back(
            SphereMotion{d.velocity + d.angularVelocity.cross(q * m.centre), d.angularVelocity});
        m_spheres.body.push_back(id);
        m_spheres.material.push_back(d.material);
        m_spheres.localPosition.push_back(m.centre);
    }
    b.memberReach.push_back(reach);
    b.boundingRadius.push_back(bound);
    b.positionAtBuild.push_back(d.position);
    b.orientationAtBuild.push_back(q);
    b.reshapeSinceBuild.push_back(0);
    m_prepared = false;
    return id;
}

BodyId Simulation::addSphere(const Vec3& centre, Real radius, MaterialId material,
                             const Vec3& velocity) {
    if (material < 0 || std::size_t(material) >= m_materials.size())
        throw std::invalid_argument("unknown material id");
    BodyDescription d;
    d.members = {Sphere{Vec3::Zero(), radius}};
    d.mass =
        m_materials[material].density * (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
    d.principalInertia = Vec3::Constant(0.4 * d.mass * radius * radius);
    d.position = centre;
    d.velocity = velocity;
    d.material = material;
    return addBody(d);
}

PlaneId Simulation::addPlane(const Vec3& point, const Vec3& normal, MaterialId material) {
    if (material < 0 || std::size_t(material) >= m_materials.size())
        throw std::invalid_argument("unknown material id");
    if (!(normal.norm() > 0)) throw std::invalid_argument("plane normal must be non-zero");
    m_planes.push_back(PlaneWall{point, normal.normalized(), material});
    m_prepared = false;
    return PlaneId(m_planes.size() - 1);
}

void Simulation::setMotion(BodyId body, Motion motion, const Vec3& velocity,
                           const Vec3& angularVelocity) {
    m_bodies.motion.at(body) = motion;
    const bool still = motion == Motion::Fixed;
    m_bodies.velocity[body] = still ? Vec3::Zero() : velocity;
    m_bodies.angularVelocity[body] = still ? Vec3::Zero() : angularVelocity;
}

void Simulation::setAppliedLoad(BodyId body, const Vec3& force, const Vec3& torque) {
    m_bodies.appliedForce.at(body) = force;
    m_bodies.appliedTorque.at(body) = torque;
}

void Simulation::setPlaneVelocity(PlaneId plane, const Vec3& velocity) {
    m_planes.at(plane).velocity = velocity;
}

void Simulation::prepare() {
    if (m_settings.skin <= 0) {
        // A tenth of the median radius (docs/engine.md, "Verlet skin"): the members of a clump
        // overlap, and its few tiny corner spheres would otherwise make the skin so thin that
        // the list is rebuilt every few steps.
        const Real median = medianSphereRadius();
        m_settings.skin = median > 0 ? 0.1 * median : 1e-3;
    }
    buildContacts();
    if (m_dt == 0 || !m_settings.fixedTimeStep) updateTimeStep();
    m_prepared = true;
}

void Simulation::updateTimeStep() {
    m_dt = m_settings.fixedTimeStep ? *m_settings.fixedTimeStep
                                    : m_settings.safetyFactor * criticalTimeStep();
}

Real Simulation::timeStep() {
    if (!m_prepared) prepare();
    return m_dt;
}

void Simulation::addContactStiffness(std::vector<Real>& stiffness, std::vector<Real>& rotational,
                                     SphereId sphere, Real contactRadius, const PairParams& pair,
                                     const Vec3& point, const Vec3& normal) const {
    const BodyId b = m_spheres.body[sphere];
    const Real kn = 2 * pair.eStar * contactRadius, ks = 8 * pair.gStar * contactRadius;
    const Vec3 arm = point - m_bodies.position[b];
    stiffness[b] += kn + ks;
    rotational[b] += ks * arm.squaredNorm() + kn * arm.cross(normal).squaredNorm();
}

Real Simulation::criticalTimeStep() const {
    Real critical = std::numeric_limits<Real>::infinity();
    // Before contacts exist the Rayleigh step bounds the first impacts. It is taken for the
    // volume-equivalent sphere of each body, not for its smallest member: the member of a rigid
    // clump does not vibrate on its own, the whole clump's mass loads its contacts
    // (docs/engine.md, "Time step"). For a lone sphere the two are the same.
    for (std::size_t b = 0; b < m_bodies.size(); ++b) {
        const Material& m = m_materials[m_spheres.material[m_bodies.firstSphere[b]]];
        const Real equivalentRadius =
            std::cbrt(3 * m_bodies.mass[b] / (4 * std::numbers::pi * m.density));
        critical = std::min(
            critical, rayleighTimeStep(equivalentRadius, m.shearModulus, m.poisson, m.density));
    }
    // Contact-based estimate √(m/K), √(I/K_rot) from the current contact stiffnesses
    // k_n = 2E*√(R*δ), k_s = 8G*√(R*δ) (physics.md §4): Hertz stiffness grows with force,
    // so this tightens under load. K = Σ(k_n + k_s); about the centroid, with arm r from
    // it to the contact point, K_rot = Σ(k_s |r|² + k_n |r × n|²): the normal spring
    // resists rotation only through the part of the arm across the normal.
    std::vector<Real> stiffness(m_bodies.size(), 0), rotational(m_bodies.size(), 0);
    auto add = [&](SphereId sphere, Real contactRadius, const PairParams& pair, const Vec3& point,
                   const Vec3& normal) {
        addContactStiffness(stiffness, rotational, sphere, contactRadius, pair, point, normal);
    };
    for (std::size_t k = 0; k < m_sphereContacts.size(); ++k) {
        const Real overlap = m_sphereContacts.output[k].overlap;
        if (overlap <= 0) continue;
        const SphereId a = m_sphereContacts.first[k], b = m_sphereContacts.second[k];
        const SphereGeometry& ga = m_spheres.geometry[a];
        const SphereGeometry& gb = m_spheres.geometry[b];
        const PairParams& pair = pairParams(m_spheres.material[a], m_spheres.material[b]);
        const Real effRadius = ga.radius * gb.radius / (ga.radius + gb.radius);
        const Real contactRadius = std::sqrt(effRadius * overlap);
        const Vec3 n = (gb.position - ga.position).normalized();
        const Vec3 point = ga.position + n * (ga.radius - 0.5 * overlap);
        add(a, contactRadius, pair, point, n);
        add(b, contactRadius, pair, point, n);
    }
    for (std::size_t k = 0; k < m_wallContacts.size(); ++k) {
        const Real overlap = m_wallContacts.output[k].overlap;
        if (overlap <= 0) continue;
        const SphereId s = m_wallContacts.first[k];
        const PlaneWall& w = m_planes[m_wallContacts.second[k]];
        const SphereGeometry& g = m_spheres.geometry[s];
        add(s, std::sqrt(g.radius * overlap), pairParams(w.material, m_spheres.material[s]),
            g.position - w.normal * (g.radius - 0.5 * overlap), w.normal);
    }
    addMeshContactStiffness(stiffness, rotational);
    for (std::size_t b = 0; b < m_bodies.size(); ++b) {
        if (m_bodies.motion[b] != Motion::Free) continue;
        if (stiffness[b] > 0)
            critical = std::min(critical, std::sqrt(m_bodies.mass[b] / stiffness[b]));
        if (rotational[b] > 0)
            critical = std::min(critical,
                                std::sqrt(m_bodies.principalInertia[b].minCoeff() / rotational[b]));
    }
    return critical;
}

void Simulation::step() {
    if (!m_prepared) {
        prepare();
    } else if (m_bodiesReshaped) {
        // Members reshaped by wear may have used up the skin: checked before the forces.
        rebuildContactsIfNeeded();
        m_bodiesReshaped = false;
    }
    computeContactForces();
    reduceForces();
    const MotionOutcome motion = moveBodies();
    rebuildIfSkinUsed(motion.largestTravel, motion.secondTravel);
    m_time += m_dt;
    ++m_stepCount;
    checkState(m_bodies, motion.bodiesFailed, motion.meshesFailed, m_meshes,
               m_settings.maxStepTravel, StepClock{m_dt, m_stepCount, m_time});
    if (!m_settings.fixedTimeStep && m_stepCount % m_settings.timeStepRecheckInterval == 0)
        updateTimeStep();
}

void Simulation::run(std::int64_t steps) {
    for (std::int64_t i = 0; i < steps; ++i)
        step();
}

SimulationStats Simulation::stats() const {
    SimulationStats s;
    s.time = m_time;
    // Serial sums in index order: the figures do not depend on the thread count.
    for (std::size_t b = 0; b < m_bodies.size(); ++b) {
        const Real m = m_bodies.mass[b];
        s.kineticEnergy += 0.5 * m * m_bodies.velocity[b].squaredNorm();
        if (m_bodies.isLoneSphere[b]) {
            s.kineticEnergy +=
                0.5 * m_bodies.principalInertia[b][0] * m_bodies.angularVelocity[b].squaredNorm();
        } else {
            s.kineticEnergy += 0.5 * m_bodies.angularVelocity[b].dot(m_bodies.angularMomentum[b]);
        }
    }
    Real contactForceSum = 0;
    auto count = [&](const ContactSet& set, std::size_t& n) {
        for (std::size_t k = 0; k < set.size(); ++k)
            if (set.output[k].overlap > 0) {
                ++n;
                contactForceSum +=
                    std::hypot(set.output[k].normalForce, set.history[k].shearForce.norm());
            }
    };
    count(m_sphereContacts, s.sphereContacts);
    count(m_wallContacts, s.wallContacts);
    // Mesh contacts count as wall contacts.
    m_meshContacts.countTouching(s.wallContacts, contactForceSum);
    const std::size_t contacts = s.sphereContacts + s.wallContacts;
    Real unbalancedSum = 0;
    std::size_t freeBodies = 0;
    for (std::size_t b = 0; b < m_bodies.size(); ++b) {
        if (m_bodies.motion[b] != Motion::Free) continue;
        const Vec3 net = m_bodies.contactForce[b] + m_bodies.appliedForce[b] +
                         m_bodies.mass[b] * m_settings.gravity;
        unbalancedSum += net.norm();
        s.maxUnbalancedRatio = std::max(s.maxUnbalancedRatio, net.norm());
        ++freeBodies;
    }
    if (contacts > 0 && contactForceSum > 0 && freeBodies > 0) {
        const Real meanContact = contactForceSum / Real(contacts);
        s.meanUnbalancedRatio = unbalancedSum / Real(freeBodies) / meanContact;
        s.maxUnbalancedRatio /= meanContact;
    } else {
        s.maxUnbalancedRatio = 0; // no contact force to compare with (documented)
    }
    return s;
}

} // namespace abrade
