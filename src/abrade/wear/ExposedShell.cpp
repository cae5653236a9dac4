#include "abrade/wear/ExposedShell.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace abrade {
namespace {

// Polar grid of the root cells: kRootBands bands over the hemisphere, each cut into cells
// of about one band width squared (at least kMinCellsPerBand), ~40 cells of ~0.4 rad.
constexpr int kRootBands = 4;
constexpr int kMinCellsPerBand = 3;
// Azimuthal phase of band i's cells: the fractional part of (i + 1) times the golden ratio,
// so that cell edges of neighbouring bands do not line up along meridians.
constexpr Real kGolden = 0.6180339887498949;
// Three-point Gauss-Legendre rule on [-1, 1].
constexpr int kGaussPoints = 3;
const Real kGaussNodes[kGaussPoints] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
constexpr Real kGaussWeights[kGaussPoints] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
// refine() stops splitting once there are this many sampled cells (a bound on the work of
// one event; the error estimate then reports what was reached).
constexpr std::size_t kMaxSampledCells = 40000;
// Share of its variance a sampled cell loses when split (see refine).
constexpr Real kSplitCut = 7.0 / 8.0;

// Radial integrals between a and b (a <= b) of t^2, t^3, t^4, factored so that a thin
// segment (b - a << b) keeps its relative precision.
Real radial2(Real a, Real b) {
    return (b - a) * (b * b + b * a + a * a) / 3.0;
}
Real radial3(Real a, Real b) {
    return (b - a) * (b + a) * (b * b + a * a) / 4.0;
}
Real radial4(Real a, Real b) {
    const Real a2 = a * a;
    const Real b2 = b * b;
    return (b - a) * (b2 * b2 + b2 * b * a + b2 * a2 + b * a2 * a + a2 * a2) / 5.0;
}

/// d t / d offset of familyExitDistance: mu t / sqrt(offset^2 mu^2 + rho^2).
Real exitSlope(Real mu, Real offset, Real rho, Real t) {
    const Real along = offset * mu;
    return mu * t / std::sqrt(along * along + rho * rho);
}

/// SplitMix64: a well-mixed 64-bit hash, for the sample positions.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/// A number in [0, 1) from a hash.
Real unitFraction(std::uint64_t hash) {
    return static_cast<Real>(hash >> 11) * 0x1.0p-53;
}

} // namespace

Real RecessionFamily::radiusAt(Real offset) const {
    return std::sqrt(offset * offset + circleRadius * circleRadius);
}

Sphere RecessionFamily::sphereAt(Real offset) const {
    return {circleCentre + offset * axis, radiusAt(offset)};
}

Real familyExitDistance(Real mu, Real offset, Real rho) {
    const Real along = offset * mu;
    const Real root = std::sqrt(along * along + rho * rho);
    return along >= 0.0 ? along + root : rho * rho / (root - along);
}

void ExposedShell::build(const RecessionFamily& family, std::span<const Sphere> occluders,
                         Real lowOffset, int depth) {
    m_family = family;
    m_lowOffset = lowOffset;
    m_occluders.clear();
    m_lists.clear();
    m_whole.clear();
    m_sampled.clear();
    m_samples.clear();
    m_lo.clear();
    m_hi.clear();
    const Vec3& u = family.axis;
    const Vec3 helper = std::abs(u.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
    m_e1 = (helper - helper.dot(u) * u).normalized();
    m_e2 = u.cross(m_e1);

    // Only members overlapping the receding sphere can cover part of the removed region,
    // which lies inside it.
    const Sphere member = family.sphereAt(family.startOffset);
    for (const Sphere& s : occluders) {
        if ((s.centre - member.centre).norm() >= s.radius + member.radius) continue;
        const Vec3 v = s.centre - family.circleCentre;
        m_lists.push_back(static_cast<int>(m_occluders.size()));
        m_occluders.push_back({Vec3(v.dot(u), v.dot(m_e1), v.dot(m_e2)), s.radius});
    }

    const Real step = 0.5 * std::numbers::pi / kRootBands;
    std::uint64_t id = 0;
    for (int i = 0; i < kRootBands; ++i) {
        const Real thetaHigh = i * step;
        const Real thetaLow = (i + 1) * step;
        const Real area = 2.0 * std::numbers::pi * (std::cos(thetaHigh) - std::cos(thetaLow));
        const int cells =
            std::max(kMinCellsPerBand, static_cast<int>(std::lround(area / (step * step))));
        const Real phase = std::fmod((i + 1) * kGolden, 1.0);
        for (int k = 0; k < cells; ++k) {
            const Real phiBegin = 2.0 * std::numbers::pi * (k + phase) / cells;
            const Real phiEnd = 2.0 * std::numbers::pi * (k + 1 + phase) / cells;
            const Cell cell{std::cos(thetaHigh),
                            std::sin(thetaHigh),
                            std::cos(thetaLow),
                            std::sin(thetaLow),
                            phiBegin,
                            phiEnd,
                            std::cos(phiBegin),
                            std::sin(phiBegin),
                            std::cos(phiEnd),
                            std::sin(phiEnd),
                            0,
                            ++id};
            visit(cell, 0, m_occluders.size(), depth);
        }
    }
}

ExposedShell::MidAngles ExposedShell::midAngles(const Cell& cell) {
    // The normalised sums of the edges' (cos, sin): no trigonometry below the polar grid.
    const Real cosSum = cell.cosHigh + cell.cosLow;
    const Real sinSum = cell.sinHigh + cell.sinLow;
    const Real thetaNorm = std::sqrt(cosSum * cosSum + sinSum * sinSum);
    const Real cosPhiSum = cell.cosBegin + cell.cosEnd;
    const Real sinPhiSum = cell.sinBegin + cell.sinEnd;
    const Real phiNorm = std::sqrt(cosPhiSum * cosPhiSum + sinPhiSum * sinPhiSum);
    return {cosSum / thetaNorm, sinSum / thetaNorm, cosPhiSum / phiNorm, sinPhiSum / phiNorm};
}

ExposedShell::Bound ExposedShell::bound(const Cell& cell, Real innerOffset) const {
    const MidAngles mid = midAngles(cell);
    const Vec3 c(mid.cosTheta, mid.sinTheta * mid.cosPhi, mid.sinTheta * mid.sinPhi);

    // Directions within `chord` of the centre direction c, distances from P in [tMin,
    // tMax] (both exits are monotonic in mu, so their extremes are on the cell's edges);
    // |t w - tMid c| <= |t - tMid| + tMid |w - c|.
    const Real rho = m_family.circleRadius;
    const Real tMin = std::min(familyExitDistance(cell.cosHigh, innerOffset, rho),
                               familyExitDistance(cell.cosLow, innerOffset, rho));
    const Real tMax = std::max(familyExitDistance(cell.cosHigh, m_family.startOffset, rho),
                               familyExitDistance(cell.cosLow, m_family.startOffset, rho));
    Real chord2 = 0.0;
    for (const auto& [cosT, sinT] :
         {std::pair{cell.cosHigh, cell.sinHigh}, std::pair{cell.cosLow, cell.sinLow}}) {
        for (const auto& [cosP, sinP] :
             {std::pair{cell.cosBegin, cell.sinBegin}, std::pair{cell.cosEnd, cell.sinEnd}}) {
            chord2 = std::max(chord2, (Vec3(cosT, sinT * cosP, sinT * sinP) - c).squaredNorm());
        }
    }
    const Real tMid = 0.5 * (tMin + tMax);
    return {tMid * c, 0.5 * (tMax - tMin) + tMid * std::sqrt(chord2)};
}

ExposedShell::Contact ExposedShell::contact(const Occluder& o, const Bound& b) {
    const Real distance2 = (o.centre - b.centre).squaredNorm();
    if (o.radius > b.radius && distance2 <= (o.radius - b.radius) * (o.radius - b.radius)) {
        return Contact::kContains;
    }
    return distance2 < (o.radius + b.radius) * (o.radius + b.radius) ? Contact::kTouches
                                                                     : Contact::kMisses;
}

void ExposedShell::visit(const Cell& cell, std::size_t begin, std::size_t end, int depthLimit) {
    // A sphere holding the cell's part of the shell, against the members that may cut it.
    const Bound b = bound(cell, m_lowOffset);
    const std::size_t childBegin = m_lists.size();
    for (std::size_t k = begin; k < end; ++k) {
        const int j = m_lists[k];
        const Contact c = contact(m_occluders[static_cast<std::size_t>(j)], b);
        if (c == Contact::kContains) {
            m_lists.resize(childBegin); // inside one member: nothing to remove here
            return;
        }
        if (c == Contact::kTouches) m_lists.push_back(j);
    }
    const std::size_t childEnd = m_lists.size();
    if (childBegin == childEnd) {
        addWholeCell(cell);
    } else if (cell.depth >= depthLimit) {
        // The cell keeps its list (for refine), so it stays on m_lists.
        addSampledCell(cell, childBegin, childEnd);
    } else {
        split(cell, childBegin, childEnd, depthLimit);
    }
}

void ExposedShell::split(const Cell& cell, std::size_t begin, std::size_t end, int depthLimit) {
    const MidAngles mid = midAngles(cell);
    const Real phiMid = 0.5 * (cell.phiBegin + cell.phiEnd);
    for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
            // Quarter (a, b): the polar half towards the pole for a = 0, the azimuthal
            // half from phiBegin for b = 0.
            Cell child = cell;
            (a == 0 ? child.cosLow : child.cosHigh) = mid.cosTheta;
            (a == 0 ? child.sinLow : child.sinHigh) = mid.sinTheta;
            (b == 0 ? child.phiEnd : child.phiBegin) = phiMid;
            (b == 0 ? child.cosEnd : child.cosBegin) = mid.cosPhi;
            (b == 0 ? child.sinEnd : child.sinBegin) = mid.sinPhi;
            child.depth = cell.depth + 1;
            child.id = 4 * cell.id + static_cast<std::uint64_t>(2 * a + b);
            visit(child, begin, end, depthLimit);
        }
    }
}

void ExposedShell::addWholeCell(const Cell& cell) {
    const Real muMid = 0.5 * (cell.cosHigh + cell.cosLow);
    const Real half = 0.5 * (cell.cosHigh - cell.cosLow);
    WholeCell whole{};
    for (int g = 0; g < kGaussPoints; ++g) {
        const Real mu = muMid + kGaussNodes[g] * half;
        whole.mu[g] = mu;
        whole.sinTheta[g] = std::sqrt(1.0 - mu * mu);
        whole.tOld[g] = familyExitDistance(mu, m_family.startOffset, m_family.circleRadius);
        whole.muWeight[g] = kGaussWeights[g] * half;
    }
    // Azimuthal integrals over [a, b]: cos -> sin b - sin a, sin -> cos a - cos b,
    // cos^2 and sin^2 -> (b - a) / 2 +- (sin 2b - sin 2a) / 4, cos sin -> (sin^2 b -
    // sin^2 a) / 2.
    whole.phiSpan = cell.phiEnd - cell.phiBegin;
    whole.cosSum = cell.sinEnd - cell.sinBegin;
    whole.sinSum = cell.cosBegin - cell.cosEnd;
    const Real doubleSin = 0.5 * (cell.sinEnd * cell.cosEnd - cell.sinBegin * cell.cosBegin);
    whole.cos2Sum = 0.5 * whole.phiSpan + doubleSin;
    whole.sin2Sum = 0.5 * whole.phiSpan - doubleSin;
    whole.cosSinSum = 0.5 * (cell.sinEnd * cell.sinEnd - cell.sinBegin * cell.sinBegin);
    m_whole.push_back(whole);
}

void ExposedShell::addSampledCell(const Cell& cell, std::size_t begin, std::size_t end) {
    const SampledCell sampled{cell, static_cast<int>(begin), static_cast<int>(end),
                              static_cast<int>(m_samples.size())};
    drawSamples(sampled);
    m_sampled.push_back(sampled);
}

void ExposedShell::drawSamples(const SampledCell& sampled) {
    // Two rays, one in each azimuthal half, uniform in (mu, phi) there (the solid-angle
    // measure is d mu d phi): a stratified, unbiased estimate of the cell's integral.
    // Their places hash the cell's id.
    const Cell& cell = sampled.cell;
    const Real halfSpan = 0.5 * (cell.phiEnd - cell.phiBegin);
    const Real weight = (cell.cosHigh - cell.cosLow) * halfSpan;
    for (std::uint64_t k = 0; k < 2; ++k) {
        const std::uint64_t hash = mix(2 * cell.id + k);
        const Real mu = cell.cosLow + unitFraction(hash) * (cell.cosHigh - cell.cosLow);
        const Real phi =
            cell.phiBegin + (static_cast<Real>(k) + unitFraction(mix(hash))) * halfSpan;
        addSample(mu, phi, weight, static_cast<std::size_t>(sampled.listBegin),
                  static_cast<std::size_t>(sampled.listEnd));
    }
}

void ExposedShell::addSample(Real mu, Real phi, Real weight, std::size_t begin, std::size_t end) {
    const Real rho = m_family.circleRadius;
    const Real tLow = familyExitDistance(mu, m_lowOffset, rho);
    const Real tOld = familyExitDistance(mu, m_family.startOffset, rho);
    const Real sinTheta = std::sqrt(1.0 - mu * mu);
    const Real cosPhi = std::cos(phi);
    const Real sinPhi = std::sin(phi);
    const Vec3 w(mu, sinTheta * cosPhi, sinTheta * sinPhi);
    // The ray meets member j where t^2 - 2 t (w . c_j) + |c_j|^2 - r_j^2 = 0.
    m_covers.clear();
    for (std::size_t k = begin; k < end; ++k) {
        const Occluder& o = m_occluders[static_cast<std::size_t>(m_lists[k])];
        const Real b = w.dot(o.centre);
        const Real disc = b * b - o.centre.squaredNorm() + o.radius * o.radius;
        if (disc <= 0.0) continue;
        const Real root = std::sqrt(disc);
        const Real lo = std::max(b - root, tLow);
        const Real hi = std::min(b + root, tOld);
        if (lo < hi) m_covers.emplace_back(lo, hi);
    }
    std::sort(m_covers.begin(), m_covers.end());
    Sample sample{mu, cosPhi, sinPhi, weight, static_cast<int>(m_lo.size()), 0};
    // The exposed segments are [tLow, tOld] minus the covers.
    Real cursor = tLow;
    for (const auto& [lo, hi] : m_covers) {
        if (lo > cursor) {
            m_lo.push_back(cursor);
            m_hi.push_back(lo);
        }
        cursor = std::max(cursor, hi);
    }
    if (cursor < tOld) {
        m_lo.push_back(cursor);
        m_hi.push_back(tOld);
    }
    sample.end = static_cast<int>(m_lo.size());
    m_samples.push_back(sample);
}

void ExposedShell::sampleRemoval(const SampledCell& cell, Real offset, Real removed[2],
                                 Real& slope) const {
    const Real rho = m_family.circleRadius;
    for (int k = 0; k < 2; ++k) {
        const Sample& sample = m_samples[static_cast<std::size_t>(cell.sample + k)];
        const Real t = familyExitDistance(sample.mu, offset, rho);
        removed[k] = 0.0;
        int crossing = 0;
        for (int s = sample.begin; s < sample.end; ++s) {
            const Real hi = m_hi[static_cast<std::size_t>(s)];
            if (hi <= t) continue;
            Real lo = m_lo[static_cast<std::size_t>(s)];
            if (lo < t) {
                lo = t;
                ++crossing;
            }
            removed[k] += radial2(lo, hi);
        }
        if (crossing > 0) {
            slope -= sample.weight * crossing * t * t * exitSlope(sample.mu, offset, rho, t);
        }
    }
}

ExposedShell::LayerBound ExposedShell::layerBound(const SampledCell& cell, Real offset) const {
    // Does a member the cell touches cut the layer removed at `offset` over the cell
    // (touch it without holding it)?
    const Bound b = bound(cell.cell, offset);
    bool cut = false;
    for (int j = cell.listBegin; j < cell.listEnd; ++j) {
        const Occluder& o =
            m_occluders[static_cast<std::size_t>(m_lists[static_cast<std::size_t>(j)])];
        const Contact c = contact(o, b);
        if (c == Contact::kContains) return {0.0, 0.0};
        cut = cut || c == Contact::kTouches;
    }
    const Real rho = m_family.circleRadius;
    const auto layer = [&](Real mu) {
        return radial2(familyExitDistance(mu, offset, rho),
                       familyExitDistance(mu, m_family.startOffset, rho));
    };
    const Cell& g = cell.cell;
    const Real area = (g.cosHigh - g.cosLow) * (g.phiEnd - g.phiBegin);
    if (cut) return {area * layer(0.5 * (g.cosHigh + g.cosLow)), 0.0};
    return {0.0, area * std::abs(layer(g.cosHigh) - layer(g.cosLow))};
}

Real ExposedShell::sampleVariance(const SampledCell& cell, Real offset) const {
    Real removed[2];
    Real slope = 0.0;
    sampleRemoval(cell, offset, removed, slope);
    // Both rays carry the same weight w; the spread of their values estimates the variance
    // of the cell's estimate w (x0 + x1): w^2 (var0 + var1) ~ w^2 (x0 - x1)^2.
    const Real spread =
        m_samples[static_cast<std::size_t>(cell.sample)].weight * (removed[0] - removed[1]);
    return spread * spread;
}

Real ExposedShell::variance(Real offset) const {
    Real total = 0.0;
    for (const SampledCell& cell : m_sampled)
        total += sampleVariance(cell, offset);
    return total;
}

int ExposedShell::refine(Real offset, Real targetVariance, int maxDepth) {
    const Real total = variance(offset);
    if (total <= targetVariance || m_sampled.size() >= kMaxSampledCells) return 0;

    // Where to split is chosen from the geometry alone, not from the rays: choosing by the
    // rays would keep the cells whose two rays happen to agree, and the variance estimate
    // of what is kept would be biased low. The weight of a cell is its squared bound.
    std::vector<Real> weight(m_sampled.size(), 0.0);
    Real candidates = 0.0;
    for (std::size_t k = 0; k < m_sampled.size(); ++k) {
        if (m_sampled[k].cell.depth >= maxDepth) continue;
        const LayerBound b = layerBound(m_sampled[k], offset);
        weight[k] = b.cut * b.cut + b.smooth * b.smooth;
        candidates += weight[k];
    }
    if (candidates <= 0.0) return 0;
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < m_sampled.size(); ++k) {
        if (weight[k] > 0.0) order.push_back(k);
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return weight[a] != weight[b] ? weight[a] > weight[b] : a < b;
    });
    // Assuming the variance spread over the candidates like their weights, and a split
    // cell keeping an eighth of its own (four cells, each a quarter of the area and, along
    // a boundary, a 2^-1.5 share of the error), split enough weight to bring the estimate
    // to half of the target.
    const Real needed =
        std::min(1.0, (1.0 - 0.5 * targetVariance / total) / kSplitCut) * candidates;
    std::vector<char> chosen(m_sampled.size(), 0);
    Real cut = 0.0;
    int count = 0;
    for (const std::size_t k : order) {
        if (count > 0 && cut >= needed) break;
        chosen[k] = 1;
        cut += weight[k];
        ++count;
    }

    m_spare.swap(m_sampled);
    m_sampled.clear();
    for (std::size_t k = 0; k < m_spare.size(); ++k) {
        const SampledCell& cell = m_spare[k];
        if (chosen[k]) {
            // Its four quarters, visited with the members that touch it.
            split(cell.cell, static_cast<std::size_t>(cell.listBegin),
                  static_cast<std::size_t>(cell.listEnd), cell.cell.depth + 1);
        } else {
            m_sampled.push_back(cell);
        }
    }
    return count;
}

Vec3 ExposedShell::direction(Real mu, Real cosPhi, Real sinPhi) const {
    const Real sinTheta = std::sqrt(1.0 - mu * mu);
    return mu * m_family.axis + sinTheta * (cosPhi * m_e1 + sinPhi * m_e2);
}

ExposedShell::Estimate ExposedShell::volume(Real offset) const {
    const Real rho = m_family.circleRadius;
    Estimate out{0.0, 0.0};
    for (const WholeCell& whole : m_whole) {
        for (int g = 0; g < kGaussPoints; ++g) {
            const Real weight = whole.muWeight[g] * whole.phiSpan;
            const Real t = familyExitDistance(whole.mu[g], offset, rho);
            out.volume += weight * radial2(t, whole.tOld[g]);
            out.slope -= weight * t * t * exitSlope(whole.mu[g], offset, rho, t);
        }
    }
    for (const SampledCell& cell : m_sampled) {
        Real removed[2];
        sampleRemoval(cell, offset, removed, out.slope);
        out.volume +=
            m_samples[static_cast<std::size_t>(cell.sample)].weight * (removed[0] + removed[1]);
    }
    return out;
}

RemovedRegion ExposedShell::region(Real offset) const {
    const Real rho = m_family.circleRadius;
    const Vec3& u = m_family.axis;
    // Sums relative to P: S0 = integral dV, S1 = integral t omega dV, S2 = integral t^2
    // omega omega^T dV; along a ray dV = t^2 dt d(solid angle).
    Real s0 = 0.0;
    Vec3 s1 = Vec3::Zero();
    Mat3 s2 = Mat3::Zero();
    const Mat3 uu = u * u.transpose();
    for (const WholeCell& whole : m_whole) {
        const Vec3 a = whole.cosSum * m_e1 + whole.sinSum * m_e2;
        const Mat3 ua = u * a.transpose() + a * u.transpose();
        const Mat3 perp = whole.cos2Sum * m_e1 * m_e1.transpose() +
                          whole.cosSinSum * (m_e1 * m_e2.transpose() + m_e2 * m_e1.transpose()) +
                          whole.sin2Sum * m_e2 * m_e2.transpose();
        for (int g = 0; g < kGaussPoints; ++g) {
            const Real t = familyExitDistance(whole.mu[g], offset, rho);
            const Real tOld = whole.tOld[g];
            const Real mu = whole.mu[g];
            const Real sine = whole.sinTheta[g];
            const Real weight = whole.muWeight[g];
            s0 += weight * whole.phiSpan * radial2(t, tOld);
            s1 += weight * radial3(t, tOld) * (mu * whole.phiSpan * u + sine * a);
            s2 += weight * radial4(t, tOld) *
                  (mu * mu * whole.phiSpan * uu + mu * sine * ua + sine * sine * perp);
        }
    }
    for (const SampledCell& cell : m_sampled) {
        for (int k = 0; k < 2; ++k) {
            const Sample& sample = m_samples[static_cast<std::size_t>(cell.sample + k)];
            const Real t = familyExitDistance(sample.mu, offset, rho);
            const Vec3 omega = direction(sample.mu, sample.cosPhi, sample.sinPhi);
            for (int s = sample.begin; s < sample.end; ++s) {
                const Real hi = m_hi[static_cast<std::size_t>(s)];
                if (hi <= t) continue;
                const Real lo = std::max(m_lo[static_cast<std::size_t>(s)], t);
                s0 += sample.weight * radial2(lo, hi);
                s1 += sample.weight * radial3(lo, hi) * omega;
                s2 += sample.weight * radial4(lo, hi) * omega * omega.transpose();
            }
        }
    }
    // x = P + t omega: integral x dV = P S0 + S1, integral x x^T dV = P P^T S0 + P S1^T +
    // S1 P^T + S2.
    const Vec3& p = m_family.circleCentre;
    RemovedRegion out;
    out.volume = s0;
    out.firstMoment = s0 * p + s1;
    out.secondMoment = s0 * p * p.transpose() + p * s1.transpose() + s1 * p.transpose() + s2;
    return out;
}

} // namespace abrade
