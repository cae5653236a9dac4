#include "abrade/shape/ClumpFitter.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/shape/MeshSolid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

namespace abrade {
namespace {

constexpr Real kInfinity = std::numeric_limits<Real>::infinity();

// Refinement may not push the mesh beyond this many vertices: the sphere radii cost
// O(candidates x vertices).
constexpr std::int64_t kMaxRefinedVertices = 2'000'000;
// At most this many vertices are candidates for a sphere (every k-th vertex beyond it);
// every vertex still limits the spheres' growth and enters the report.
constexpr std::size_t kMaxCandidates = 20'000;
// The volume match converges in two or three secant steps; this bounds a pathological case.
constexpr int kMaxOffsetIterations = 8;
// A moment within this fraction of another leaves its principal axis undefined.
constexpr Real kAxisDefinedGap = 0.01;
// Ray hits closer than this fraction of the particle size to the vertex the ray starts from
// are the vertex's own triangles.
constexpr Real kRayStartFraction = 1e-9;
// Barycentric slack of the ray-triangle test: a ray through an edge or a vertex must hit
// one of the triangles that share it despite round-off.
constexpr Real kBarycentricSlack = 1e-9;

void validate(const ClumpFitOptions& o) {
    if (o.targetSpheres < 1) {
        throw InputError(
            fmt::format("clump fit: target sphere count {}, expected at least 1", o.targetSpheres));
    }
    if (!(o.minRadius >= 0.0 && o.minRadius < 0.5)) {
        throw InputError(fmt::format("clump fit: r_min {} (fraction of the particle size), "
                                     "expected a value in [0, 0.5)",
                                     o.minRadius));
    }
    if (!(o.skipDistance >= 0.0 && o.skipDistance < 0.5)) {
        throw InputError(fmt::format("clump fit: d_min {} (fraction of the particle size), "
                                     "expected a value in [0, 0.5)",
                                     o.skipDistance));
    }
    if (o.verticesPerSphere < 1) {
        throw InputError(fmt::format("clump fit: {} vertices per sphere, expected at least 1",
                                     o.verticesPerSphere));
    }
    if (std::int64_t(o.verticesPerSphere) * o.targetSpheres > kMaxRefinedVertices) {
        throw InputError(fmt::format("clump fit: {} spheres x {} vertices per sphere needs a "
                                     "mesh of more than {} vertices",
                                     o.targetSpheres, o.verticesPerSphere, kMaxRefinedVertices));
    }
}

/// Inward unit normal of every vertex: minus the sum of its triangles' (b - a) x (c - a),
/// i.e. the area-weighted mean normal. Zero where the sum vanishes (no defined normal).
std::vector<Vec3> inwardNormals(const TriangleMesh& mesh) {
    std::vector<Vec3> normals(mesh.vertices.size(), Vec3::Zero());
    for (const auto& tri : mesh.triangles) {
        const Vec3 cross =
            triangleCross(mesh.vertices[asIndex(tri[0])], mesh.vertices[asIndex(tri[1])],
                          mesh.vertices[asIndex(tri[2])]);
        for (const std::int32_t v : tri)
            normals[asIndex(v)] -= cross;
    }
    for (Vec3& n : normals) {
        const Real length = n.norm();
        n = length > 0 ? Vec3(n / length) : Vec3(Vec3::Zero());
    }
    return normals;
}

/// Ferellec & McDowell (2010): the sphere tangent at p (centre p + r n) grows until it
/// reaches another vertex B; B is on its surface when |B - p - r n| = r, i.e.
/// r = |PB|^2 / (2 PB.n). Only vertices on the inner side (PB.n > 0) can be reached.
Real tangentRadius(const std::vector<Vec3>& vertices, const Vec3& p, const Vec3& n) {
    Real r = kInfinity;
    for (const Vec3& b : vertices) {
        const Vec3 pb = b - p;
        const Real along = pb.dot(n);
        if (along > 0) r = std::min(r, pb.squaredNorm() / (2 * along));
    }
    return r;
}

/// Smallest t > tMin at which p + t n crosses a triangle of the mesh (Moeller & Trumbore
/// 1997), or infinity.
Real rayExit(const TriangleMesh& mesh, const Vec3& p, const Vec3& n, Real tMin) {
    Real best = kInfinity;
    for (const auto& tri : mesh.triangles) {
        const Vec3& a = mesh.vertices[asIndex(tri[0])];
        const Vec3 e1 = mesh.vertices[asIndex(tri[1])] - a;
        const Vec3 e2 = mesh.vertices[asIndex(tri[2])] - a;
        const Vec3 h = n.cross(e2);
        const Real det = e1.dot(h);
        if (det == 0) continue; // ray parallel to the triangle's plane
        const Vec3 s = p - a;
        const Real u = s.dot(h) / det;
        if (u < -kBarycentricSlack || u > 1 + kBarycentricSlack) continue;
        const Vec3 q = s.cross(e1);
        const Real v = n.dot(q) / det;
        if (v < -kBarycentricSlack || u + v > 1 + kBarycentricSlack) continue;
        const Real t = e2.dot(q) / det;
        if (t > tMin) best = std::min(best, t);
    }
    return best;
}

/// Volume of the cap of height h of a sphere of radius r: pi h^2 (3 r - h) / 3.
Real capVolume(Real h, Real r) {
    return std::numbers::pi * h * h * (3 * r - h) / 3;
}

/// Estimated new volume of a sphere of radius r tangent at a vertex `gap` outside the clump:
/// the part of the sphere beyond a plane parallel to the tangent plane at depth gap, i.e.
/// the clump's surface taken as flat there (the whole sphere if gap >= 2 r).
Real gain(Real gap, Real r) {
    return capVolume(std::min(gap, 2 * r), r);
}

/// splitmix64 (Steele, Lea & Flood 2014): a fixed, portable sequence for the shuffle.
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) : m_state(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }

private:
    std::uint64_t m_state;
};

/// The growing clump and every vertex's signed distance to its surface (positive outside).
class ClumpBuilder {
public:
    ClumpBuilder(const TriangleMesh& mesh, const std::vector<Vec3>& normals, Real size,
                 const ClumpFitOptions& options)
        : m_mesh(mesh), m_normals(normals), m_size(size), m_options(options),
          m_gap(mesh.vertices.size(), kInfinity) {}

    /// Whether vertex v is far enough from the clump to take a sphere (d_min).
    bool uncovered(std::size_t v) const {
        return m_normals[v] != Vec3::Zero() && m_gap[v] >= m_options.skipDistance * m_size;
    }
    /// Signed distance of vertex v to the clump's surface, m (+infinity before any sphere).
    Real gap(std::size_t v) const { return m_gap[v]; }

    /// Radius of the sphere tangent at v, uncapped.
    Real growRadius(std::size_t v) const {
        return tangentRadius(m_mesh.vertices, m_mesh.vertices[v], m_normals[v]);
    }
    /// The cap of a sphere tangent at v: half the distance along the inward normal to where
    /// it leaves the solid, so that the sphere's diameter along n, and its centre, are inside.
    Real radiusCap(std::size_t v) const {
        return 0.5 * rayExit(m_mesh, m_mesh.vertices[v], m_normals[v], kRayStartFraction * m_size);
    }
    /// Whether a sphere of radius r (m) passes r_min.
    bool largeEnough(Real r) const { return std::isfinite(r) && r >= m_options.minRadius * m_size; }

    /// Adds the sphere of radius r tangent at v and updates every vertex's distance.
    void add(std::size_t v, Real r) {
        const Vec3 centre = m_mesh.vertices[v] + r * m_normals[v];
        m_spheres.push_back({centre, r});
        for (std::size_t i = 0; i < m_gap.size(); ++i)
            m_gap[i] = std::min(m_gap[i], (m_mesh.vertices[i] - centre).norm() - r);
    }
    /// Whether the target count is reached.
    bool full() const { return int(m_spheres.size()) >= m_options.targetSpheres; }
    /// The spheres so far, in the mesh's frame.
    const std::vector<Sphere>& spheres() const { return m_spheres; }

private:
    const TriangleMesh& m_mesh;
    const std::vector<Vec3>& m_normals;
    Real m_size;
    const ClumpFitOptions& m_options;
    std::vector<Real> m_gap;
    std::vector<Sphere> m_spheres;
};

/// Greedy: every step adds the candidate sphere of greatest estimated new volume (gain).
void growGreatestGain(ClumpBuilder& builder, const std::vector<std::size_t>& candidates) {
    std::vector<Real> radius(candidates.size(), 0.0);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (builder.uncovered(candidates[c])) radius[c] = builder.growRadius(candidates[c]);
    }
    std::vector<char> capped(candidates.size(), 0);
    while (!builder.full()) {
        std::size_t best = candidates.size();
        Real bestGain = 0;
        for (std::size_t c = 0; c < candidates.size(); ++c) {
            if (!builder.largeEnough(radius[c]) || !builder.uncovered(candidates[c])) continue;
            const Real g = gain(builder.gap(candidates[c]), radius[c]);
            if (g > bestGain) {
                bestGain = g;
                best = c;
            }
        }
        if (best == candidates.size()) return;
        if (!capped[best]) {
            // The cap needs an O(triangles) ray, so it is applied only to the winner; it
            // lowers the radius and so the gain, and the choice is made again.
            radius[best] = std::min(radius[best], builder.radiusCap(candidates[best]));
            capped[best] = 1;
            continue;
        }
        builder.add(candidates[best], radius[best]);
        radius[best] = 0; // each vertex carries at most one sphere
    }
}

/// Ferellec & McDowell (2010): the vertices in shuffled order, each taking its sphere unless
/// it is within d_min of the clump or its sphere is below r_min.
void growShuffled(ClumpBuilder& builder, std::vector<std::size_t> order, std::uint64_t seed) {
    SplitMix64 random(seed);
    for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[random.next() % i]); // Fisher-Yates
    for (const std::size_t v : order) {
        if (builder.full()) return;
        if (!builder.uncovered(v)) continue;
        const Real r = std::min(builder.growRadius(v), builder.radiusCap(v));
        if (builder.largeEnough(r)) builder.add(v, r);
    }
}

Real axisAngle(const Vec3& a, const Vec3& b) {
    return std::acos(std::min(Real(1), std::abs(a.normalized().dot(b.normalized()))));
}

bool axisDefined(const Vec3& moments, int i) {
    for (int j = 0; j < 3; ++j) {
        if (j == i) continue;
        if (std::abs(moments[i] - moments[j]) <= kAxisDefinedGap * std::max(moments[i], moments[j]))
            return false;
    }
    return true;
}

/// The clump after the volume match, and what it took.
struct RadiusOffset {
    /// The common radius increase, m (negative if the raw clump was too large).
    Real delta;
    /// The clump with radii r + delta.
    TemplateFit clump;
    /// Volume of the clump before the offset, m^3.
    Real unmatchedVolume = 0;
};

std::vector<Sphere> withOffset(const std::vector<Sphere>& spheres, Real delta) {
    std::vector<Sphere> out = spheres;
    for (Sphere& s : out)
        s.radius += delta;
    return out;
}

RadiusOffset withoutOffset(const std::vector<Sphere>& spheres, const ClumpFitOptions& options) {
    RadiusOffset result{0, makeClumpTemplate(spheres, options.voxel)};
    result.unmatchedVolume = result.clump.shape.volume;
    return result;
}

/// Grows (or shrinks) every radius by one delta until the union's volume is the mesh's to
/// within the voxel tolerance: secant iterations on V(delta), the first step taking
/// dV/d(delta) as the mesh's surface area. Radii stay at least half the smallest raw radius.
RadiusOffset matchVolume(const std::vector<Sphere>& spheres, Real meshVolume, Real area,
                         const ClumpFitOptions& options) {
    Real smallest = spheres.front().radius;
    for (const Sphere& s : spheres)
        smallest = std::min(smallest, s.radius);
    const Real lowest = -0.5 * smallest;

    RadiusOffset result = withoutOffset(spheres, options);
    Real previousDelta = 0, previousVolume = result.unmatchedVolume, slope = area;
    for (int iteration = 0; iteration < kMaxOffsetIterations; ++iteration) {
        const Real volume = result.clump.shape.volume;
        if (std::abs(volume / meshVolume - 1) <= options.voxel.relativeTolerance) break;
        if (iteration > 0 && result.delta != previousDelta) {
            slope = (volume - previousVolume) / (result.delta - previousDelta);
        }
        if (!(slope > 0)) break; // the voxel noise swamps the change: stop where we are
        const Real next = std::max(lowest, result.delta + (meshVolume - volume) / slope);
        if (next == result.delta) break;
        previousDelta = result.delta;
        previousVolume = volume;
        result.delta = next;
        result.clump = makeClumpTemplate(withOffset(spheres, next), options.voxel);
    }
    return result;
}

} // namespace

ClumpFit fitClump(const TriangleMesh& outwardMesh, const ClumpFitOptions& options) {
    validate(options);
    const MassProperties solid = solidMassProperties(outwardMesh, 1.0);
    const Real size = std::cbrt(6 * solid.volume / std::numbers::pi);

    TriangleMesh mesh = outwardMesh;
    const auto wanted = std::int64_t(options.verticesPerSphere) * options.targetSpheres;
    while (std::int64_t(mesh.vertices.size()) < wanted)
        mesh = subdivided(mesh);
    const std::vector<Vec3> normals = inwardNormals(mesh);

    const std::size_t stride = (mesh.vertices.size() + kMaxCandidates - 1) / kMaxCandidates;
    std::vector<std::size_t> candidates;
    for (std::size_t v = 0; v < mesh.vertices.size(); v += stride)
        candidates.push_back(v);

    ClumpBuilder builder(mesh, normals, size, options);
    if (options.order == VertexOrder::GreatestGain)
        growGreatestGain(builder, candidates);
    else
        growShuffled(builder, candidates, options.seed);
    if (builder.spheres().empty()) {
        throw InputError(fmt::format("clump fit: no vertex can carry a sphere of radius at "
                                     "least r_min = {} x {:.6g} m",
                                     options.minRadius, size));
    }

    const Real area = surfaceArea(mesh);
    const RadiusOffset offset = options.matchVolume
                                    ? matchVolume(builder.spheres(), solid.volume, area, options)
                                    : withoutOffset(builder.spheres(), options);
    ClumpFit fit{offset.clump, {}};
    ClumpFitReport& report = fit.report;
    report.sphereCount = int(builder.spheres().size());
    report.vertexCount = int(mesh.vertices.size());
    report.particleSize = size;
    report.meshVolume = solid.volume;
    report.clumpVolume = fit.clump.shape.volume;
    report.volumeRatio = report.clumpVolume / report.meshVolume;
    report.unmatchedVolumeRatio = offset.unmatchedVolume / report.meshVolume;
    report.radiusOffset = offset.delta / size;
    Real sum = 0, largest = 0;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        // Outside the clump the gap is the exact distance; inside, -gap is the depth below
        // the surface of the deepest containing sphere.
        // Growing every radius by delta moves every such distance by -delta.
        const Real distance = std::abs(builder.gap(v) - offset.delta);
        sum += distance;
        largest = std::max(largest, distance);
    }
    report.meanSurfaceDistance = sum / Real(mesh.vertices.size()) / size;
    report.maxSurfaceDistance = largest / size;
    report.centroidOffset = (fit.clump.centroid - solid.centroid).norm() / size;
    report.meshPrincipalMoments = solid.principalMoments;
    report.clumpPrincipalMoments = fit.clump.shape.principalMomentsPerDensity;
    const Mat3 clumpAxes = fit.clump.bodyToInput.toRotationMatrix();
    for (int i = 0; i < 3; ++i) {
        report.axisAngles[i] = axisDefined(solid.principalMoments, i)
                                   ? axisAngle(clumpAxes.col(i), solid.principalAxes.col(i))
                                   : std::numeric_limits<Real>::quiet_NaN();
    }
    return fit;
}

} // namespace abrade
