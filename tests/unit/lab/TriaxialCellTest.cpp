// The triaxial cell's walls: the enclosed volume by the divergence theorem against the exact
// prism and against an independent line integration of the inside of a deformed membrane;
// the end rings riding with the platens; the walls' work on the particles.

#include "abrade/lab/TriaxialCell.hpp"

#include "abrade/core/SeededRandom.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace abrade {
namespace triaxial_cell_test {

constexpr Real kRadius = 0.15, kHeight = 0.45;

Simulation emptyCell(TriaxialCell& cell, int around, int rows) {
    SimulationSettings settings;
    settings.fixedTimeStep = 1.0; // no particles: one step moves the walls by v · 1 s
    Simulation sim(settings);
    const MaterialId m = sim.addMaterial(Material{"ballast", 28e9, 0.25, 0.5, 2650, false});
    cell = addTriaxialCell(sim, kRadius, kHeight, around, rows, m, m);
    return sim;
}

// Volume inside the closed surface (membrane between the platens z = 0 and z = top) by
// integrating, over a grid of lines parallel to x, the length of each line inside the
// membrane: crossings of the line with the membrane triangles, sorted, paired.
Real lineIntegratedVolume(const Simulation& sim, const TriaxialCell& cell, Real top, int lines) {
    const auto x = sim.meshVertices(cell.membrane);
    const auto& triangles = sim.meshes()[cell.membrane].mesh.triangles;
    Real extent = 0;
    for (const Vec3& v : x)
        extent = std::max(extent, v.head<2>().norm());
    const Real dy = 2 * extent / lines, dz = top / lines;
    Real volume = 0;
    std::vector<Real> crossings;
    for (int j = 0; j < lines; ++j) {
        const Real y = -extent + (j + 0.5) * dy;
        for (int k = 0; k < lines; ++k) {
            const Real z = (k + 0.5) * dz;
            crossings.clear();
            for (const auto& t : triangles) {
                const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
                // Barycentric coordinates of (y, z) in the triangle projected on the y-z plane.
                const Real det =
                    (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
                if (det == 0) continue;
                const Real u =
                    ((y - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (z - a.z())) / det;
                const Real v =
                    ((b.y() - a.y()) * (z - a.z()) - (y - a.y()) * (b.z() - a.z())) / det;
                if (u < 0 || v < 0 || u + v > 1) continue;
                crossings.push_back(a.x() + u * (b.x() - a.x()) + v * (c.x() - a.x()));
            }
            std::sort(crossings.begin(), crossings.end());
            for (std::size_t i = 0; i + 1 < crossings.size(); i += 2)
                volume += (crossings[i + 1] - crossings[i]) * dy * dz;
        }
    }
    return volume;
}

TEST(TriaxialCell, EnclosedVolumeOfTheUndeformedCellIsThePrism) {
    TriaxialCell cell;
    const Simulation sim = emptyCell(cell, 48, 45);
    // Vertices at R / cos(π/n), so facet mid-lines at R: area (n/2) R_v² sin(2π/n).
    const int n = 48;
    const Real rv = kRadius / std::cos(std::numbers::pi / n);
    const Real prism = 0.5 * n * rv * rv * std::sin(2 * std::numbers::pi / n) * kHeight;
    EXPECT_NEAR(enclosedVolume(sim, cell), prism, 1e-12 * prism);
    EXPECT_EQ(sim.meshes()[cell.membrane].mesh.triangles.size(), 4320u);
}

TEST(TriaxialCell, EnclosedVolumeOfADeformedMembraneMatchesALineIntegration) {
    TriaxialCell cell;
    const int around = 24, rows = 10;
    Simulation sim = emptyCell(cell, around, rows);
    // Bulge the membrane (more at mid-height) with random vertex noise, and lower the top
    // platen by 2 cm; one step of 1 s applies these velocities as displacements.
    SeededRandom random(5);
    std::vector<Vec3> servo(std::size_t(around * (rows + 1)));
    for (std::size_t v = 0; v < servo.size(); ++v) {
        const int ring = int(v) / around;
        const Real angle = 2 * std::numbers::pi * (int(v) % around) / around;
        const Real bulge =
            0.02 * std::sin(std::numbers::pi * ring / rows) + random.uniform(-4e-3, 4e-3);
        servo[v] = bulge * Vec3(std::cos(angle), std::sin(angle), 0);
    }
    setCellMotion(sim, cell, -0.02, servo);
    sim.step();
    const Real top = kHeight - 0.02;
    EXPECT_NEAR(cellHeight(sim, cell), top, 1e-15);
    const Real reference = lineIntegratedVolume(sim, cell, top, 300);
    const Real volume = enclosedVolume(sim, cell);
    EXPECT_NEAR(volume / reference, 1.0, 5e-3);
    // Much larger than the prism of the undeformed cell: the test sees the bulge.
    EXPECT_GT(volume, 1.1 * std::numbers::pi * kRadius * kRadius * top);
}

TEST(TriaxialCell, EndRingsRideWithThePlatens) {
    TriaxialCell cell;
    const int around = 16, rows = 8;
    Simulation sim = emptyCell(cell, around, rows);
    setCellMotion(sim, cell, -0.01, {});
    sim.step();
    const auto x = sim.meshVertices(cell.membrane);
    for (int ring = 0; ring <= rows; ++ring)
        for (int k = 0; k < around; ++k)
            EXPECT_NEAR(x[std::size_t(ring * around + k)].z(), (kHeight - 0.01) * ring / rows,
                        1e-15);
    EXPECT_NEAR(sim.planes()[cell.top].point.z(), kHeight - 0.01, 1e-15);
    EXPECT_EQ(sim.planes()[cell.bottom].point.z(), 0.0);
}

// The work the walls do, summed over the steps from boundaryPower, is the elastic energy
// they leave in their contacts: two fixed stones, one under the descending top platen and
// one outside a facet of the membrane moving in. A Hertz contact stores U = ∫F dδ = (2/5) F δ.
// Frictionless: the facet also moves down with its rings, and a tangential spring would
// store (and sliding dissipate) work of its own (with friction 0.5: 7.7% more work).
// Measured 1.3e-3 high: the sum takes each step's force over the step's travel, and over the
// 1000 steps of loading that is ~1.25/1000 ahead of ∫F dδ.
TEST(TriaxialCell, TheWallsWorkIsTheEnergyOfTheirContacts) {
    SimulationSettings settings;
    settings.fixedTimeStep = 1e-7;
    Simulation sim(settings);
    const MaterialId m = sim.addMaterial(Material{"smooth ballast", 28e9, 0.25, 0, 2650, false});
    const int around = 24, rows = 10;
    const TriaxialCell cell = addTriaxialCell(sim, 0.05, 0.1, around, rows, m, m);
    const Real r = 0.01, gap = 1e-7;
    const BodyId underPlaten = sim.addSphere(Vec3(0, 0, 0.1 - r - gap), r, m);
    // Facing the middle of the lower triangle of a quad of ring 4, whose facet lies at the
    // cell's radius.
    const Real azimuth = 2 * std::numbers::pi * 3.5 / around, height = 0.1 * 4.2 / rows;
    const Real centre = 0.05 - r - gap;
    const BodyId byMembrane =
        sim.addSphere(Vec3(centre * std::cos(azimuth), centre * std::sin(azimuth), height), r, m);
    for (const BodyId b : {underPlaten, byMembrane})
        sim.setMotion(b, Motion::Fixed);
    const Real speed = 0.01; // m/s: 1e-9 m a step
    std::vector<Vec3> inward;
    for (const Vec3& x : sim.meshVertices(cell.membrane))
        inward.push_back(-speed * Vec3(x.x(), x.y(), 0).normalized());
    setCellMotion(sim, cell, -speed, inward);

    Real work = 0;
    for (int step = 0; step < 1100; ++step) {
        sim.step();
        work += boundaryPower(sim, cell) * sim.currentTimeStep();
    }
    ASSERT_EQ(sim.wallContacts().size(), 1u);
    const ContactOutput platen = sim.wallContacts().output[0];
    ASSERT_EQ(sim.meshContacts().groupCount(), 1);
    ASSERT_EQ(sim.meshContacts().contacts(0).size(), 1u);
    const ContactOutput membrane = sim.meshContacts().contacts(0)[0].output;
    // About a micrometre each (1000 steps of 1 nm, the membrane's facet moving in at the
    // speed times cos(π/24)).
    EXPECT_GT(platen.overlap, 0.9e-6);
    EXPECT_GT(membrane.overlap, 0.9e-6);
    const Real stored =
        0.4 * (platen.normalForce * platen.overlap + membrane.normalForce * membrane.overlap);
    std::printf("walls' work %.6g J, contacts' energy %.6g J (%.2g)\n", work, stored,
                work / stored - 1);
    EXPECT_NEAR(work / stored, 1.0, 2e-3);
}

} // namespace triaxial_cell_test
} // namespace abrade
