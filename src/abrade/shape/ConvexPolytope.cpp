#include "abrade/shape/ConvexPolytope.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace abrade {

namespace {

// Relative tolerance of the on-plane test, in units of the initial box size.
constexpr Real kRelativeTolerance = 1e-10;

// The point where the plane crosses segment pq, computed from the lexicographically smaller
// end so that the two faces sharing the edge get bit-identical points.
Vec3 crossing(const Vec3& p, Real dp, const Vec3& q, Real dq) {
    const bool pFirst =
        std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
    const Vec3& a = pFirst ? p : q;
    const Vec3& b = pFirst ? q : p;
    const Real da = pFirst ? dp : dq;
    const Real db = pFirst ? dq : dp;
    return a + (da / (da - db)) * (b - a);
}

// Index of a point already in `points` within `tolerance`, or a new one.
std::size_t weld(std::vector<Vec3>& points, const Vec3& p, Real tolerance) {
    for (std::size_t i = 0; i < points.size(); ++i) {
        if ((points[i] - p).norm() <= tolerance) return i;
    }
    points.push_back(p);
    return points.size() - 1;
}

} // namespace

ConvexPolytope::ConvexPolytope(const Vec3& h) {
    if (!(h.minCoeff() > 0) || !h.allFinite()) {
        throw InputError(fmt::format("convex polytope: half extents ({}, {}, {}); expected "
                                     "positive finite values",
                                     h.x(), h.y(), h.z()));
    }
    m_tolerance = kRelativeTolerance * h.norm();
    // Corner i has coordinate signs from its bits (bit k set: +h_k).
    const auto corner = [&](int i) {
        return Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    };
    // Faces -x, +x, -y, +y, -z, +z, corners counter-clockwise seen from outside.
    const std::array<std::array<int, 4>, 6> loops = {
        {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}};
    for (int f = 0; f < 6; ++f) {
        Vec3 normal = Vec3::Zero();
        normal[f / 2] = (f % 2) ? 1.0 : -1.0;
        Face face{normal, {}};
        for (const int c : loops[static_cast<std::size_t>(f)])
            face.loop.push_back(corner(c));
        m_faces.push_back(std::move(face));
    }
}

bool ConvexPolytope::cut(const Vec3& normalIn, Real offsetIn) {
    const Real length = normalIn.norm();
    if (!(length > 0) || !std::isfinite(offsetIn)) {
        throw InputError(fmt::format("convex polytope: cutting plane with normal ({}, {}, {}) "
                                     "and offset {}; expected a non-zero normal and a finite "
                                     "offset",
                                     normalIn.x(), normalIn.y(), normalIn.z(), offsetIn));
    }
    const Vec3 n = normalIn / length;
    const Real offset = offsetIn;
    const auto distance = [&](const Vec3& p) { return n.dot(p) - offset; };

    bool anyOutside = false, anyInside = false;
    for (const Face& f : m_faces) {
        for (const Vec3& p : f.loop) {
            const Real d = distance(p);
            anyOutside = anyOutside || d > m_tolerance;
            anyInside = anyInside || d < -m_tolerance;
        }
    }
    if (!anyOutside) return false;
    if (!anyInside) {
        throw InputError(fmt::format("convex polytope: the half-space n·x ≤ {} with n = ({}, "
                                     "{}, {}) holds no part of the polytope",
                                     offset, n.x(), n.y(), n.z()));
    }

    // Sutherland–Hodgman on every face; the points left on the plane form the new face.
    std::vector<Face> kept;
    std::vector<Vec3> onPlane;
    for (const Face& f : m_faces) {
        Face clipped{f.normal, {}};
        const std::size_t k = f.loop.size();
        for (std::size_t i = 0; i < k; ++i) {
            const Vec3& p = f.loop[i];
            const Vec3& q = f.loop[(i + 1) % k];
            const Real dp = distance(p), dq = distance(q);
            if (dp <= m_tolerance) clipped.loop.push_back(p);
            if (std::abs(dp) <= m_tolerance) weld(onPlane, p, m_tolerance);
            if ((dp < -m_tolerance && dq > m_tolerance) ||
                (dp > m_tolerance && dq < -m_tolerance)) {
                const Vec3 x = crossing(p, dp, q, dq);
                clipped.loop.push_back(x);
                weld(onPlane, x, m_tolerance);
            }
        }
        if (clipped.loop.size() >= 3) kept.push_back(std::move(clipped));
    }
    if (onPlane.size() >= 3) {
        // Order the cap counter-clockwise about n, seen from outside.
        Vec3 centre = Vec3::Zero();
        for (const Vec3& p : onPlane)
            centre += p;
        centre /= static_cast<Real>(onPlane.size());
        const Vec3 helper = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
        const Vec3 t1 = helper.cross(n).normalized();
        const Vec3 t2 = n.cross(t1);
        std::vector<std::pair<Real, Vec3>> byAngle;
        for (const Vec3& p : onPlane)
            byAngle.push_back({std::atan2((p - centre).dot(t2), (p - centre).dot(t1)), p});
        std::sort(byAngle.begin(), byAngle.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        Face cap{n, {}};
        for (const auto& [angle, p] : byAngle)
            cap.loop.push_back(p);
        kept.push_back(std::move(cap));
    }
    m_faces = std::move(kept);
    return true;
}

TriangleMesh ConvexPolytope::triangulate() const {
    TriangleMesh mesh;
    // Corners within the on-plane tolerance are one vertex (faces computed them separately).
    std::vector<std::vector<std::int32_t>> loops;
    for (const Face& f : m_faces) {
        std::vector<std::int32_t> loop;
        for (const Vec3& p : f.loop) {
            const auto v = static_cast<std::int32_t>(weld(mesh.vertices, p, 10 * m_tolerance));
            if (loop.empty() || loop.back() != v) loop.push_back(v);
        }
        while (loop.size() > 1 && loop.front() == loop.back())
            loop.pop_back();
        if (loop.size() >= 3) loops.push_back(std::move(loop));
    }
    for (const auto& loop : loops) {
        Vec3 centre = Vec3::Zero();
        for (const std::int32_t v : loop)
            centre += mesh.vertices[static_cast<std::size_t>(v)];
        centre /= static_cast<Real>(loop.size());
        const auto c = static_cast<std::int32_t>(mesh.vertices.size());
        mesh.vertices.push_back(centre);
        for (std::size_t i = 0; i < loop.size(); ++i)
            mesh.triangles.push_back({c, loop[i], loop[(i + 1) % loop.size()]});
    }
    return mesh;
}

} // namespace abrade
