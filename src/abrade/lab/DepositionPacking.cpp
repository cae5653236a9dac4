#include "abrade/lab/DepositionPacking.hpp"

#include "abrade/core/Error.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace abrade {

namespace {

/// A square grid over the cylinder's cross-section holding, per cell, the highest point any
/// placed sphere reaches over that cell (−∞ where nothing stands yet: the floor is separate).
class HeightMap {
public:
    HeightMap(Real radius, Real cell)
        : m_radius(radius), m_cell(cell), m_n(int(std::ceil(2 * radius / cell)) + 1),
          m_height(std::size_t(m_n) * std::size_t(m_n), -std::numeric_limits<Real>::infinity()) {}

    /// The lowest z of the centre of a sphere (centre xy, radius r) that clears every cell it
    /// covers: over a cell the sphere's underside is lowest at the cell point nearest its axis.
    Real restingCentre(const Vec3& centre, Real r) const {
        Real z = -std::numeric_limits<Real>::infinity();
        forCells(centre, r, [&](std::size_t index, Real nearest2) {
            z = std::max(z, m_height[index] + std::sqrt(r * r - nearest2));
        });
        return z;
    }

    /// Raises the cells under the sphere to the highest point of the sphere over each.
    void add(const Vec3& centre, Real r) {
        forCells(centre, r, [&](std::size_t index, Real nearest2) {
            m_height[index] = std::max(m_height[index], centre.z() + std::sqrt(r * r - nearest2));
        });
    }

private:
    // Calls f(cell index, squared distance from the axis to the nearest point of the cell) for
    // every cell the disc of radius r about centre.xy touches.
    template <class F> void forCells(const Vec3& centre, Real r, F&& f) const {
        const int i0 = std::max(0, int(std::floor((centre.x() - r + m_radius) / m_cell)));
        const int i1 = std::min(m_n - 1, int(std::floor((centre.x() + r + m_radius) / m_cell)));
        const int j0 = std::max(0, int(std::floor((centre.y() - r + m_radius) / m_cell)));
        const int j1 = std::min(m_n - 1, int(std::floor((centre.y() + r + m_radius) / m_cell)));
        for (int i = i0; i <= i1; ++i) {
            const Real x0 = i * m_cell - m_radius;
            const Real dx = std::max({x0 - centre.x(), Real(0), centre.x() - (x0 + m_cell)});
            for (int j = j0; j <= j1; ++j) {
                const Real y0 = j * m_cell - m_radius;
                const Real dy = std::max({y0 - centre.y(), Real(0), centre.y() - (y0 + m_cell)});
                const Real nearest2 = dx * dx + dy * dy;
                if (nearest2 < r * r)
                    f(std::size_t(i) * std::size_t(m_n) + std::size_t(j), nearest2);
            }
        }
    }

    Real m_radius, m_cell;
    int m_n;
    std::vector<Real> m_height;
};

} // namespace

std::vector<ClumpPose> depositInCylinder(std::span<const ClumpTemplate> shapes, Real radius,
                                         SeededRandom& random, const DepositionOptions& options) {
    Real smallest = std::numeric_limits<Real>::infinity();
    for (const ClumpTemplate& shape : shapes)
        smallest = std::min(smallest, shape.minRadius);
    HeightMap map(radius, options.cellFraction * smallest);
    const Real gap = options.clearance;

    std::vector<ClumpPose> poses;
    poses.reserve(shapes.size());
    std::vector<Vec3> offsets;
    for (std::size_t c = 0; c < shapes.size(); ++c) {
        const ClumpTemplate& shape = shapes[c];
        ClumpPose best{Vec3::Zero(), Quat::Identity()};
        Real bestZ = std::numeric_limits<Real>::infinity();
        for (int trial = 0; trial < options.trials; ++trial) {
            const Quat q = random.rotation();
            offsets.resize(shape.spheres.size());
            Real reach = 0; // largest horizontal distance of the clump from its centroid
            for (std::size_t s = 0; s < shape.spheres.size(); ++s) {
                offsets[s] = q * shape.spheres[s].centre;
                reach = std::max(reach, offsets[s].head<2>().norm() + shape.spheres[s].radius);
            }
            const Real room = radius - gap - reach;
            if (room < 0)
                throw InputError(fmt::format("sample.diameter: expected a cylinder wider than "
                                             "every particle, found a clump {:.4g} m across in "
                                             "a cylinder of diameter {:.4g} m",
                                             2 * reach, 2 * radius));
            // Uniform over the disc of the centroids that keep the clump inside.
            const Real rho = room * std::sqrt(random.uniform());
            const Real phi = 2 * std::numbers::pi * random.uniform();
            const Vec3 axis(rho * std::cos(phi), rho * std::sin(phi), 0);
            Real z = -std::numeric_limits<Real>::infinity();
            for (std::size_t s = 0; s < offsets.size(); ++s) {
                const Real r = shape.spheres[s].radius;
                const Vec3 centre = axis + offsets[s];
                z = std::max({z, r + gap - offsets[s].z(),
                              map.restingCentre(centre, r + gap) - offsets[s].z()});
            }
            if (z < bestZ) {
                bestZ = z;
                best = ClumpPose{axis + Vec3(0, 0, z), q};
            }
        }
        for (const Sphere& member : shape.spheres)
            map.add(best.position + best.orientation * member.centre, member.radius);
        poses.push_back(best);
    }
    return poses;
}

} // namespace abrade
