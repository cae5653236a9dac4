#include "MeshFixtures.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace abrade::test {

TriangleMesh gridMesh(int iu0, int iu1, int iv0, int iv1, Real cell,
                      const std::function<Vec3(Real, Real)>& map) {
    TriangleMesh mesh;
    const int nu = iu1 - iu0 + 1;
    auto id = [&](int i, int j) { return static_cast<std::int32_t>((j - iv0) * nu + (i - iu0)); };
    for (int j = iv0; j <= iv1; ++j) {
        for (int i = iu0; i <= iu1; ++i)
            mesh.vertices.push_back(map(i * cell, j * cell));
    }
    for (int j = iv0; j < iv1; ++j) {
        for (int i = iu0; i < iu1; ++i) {
            const std::int32_t v00 = id(i, j), v10 = id(i + 1, j), v01 = id(i, j + 1),
                               v11 = id(i + 1, j + 1);
            if ((i + j) % 2 == 0) {
                mesh.triangles.push_back({v00, v10, v11});
                mesh.triangles.push_back({v00, v11, v01});
            } else {
                mesh.triangles.push_back({v00, v10, v01});
                mesh.triangles.push_back({v10, v11, v01});
            }
        }
    }
    return mesh;
}

TriangleMesh flatGrid(int iu0, int iu1, int iv0, int iv1, Real cell) {
    return gridMesh(iu0, iu1, iv0, iv1, cell, [](Real u, Real v) { return Vec3(u, v, 0); });
}

namespace {

constexpr std::array<int, 8> kRingCounts{20, 20, 24, 32, 32, 40, 48, 48};
constexpr Real kRadiusJitter = 0.1; // cells
constexpr Real kAngleJitter = 0.2;  // fraction of the ring's angular step

} // namespace

TriangleMesh ringPatch(Real cell, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> unit(-1, 1);
    std::uniform_real_distribution<Real> phase(0, 1);
    constexpr Real kTwoPi = 2 * std::numbers::pi;

    TriangleMesh mesh;
    mesh.vertices.push_back(Vec3::Zero());
    // Unwrapped angles of each ring, increasing with the index.
    std::vector<std::vector<Real>> angles;
    std::vector<std::int32_t> ringStart;
    for (std::size_t k = 0; k < kRingCounts.size(); ++k) {
        const int n = kRingCounts[k];
        const Real step = kTwoPi / n;
        const Real offset = phase(rng) * step;
        ringStart.push_back(static_cast<std::int32_t>(mesh.vertices.size()));
        angles.emplace_back();
        for (int i = 0; i < n; ++i) {
            const Real angle = offset + (i + kAngleJitter * unit(rng)) * step;
            const Real radius = (static_cast<Real>(k) + 1 + kRadiusJitter * unit(rng)) * cell;
            angles.back().push_back(angle);
            mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0);
        }
    }
    const int n0 = kRingCounts[0];
    for (int i = 0; i < n0; ++i)
        mesh.triangles.push_back({0, ringStart[0] + i, ringStart[0] + (i + 1) % n0});
    // Loft between rings: walk both rings by angle, always advancing the one whose next
    // vertex comes first, so every triangle spans a small angle and is counter-clockwise.
    for (std::size_t k = 0; k + 1 < kRingCounts.size(); ++k) {
        const int na = kRingCounts[k], nb = kRingCounts[k + 1];
        auto angleOf = [&](std::size_t ring, int i, int n) {
            return angles[ring][static_cast<std::size_t>(i % n)] + (i / n) * kTwoPi;
        };
        auto vertexOf = [&](std::size_t ring, int i, int n) { return ringStart[ring] + i % n; };
        int i = 0, j = 0;
        while (i < na || j < nb) {
            const bool advanceInner =
                j == nb || (i < na && angleOf(k, i + 1, na) < angleOf(k + 1, j + 1, nb));
            if (advanceInner) {
                mesh.triangles.push_back(
                    {vertexOf(k, i, na), vertexOf(k + 1, j, nb), vertexOf(k, i + 1, na)});
                ++i;
            } else {
                mesh.triangles.push_back(
                    {vertexOf(k, i, na), vertexOf(k + 1, j, nb), vertexOf(k + 1, j + 1, nb)});
                ++j;
            }
        }
    }
    return mesh;
}

Real ringPatchInnerRadius(Real cell) {
    // The outer ring's vertices are at least (8 − jitter) cells out; its chords, 48 of them,
    // sag by at most r (1 − cos(step)) with a step of up to (1 + 2 · jitter) · 2π / 48.
    const Real radius = (static_cast<Real>(kRingCounts.size()) - kRadiusJitter) * cell;
    const Real step = (1 + 2 * kAngleJitter) * 2 * std::numbers::pi / kRingCounts.back();
    return radius * std::cos(step / 2);
}

TriangleMesh boxMesh(const Vec3& lo, const Vec3& hi) {
    TriangleMesh mesh;
    for (int v = 0; v < 8; ++v)
        mesh.vertices.emplace_back(v & 1 ? hi.x() : lo.x(), v & 2 ? hi.y() : lo.y(),
                                   v & 4 ? hi.z() : lo.z());
    // Each face as four corners in cyclic order, and its outward axis.
    const std::array<std::array<std::int32_t, 4>, 6> faces{
        {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}}};
    const Vec3 centre = 0.5 * (lo + hi);
    for (const auto& f : faces) {
        for (const std::array<std::int32_t, 3> tri :
             {std::array<std::int32_t, 3>{f[0], f[1], f[2]}, {f[0], f[2], f[3]}}) {
            const Vec3& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
            const Vec3& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
            const Vec3& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
            const bool outward = (b - a).cross(c - a).dot(a - centre) > 0;
            mesh.triangles.push_back(outward ? tri : std::array{tri[0], tri[2], tri[1]});
        }
    }
    return mesh;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Mat3& rotation, const Vec3& shift) {
    TriangleMesh out = mesh;
    for (Vec3& x : out.vertices)
        x = rotation * x + shift;
    return out;
}

Mat3 genericRotation() {
    return Eigen::AngleAxis<Real>(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
}

std::vector<std::int32_t> allTriangles(const TriangleMesh& mesh) {
    std::vector<std::int32_t> ids(mesh.triangles.size());
    for (std::size_t t = 0; t < ids.size(); ++t)
        ids[t] = static_cast<std::int32_t>(t);
    return ids;
}

std::vector<MeshContact> contactsWithAll(const TriangleMesh& mesh, const MeshTopology& topology,
                                         const Vec3& centre, Real radius) {
    std::vector<MeshContact> out;
    const std::vector<std::int32_t> candidates = allTriangles(mesh);
    sphereMeshContacts(mesh, topology, centre, radius, candidates, out);
    return out;
}

} // namespace abrade::test
