#include "abrade/shape/ParticleShape.hpp"

#include "abrade/core/Error.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace abrade {

namespace {

// EN 933-3:2012 Table 1 test sieves, m: fraction i is [kFlakinessSieves[i], [i + 1]).
constexpr std::array<Real, 15> kFlakinessSieves = {4e-3,    5e-3,  6.3e-3, 8e-3,  10e-3,
                                                   12.5e-3, 16e-3, 20e-3,  25e-3, 31.5e-3,
                                                   40e-3,   50e-3, 63e-3,  80e-3, 100e-3};

// Principal axes and the extents along them, sorted L ≥ W ≥ T; `extent(axis)` is the width
// of the solid along a unit axis.
template <class Extent>
void principalDimensions(const Mat3& secondMoment, const Extent& extent, ShapeMeasures& m) {
    const Eigen::SelfAdjointEigenSolver<Mat3> solver(secondMoment);
    std::array<std::pair<Real, int>, 3> byExtent;
    for (int k = 0; k < 3; ++k)
        byExtent[static_cast<std::size_t>(k)] = {extent(Vec3(solver.eigenvectors().col(k))), k};
    std::sort(byExtent.begin(), byExtent.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    m.length = byExtent[0].first;
    m.width = byExtent[1].first;
    m.thickness = byExtent[2].first;
    m.principalAxes.col(0) = solver.eigenvectors().col(byExtent[0].second);
    m.principalAxes.col(1) = solver.eigenvectors().col(byExtent[1].second);
    // The thickness axis up to sign; taking L × W makes the frame right-handed.
    m.principalAxes.col(2) = m.principalAxes.col(0).cross(m.principalAxes.col(1));
}

// The principal axes start the local searches as well as the grid: a stone passes a sieve
// nearly along its length axis and is thinnest nearly along its thickness axis.
void measureWidths(const SupportSet& set, const OrientationSearchOptions& search,
                   ShapeMeasures& m) {
    const std::array<Vec3, 3> hints = {m.principalAxes.col(0), m.principalAxes.col(1),
                                       m.principalAxes.col(2)};
    m.feretLength = greatestWidth(set).width;
    const DirectionalWidth thinnest = leastWidth(set, search, hints);
    m.feretThickness = thinnest.width;
    m.thicknessDirection = thinnest.direction;
    m.passage = smallestSquareAperture(set, search, hints);
    m.sieveSize = m.passage.side;
}

// Mass-weighted share (%) of the particles that `tested` admits (by sieve size, m) for
// which `counts` holds.
template <class Tested, class Predicate>
Real massPercent(const ShapeMeasures& unit, std::span<const Real> scales, const char* what,
                 const char* range, const Tested& tested, const Predicate& counts) {
    Real testedMass = 0, flagged = 0;
    for (const Real s : scales) {
        if (!tested(s * unit.sieveSize)) continue;
        const Real mass = s * s * s;
        testedMass += mass;
        if (counts(s)) flagged += mass;
    }
    if (!(testedMass > 0)) {
        throw InputError(fmt::format("{}: none of the {} particles has a sieve size within {}; "
                                     "expected at least one to test",
                                     what, scales.size(), range));
    }
    return 100.0 * flagged / testedMass;
}

} // namespace

SolidProperties solidProperties(const TriangleMesh& mesh) {
    // A reference point near the solid keeps the tetrahedra small and the sums accurate.
    Vec3 ref = Vec3::Zero();
    for (const Vec3& v : mesh.vertices)
        ref += v;
    if (!mesh.vertices.empty()) ref /= static_cast<Real>(mesh.vertices.size());

    // Tetrahedron (0, a, b, c) with D = a·(b × c): volume D/6, first moment D/24 (a + b + c),
    // second moment D/120 (aaᵀ + bbᵀ + ccᵀ + ssᵀ) with s = a + b + c (Tonon 2004, J. Math.
    // Stat. 1:8-11, for a tetrahedron with one vertex at the origin).
    Real sixVolume = 0;
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
    for (const auto& t : mesh.triangles) {
        const Vec3 a = mesh.vertices[static_cast<std::size_t>(t[0])] - ref;
        const Vec3 b = mesh.vertices[static_cast<std::size_t>(t[1])] - ref;
        const Vec3 c = mesh.vertices[static_cast<std::size_t>(t[2])] - ref;
        const Real d = a.dot(b.cross(c));
        const Vec3 s = a + b + c;
        sixVolume += d;
        first += d * s;
        second +=
            d * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
    SolidProperties p;
    p.volume = sixVolume / 6.0;
    const Vec3 offset = first / (4.0 * sixVolume);
    p.centroid = ref + offset;
    p.secondMoment = second / 120.0 - p.volume * offset * offset.transpose();
    return p;
}

ShapeMeasures measureShape(const TriangleMesh& mesh, const OrientationSearchOptions& search) {
    const SupportSet set = supportOf(mesh);
    const SolidProperties solid = solidProperties(mesh);
    if (!(solid.volume > 0)) {
        throw InputError(fmt::format("shape measures: the triangle mesh ({} triangles) encloses "
                                     "a volume of {} m³; expected a closed, outward-oriented "
                                     "surface with positive volume",
                                     mesh.triangles.size(), solid.volume));
    }
    ShapeMeasures m;
    m.volume = solid.volume;
    m.centroid = solid.centroid;
    principalDimensions(
        solid.secondMoment, [&](const Vec3& u) { return widthAlong(set, u); }, m);
    measureWidths(set, search, m);
    return m;
}

ShapeMeasures measureShape(std::span<const Sphere> spheres, const OrientationSearchOptions& search,
                           const VoxelOptions& voxels) {
    const SupportSet set = supportOf(spheres);
    const MassProperties mass = unionMassProperties(spheres, 1.0, voxels);
    ShapeMeasures m;
    m.volume = mass.volume;
    m.centroid = mass.centroid;
    // The inertia tensor and the second moment share their eigenvectors.
    const Mat3 secondMoment = mass.inertia.trace() / 2.0 * Mat3::Identity() - mass.inertia;
    principalDimensions(
        secondMoment, [&](const Vec3& u) { return widthAlong(set, u); }, m);
    measureWidths(set, search, m);
    return m;
}

std::optional<SizeFraction> flakinessFraction(Real sieveSize) {
    for (std::size_t i = 0; i + 1 < kFlakinessSieves.size(); ++i) {
        if (sieveSize >= kFlakinessSieves[i] && sieveSize < kFlakinessSieves[i + 1])
            return SizeFraction{kFlakinessSieves[i], kFlakinessSieves[i + 1]};
    }
    return std::nullopt;
}

bool isFlaky(const ShapeMeasures& unit, Real scale) {
    const std::optional<SizeFraction> fraction = flakinessFraction(scale * unit.sieveSize);
    if (!fraction) {
        throw InputError(fmt::format("flakiness: a particle of sieve size {:.4g} mm is outside "
                                     "the 4–100 mm range of EN 933-3",
                                     1e3 * scale * unit.sieveSize));
    }
    return scale * unit.feretThickness < fraction->slotWidth();
}

Real flakinessIndex(const ShapeMeasures& unit, std::span<const Real> scales) {
    return massPercent(
        unit, scales, "flakiness index", "4–100 mm",
        [](Real a) { return flakinessFraction(a).has_value(); },
        [&](Real s) { return isFlaky(unit, s); });
}

Real shapeIndex(const ShapeMeasures& unit, std::span<const Real> scales) {
    const bool nonCubical = isNonCubical(unit);
    // EN 933-4:2008 applies to fractions d/D with d ≥ 4 mm and D ≤ 63 mm.
    return massPercent(
        unit, scales, "shape index", "4–63 mm", [](Real a) { return a >= 4e-3 && a <= 63e-3; },
        [&](Real) { return nonCubical; });
}

} // namespace abrade
