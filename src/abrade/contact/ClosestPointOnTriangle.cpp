#include "abrade/contact/ClosestPointOnTriangle.hpp"

#include "abrade/shape/TriangleMesh.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace abrade {

namespace {

// Below this sine of its largest angle a triangle's computed normal has a relative error of
// ~1e-16 / 1e-8 = 1e-8, while its height (|n| over the longest edge) is at most 1e-8 of its
// shortest edge: the three edges alone then locate the closest point as well as the face.
constexpr Real kSliverSine = 1e-8;

struct SegmentPoint {
    Vec3 point;
    Real t;     // position along the segment, 0 at its start and 1 at its end
    Real dist2; // squared distance to the query point
};

inline SegmentPoint closestOnSegment(const Vec3& p, const Vec3& start, const Vec3& end) {
    const Vec3 edge = end - start;
    const Real len2 = edge.squaredNorm();
    const Real t = len2 > 0 ? std::clamp((p - start).dot(edge) / len2, Real(0), Real(1)) : 0;
    // A clamped point is the corner itself, so that vertex regions return it exactly.
    const Vec3 point = t <= 0 ? start : (t >= 1 ? end : Vec3(start + t * edge));
    return {point, t, (p - point).squaredNorm()};
}

} // namespace

TriangleClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                            const Vec3& c) {
    return closestPointOnTriangle(p, a, b, c, triangleShape(a, b, c));
}

TriangleClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                            const Vec3& c, const TriangleShape& shape) {
    const std::array<const Vec3*, 3> corner{&a, &b, &c};
    const Vec3& n = shape.cross;
    const Real nn = n.squaredNorm();
    const Real lab = shape.lab, lbc = shape.lbc, lca = shape.lca;
    const Real longest = std::max({lab, lbc, lca});
    // Product of the two shortest squared edges: nn / that is sin² of the largest angle.
    const Real shortPair = longest > 0 ? lab * lbc * lca / longest : 0;

    // Which edges (k joins corners k and k + 1) may hold the closest point: all three
    // unless the face test narrows them down.
    std::array<bool, 3> candidate{true, true, true};
    if (nn > kSliverSine * kSliverSine * shortPair) {
        // Weight of each corner = signed area of the sub-triangle (p, next, next-but-one)
        // along n, over the full area along n; p need not lie in the plane, because the
        // out-of-plane part of p contributes nothing along n. Each weight is measured from
        // its own edge so that none is a difference of the other two.
        const std::array<Real, 3> w{n.dot((c - b).cross(p - b)), n.dot((a - c).cross(p - c)),
                                    n.dot((b - a).cross(p - a))};
        const int negative = (w[0] < 0) + (w[1] < 0) + (w[2] < 0);
        if (negative == 0) {
            const Real sum = w[0] + w[1] + w[2];
            return {p - (n.dot(p - a) / nn) * n, Vec3(w[0], w[1], w[2]) / sum,
                    TriangleRegion::Face};
        }
        // The projection is outside, and by convexity the closest point is on the boundary.
        // Beyond one edge only (one negative weight, of the opposite corner), it is on that
        // edge's segment; beyond a corner's two edges (two negative), on one of the two
        // segments that meet there. Where roundoff flips a sign, the projection is within
        // roundoff of the dividing line, and so is the answer.
        if (negative == 1) {
            const int j = w[0] < 0 ? 0 : (w[1] < 0 ? 1 : 2);
            candidate = {false, false, false};
            candidate[static_cast<std::size_t>((j + 1) % 3)] = true;
        } else if (negative == 2) {
            const int j = w[0] >= 0 ? 0 : (w[1] >= 0 ? 1 : 2);
            candidate[static_cast<std::size_t>((j + 1) % 3)] = false;
        }
    }

    SegmentPoint best{Vec3::Zero(), 0, std::numeric_limits<Real>::infinity()};
    int bestEdge = 0;
    for (int k = 0; k < 3; ++k) {
        if (!candidate[static_cast<std::size_t>(k)]) continue;
        const SegmentPoint s = closestOnSegment(p, *corner[k], *corner[(k + 1) % 3]);
        if (s.dist2 < best.dist2) {
            best = s;
            bestEdge = k;
        }
    }
    const int next = (bestEdge + 1) % 3;
    TriangleClosestPoint result{best.point, Vec3::Zero(), TriangleRegion::Face};
    if (best.t <= 0) {
        result.barycentric[bestEdge] = 1;
        result.region =
            static_cast<TriangleRegion>(static_cast<int>(TriangleRegion::Vertex0) + bestEdge);
    } else if (best.t >= 1) {
        result.barycentric[next] = 1;
        result.region =
            static_cast<TriangleRegion>(static_cast<int>(TriangleRegion::Vertex0) + next);
    } else {
        result.barycentric[bestEdge] = 1 - best.t;
        result.barycentric[next] = best.t;
        result.region =
            static_cast<TriangleRegion>(static_cast<int>(TriangleRegion::Edge0) + bestEdge);
    }
    return result;
}

} // namespace abrade
