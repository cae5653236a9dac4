#include "abrade/shape/OrientationSearch.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace abrade {

namespace {

using Vec2 = Eigen::Matrix<Real, 2, 1>;

constexpr Real kHalfPi = 0.5 * std::numbers::pi;
constexpr Real kTwoPi = 2.0 * std::numbers::pi;
// Golden angle, rad: successive Fibonacci-lattice azimuths and successive rotations of the
// pattern-search directions never repeat.
const Real kGoldenAngle = std::numbers::pi * (3.0 - std::sqrt(5.0));
// A local search gives up after this many evaluations (it normally stops far earlier, when
// its step falls below the angular tolerance).
constexpr int kMaxLocalEvaluations = 6000;
// Pattern directions tried around the current point at each step.
constexpr int kPatternDirections = 8;
// Directions whose extreme members seed the active set of a search, and the most times the
// active set is grown (each round adds at most four members; a handful of rounds is usual).
constexpr int kSeedDirections = 300;
constexpr int kMaxRounds = 64;

void validate(const OrientationSearchOptions& o) {
    if (o.coarseDirections <= 0 || o.refineStarts <= 0 || !(o.angularTolerance > 0)) {
        throw InputError(fmt::format("orientation search: coarseDirections = {}, refineStarts "
                                     "= {}, angularTolerance = {}; expected all positive",
                                     o.coarseDirections, o.refineStarts, o.angularTolerance));
    }
}

// Two unit vectors completing u to a right-handed orthonormal basis (t1, t2, u); a smooth
// function of u away from the axis switch, which is all the local search needs.
void tangentBasis(const Vec3& u, Vec3& t1, Vec3& t2) {
    const Vec3 helper = std::abs(u.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
    t1 = helper.cross(u).normalized();
    t2 = u.cross(t1);
}

struct DirectionValue {
    Real value;
    Vec3 direction;
};

using DirectionFunction = std::function<Real(const Vec3&)>;

// n quasi-uniform directions over the upper hemisphere (a Fibonacci lattice: equal-area rows
// in z, azimuths advancing by the golden angle).
std::vector<Vec3> hemisphereLattice(int n) {
    std::vector<Vec3> directions;
    directions.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const Real z = (i + 0.5) / n;
        const Real r = std::sqrt(1.0 - z * z);
        const Real phi = kGoldenAngle * i;
        directions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
    return directions;
}

// Rotating pattern search on the sphere: try kPatternDirections great-circle steps around the
// current point, move to the best one that improves, halve the step when none does. The
// pattern turns by the golden angle after every step, so a kinked valley that one pattern
// straddles is followed by a later one.
DirectionValue localSearch(const DirectionFunction& f, DirectionValue start, Real step,
                           Real tolerance) {
    DirectionValue current = start;
    const Real maxStep = step;
    Real offset = 0;
    int evaluations = 0;
    while (step > tolerance && evaluations < kMaxLocalEvaluations) {
        Vec3 t1, t2;
        tangentBasis(current.direction, t1, t2);
        DirectionValue best = current;
        for (int k = 0; k < kPatternDirections; ++k) {
            const Real psi = offset + kTwoPi * k / kPatternDirections;
            const Vec3 along = std::cos(psi) * t1 + std::sin(psi) * t2;
            const Vec3 trial =
                (std::cos(step) * current.direction + std::sin(step) * along).normalized();
            const Real value = f(trial);
            ++evaluations;
            if (value < best.value) best = {value, trial};
        }
        if (best.value < current.value) {
            current = best;
            step = std::min(maxStep, 2 * step);
        } else {
            step *= 0.5;
        }
        offset += kGoldenAngle;
    }
    return current;
}

// Minimum of f over directions, for f(u) = f(−u): a Fibonacci lattice over the upper
// hemisphere, then the local search from each hint and from the best grid points that are at
// least two grid spacings apart (antipodes counted as the same direction).
DirectionValue minimizeOverDirections(const DirectionFunction& f, const OrientationSearchOptions& o,
                                      std::span<const Vec3> hints) {
    validate(o);
    const int n = o.coarseDirections;
    std::vector<DirectionValue> grid;
    for (const Vec3& u : hemisphereLattice(n))
        grid.push_back({f(u), u});
    std::vector<std::size_t> order(grid.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return grid[a].value < grid[b].value; });
    // Area per lattice point of the hemisphere is 2π/n.
    const Real spacing = std::sqrt(kTwoPi / n);
    const Real separation = std::cos(2 * spacing);
    std::vector<DirectionValue> starts;
    for (const Vec3& h : hints) {
        if (!(h.norm() > 0) || !h.allFinite())
            throw InputError("orientation search: a start direction is zero or not finite");
        const Vec3 u = h.normalized();
        starts.push_back({f(u), u});
    }
    const std::size_t wanted = starts.size() + static_cast<std::size_t>(o.refineStarts);
    for (const std::size_t i : order) {
        const bool distinct = std::all_of(starts.begin(), starts.end(), [&](const auto& s) {
            return std::abs(s.direction.dot(grid[i].direction)) < separation;
        });
        if (distinct) starts.push_back(grid[i]);
        if (starts.size() == wanted) break;
    }
    DirectionValue best{std::numeric_limits<Real>::infinity(), Vec3::UnitZ()};
    for (const DirectionValue& s : starts) {
        const DirectionValue local = localSearch(f, s, spacing, o.angularTolerance);
        if (local.value < best.value) best = local;
    }
    return best;
}

bool allPoints(const SupportSet& set) {
    return std::all_of(set.radii.begin(), set.radii.end(), [](Real r) { return r == 0; });
}

Real cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull of planar points, counter-clockwise, without collinear points (Andrew's
// monotone chain). `points` is sorted in place; `hull` is overwritten.
void convexHull(std::vector<Vec2>& points, std::vector<Vec2>& hull) {
    std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    hull.assign(2 * points.size(), Vec2::Zero());
    std::size_t k = 0;
    for (const Vec2& p : points) {
        while (k >= 2 && cross2(hull[k - 2], hull[k - 1], p) <= 0)
            --k;
        hull[k++] = p;
    }
    const std::size_t lower = k + 1;
    for (std::size_t i = points.size() - 1; i-- > 0;) {
        while (k >= lower && cross2(hull[k - 2], hull[k - 1], points[i]) <= 0)
            --k;
        hull[k++] = points[i];
    }
    hull.resize(k > 1 ? k - 1 : k);
}

// Angle reduced into [0, period).
Real wrap(Real angle, Real period) {
    Real r = std::fmod(angle, period);
    if (r < 0) r += period;
    return r >= period ? 0.0 : r;
}

// Smallest square holding a convex polygon (CCW, no collinear vertices), and its angle.
// F(θ) = max(w(θ), w(θ + π/2)) has period π/2; between the angles where an edge normal is
// parallel to a square edge, the four touching vertices are fixed, both widths are positive
// sinusoids (concave there), and the minimum of their maximum is at an end of the interval
// or where they cross. All those candidates are evaluated: the result is exact.
struct PlanarSquare {
    Real side;
    Real angle;
};

class PolygonSquare {
public:
    PlanarSquare solve(const std::vector<Vec2>& hull) {
        const std::size_t h = hull.size();
        if (h == 1) return {0.0, 0.0};
        m_normalAngle.resize(h);
        for (std::size_t k = 0; k < h; ++k) {
            const Vec2 e = hull[(k + 1) % h] - hull[k];
            // Outward normal of a counter-clockwise edge: the edge turned clockwise.
            m_normalAngle[k] = std::atan2(-e.x(), e.y());
        }
        // Normal angles relative to edge 0 increase around a convex polygon.
        m_relative.resize(h);
        for (std::size_t k = 0; k < h; ++k)
            m_relative[k] = k == 0 ? 0.0 : wrap(m_normalAngle[k] - m_normalAngle[0], kTwoPi);
        m_breaks.clear();
        m_breaks.push_back(0.0);
        m_breaks.push_back(kHalfPi);
        for (const Real a : m_normalAngle)
            m_breaks.push_back(wrap(a, kHalfPi));
        std::sort(m_breaks.begin(), m_breaks.end());

        PlanarSquare best{std::numeric_limits<Real>::infinity(), 0.0};
        for (std::size_t i = 0; i + 1 < m_breaks.size(); ++i) {
            const Real t0 = m_breaks[i];
            const Real t1 = m_breaks[i + 1];
            if (!(t1 > t0)) continue;
            const Real mid = 0.5 * (t0 + t1);
            const Vec2 d1 = hull[support(hull, mid)] - hull[support(hull, mid + std::numbers::pi)];
            const Vec2 d2 =
                hull[support(hull, mid + kHalfPi)] - hull[support(hull, mid + 3 * kHalfPi)];
            const auto side = [&](Real t) {
                const Real c = std::cos(t), s = std::sin(t);
                return std::max(d1.x() * c + d1.y() * s, -d2.x() * s + d2.y() * c);
            };
            consider(best, t0, side(t0));
            consider(best, t1, side(t1));
            // w1 − w2 = A cos θ + B sin θ vanishes at atan2(B, A) + π/2 (mod π).
            const Real a = d1.x() - d2.y();
            const Real b = d1.y() + d2.x();
            if (a != 0 || b != 0) {
                const Real root = t0 + wrap(std::atan2(b, a) + kHalfPi - t0, std::numbers::pi);
                if (root <= t1) consider(best, root, side(root));
            }
        }
        return best;
    }

private:
    static void consider(PlanarSquare& best, Real angle, Real side) {
        if (side < best.side) best = {side, angle};
    }

    // Index of the hull vertex farthest along the direction at angle t: vertex k (k ≥ 1)
    // owns the normal angles between edges k − 1 and k, vertex 0 the rest.
    std::size_t support(const std::vector<Vec2>& hull, Real t) const {
        const Real r = wrap(t - m_normalAngle[0], kTwoPi);
        const auto k = static_cast<std::size_t>(
            std::upper_bound(m_relative.begin(), m_relative.end(), r) - m_relative.begin());
        return k == hull.size() ? 0 : k;
    }

    std::vector<Real> m_normalAngle, m_relative, m_breaks;
};

// Width of projected discs (centre, radius) along the planar direction at angle t.
Real planarWidth(const std::vector<Vec2>& centres, const std::vector<Real>& radii, Real t) {
    const Vec2 d(std::cos(t), std::sin(t));
    Real high = -std::numeric_limits<Real>::infinity();
    Real low = std::numeric_limits<Real>::infinity();
    for (std::size_t i = 0; i < centres.size(); ++i) {
        const Real x = centres[i].dot(d);
        high = std::max(high, x + radii[i]);
        low = std::min(low, x - radii[i]);
    }
    return high - low;
}

// Smallest square holding projected discs: the support function of a union of discs has
// no simple breakpoints, so θ is scanned at 1° and the best three samples refined by
// golden-section search over ±1°.
PlanarSquare discSquare(const std::vector<Vec2>& centres, const std::vector<Real>& radii) {
    const auto side = [&](Real t) {
        return std::max(planarWidth(centres, radii, t), planarWidth(centres, radii, t + kHalfPi));
    };
    constexpr int kSamples = 90;
    const Real delta = kHalfPi / kSamples;
    std::vector<std::pair<Real, Real>> samples; // (side, angle)
    for (int i = 0; i < kSamples; ++i) {
        const Real t = delta * i;
        samples.push_back({side(t), t});
    }
    std::sort(samples.begin(), samples.end());
    PlanarSquare best{samples.front().first, samples.front().second};
    const Real invPhi = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int s = 0; s < 3 && s < kSamples; ++s) {
        Real a = samples[static_cast<std::size_t>(s)].second - delta;
        Real b = samples[static_cast<std::size_t>(s)].second + delta;
        Real c = b - invPhi * (b - a);
        Real d = a + invPhi * (b - a);
        Real fc = side(c);
        Real fd = side(d);
        while (b - a > 1e-12) {
            if (fc < fd) {
                b = d;
                d = c;
                fd = fc;
                c = b - invPhi * (b - a);
                fc = side(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + invPhi * (b - a);
                fd = side(d);
            }
        }
        const Real t = 0.5 * (a + b);
        const Real value = side(t);
        if (value < best.side) best = {value, t};
    }
    return best;
}

// The smallest square for passing direction u, with the reusable buffers of one search.
class ProjectedSquare {
public:
    explicit ProjectedSquare(const SupportSet& set) : m_set(set), m_points(allPoints(set)) {}

    PlanarSquare solve(const Vec3& u, Vec3& e1, Vec3& e2) {
        tangentBasis(u, e1, e2);
        m_projected.resize(m_set.centres.size());
        for (std::size_t i = 0; i < m_set.centres.size(); ++i)
            m_projected[i] = Vec2(m_set.centres[i].dot(e1), m_set.centres[i].dot(e2));
        if (!m_points) return discSquare(m_projected, m_set.radii);
        convexHull(m_projected, m_hull);
        return m_polygon.solve(m_hull);
    }

private:
    const SupportSet& m_set;
    bool m_points;
    std::vector<Vec2> m_projected, m_hull;
    PolygonSquare m_polygon;
};

// The members of a support set that can touch a supporting plane, grown on demand. A search
// over the members finds orientation o with value F_sub(o) = min F_sub; if the full set gives
// the same value at o, then min F_sub <= min F_full <= F_full(o) = F_sub(o): o is optimal for
// the full set too, because every width of a subset is at most that of the full set. If not,
// the members touching the planes at o are added and the search runs again. Seeded with the
// members extreme along a lattice of directions, this leaves a few hundred of the thousands
// of vertices of a fine mesh, which is what makes the searches fast.
class ActiveSet {
public:
    explicit ActiveSet(const SupportSet& set) : m_set(set), m_chosen(set.centres.size(), 0) {
        for (const Vec3& d : hemisphereLattice(kSeedDirections))
            addSupports(d);
    }

    // Marks the members touching the two planes normal to d.
    void addSupports(const Vec3& d) {
        std::size_t high = 0, low = 0;
        Real highValue = -std::numeric_limits<Real>::infinity();
        Real lowValue = std::numeric_limits<Real>::infinity();
        for (std::size_t i = 0; i < m_set.centres.size(); ++i) {
            const Real x = m_set.centres[i].dot(d);
            if (x + m_set.radii[i] > highValue) {
                highValue = x + m_set.radii[i];
                high = i;
            }
            if (x - m_set.radii[i] < lowValue) {
                lowValue = x - m_set.radii[i];
                low = i;
            }
        }
        m_chosen[high] = 1;
        m_chosen[low] = 1;
    }

    SupportSet members() const {
        SupportSet subset;
        for (std::size_t i = 0; i < m_chosen.size(); ++i) {
            if (!m_chosen[i]) continue;
            subset.centres.push_back(m_set.centres[i]);
            subset.radii.push_back(m_set.radii[i]);
        }
        return subset;
    }

private:
    const SupportSet& m_set;
    std::vector<char> m_chosen;
};

} // namespace

SupportSet supportOf(const TriangleMesh& mesh) {
    if (mesh.vertices.empty())
        throw InputError("shape measures: the triangle mesh has no vertex; expected a solid");
    return {mesh.vertices, std::vector<Real>(mesh.vertices.size(), 0.0)};
}

SupportSet supportOf(std::span<const Sphere> spheres) {
    if (spheres.empty())
        throw InputError("shape measures: the clump has no sphere; expected at least one");
    SupportSet set;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
        if (!(spheres[i].radius >= 0)) {
            throw InputError(fmt::format("shape measures: sphere {} has radius {}; expected a "
                                         "non-negative radius",
                                         i, spheres[i].radius));
        }
        set.centres.push_back(spheres[i].centre);
        set.radii.push_back(spheres[i].radius);
    }
    return set;
}

Real widthAlong(const SupportSet& set, const Vec3& d) {
    Real high = -std::numeric_limits<Real>::infinity();
    Real low = std::numeric_limits<Real>::infinity();
    for (std::size_t i = 0; i < set.centres.size(); ++i) {
        const Real x = set.centres[i].dot(d);
        high = std::max(high, x + set.radii[i]);
        low = std::min(low, x - set.radii[i]);
    }
    return high - low;
}

DirectionalWidth greatestWidth(const SupportSet& set) {
    const std::size_t n = set.centres.size();
    std::size_t bestI = 0, bestJ = 0;
    if (allPoints(set)) {
        // Compare squared distances: one square root in all.
        Real best = -1;
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = i + 1; j < n; ++j) {
                const Real d2 = (set.centres[j] - set.centres[i]).squaredNorm();
                if (d2 > best) {
                    best = d2;
                    bestI = i;
                    bestJ = j;
                }
            }
        }
    } else {
        Real best = -1;
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = i; j < n; ++j) {
                const Real w =
                    (set.centres[j] - set.centres[i]).norm() + set.radii[i] + set.radii[j];
                if (w > best) {
                    best = w;
                    bestI = i;
                    bestJ = j;
                }
            }
        }
    }
    const Vec3 d = set.centres[bestJ] - set.centres[bestI];
    const Real norm = d.norm();
    return {norm + set.radii[bestI] + set.radii[bestJ], norm > 0 ? Vec3(d / norm) : Vec3::UnitX()};
}

DirectionalWidth leastWidth(const SupportSet& set, const OrientationSearchOptions& options,
                            std::span<const Vec3> hints) {
    ActiveSet active(set);
    for (int round = 0;; ++round) {
        const SupportSet members = active.members();
        const DirectionValue best = minimizeOverDirections(
            [&](const Vec3& u) { return widthAlong(members, u); }, options, hints);
        const Real full = widthAlong(set, best.direction);
        if (full <= best.value || round == kMaxRounds) return {full, best.direction};
        active.addSupports(best.direction);
    }
}

SquareAperture smallestSquareAperture(const SupportSet& set,
                                      const OrientationSearchOptions& options,
                                      std::span<const Vec3> hints) {
    ActiveSet active(set);
    for (int round = 0;; ++round) {
        const SupportSet members = active.members();
        ProjectedSquare square(members);
        const DirectionValue best = minimizeOverDirections(
            [&](const Vec3& u) {
                Vec3 e1, e2;
                return square.solve(u, e1, e2).side;
            },
            options, hints);
        Vec3 t1, t2;
        const PlanarSquare planar = square.solve(best.direction, t1, t2);
        const Real c = std::cos(planar.angle), s = std::sin(planar.angle);
        const Vec3 e1 = c * t1 + s * t2;
        const Vec3 e2 = -s * t1 + c * t2;
        // Both sides by the same 3-D formula, so that the subset's value is exactly a lower
        // bound of the full set's.
        const Real full = std::max(widthAlong(set, e1), widthAlong(set, e2));
        const Real partial = std::max(widthAlong(members, e1), widthAlong(members, e2));
        if (full <= partial || round == kMaxRounds) return {full, best.direction, e1, e2};
        active.addSupports(e1);
        active.addSupports(e2);
    }
}

} // namespace abrade
