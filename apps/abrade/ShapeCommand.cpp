/// `abrade shape --seed N [--out stone.stl] [--particles N --grading-csv FILE]`: generates a
/// synthetic ballast stone (docs/ballast-shape.md), prints its shape measures at unit scale
/// (W = 1) and, when asked, writes it as binary STL and draws the EN 13450 31.5/50 grading
/// for copies of it.

#include "Commands.hpp"

#include "abrade/io/StlWriter.hpp"
#include "abrade/lab/Grading.hpp"
#include "abrade/shape/BallastShapeGenerator.hpp"
#include "abrade/shape/ParticleShape.hpp"

#include <fmt/core.h>

#include <memory>
#include <string>

namespace abrade::app {

namespace {

struct ShapeOptions {
    BallastShapeParams stone;
    std::string stlPath;
    std::size_t particles = 0;
    std::string gradingCsvPath;
};

void printGrading(const ShapeOptions& o, const ShapeMeasures& m) {
    const GradingTable table = en13450Ballast31_5to50A();
    const std::vector<Real> scales =
        drawGradingScales(table, m.sieveSize, o.particles, o.stone.seed);
    const GradingCheck check = checkGrading(table, m.sieveSize, scales);
    fmt::print("grading {}, {} particles (seed {}):\n", table.name, o.particles, o.stone.seed);
    for (const SieveCheck& s : check.sieves)
        fmt::print("  {:>5g} mm  {:6.2f}% passing  (limits {:g}–{:g}%)  {}\n", 1e3 * s.aperture,
                   s.passing, s.minPassing, s.maxPassing, s.ok ? "ok" : "FAIL");
    for (const BandCheck& b : check.bands)
        fmt::print("  {:g}–{:g} mm  {:6.2f}%  (at least {:g}%)  {}\n", 1e3 * b.band.lowerAperture,
                   1e3 * b.band.upperAperture, b.percent, b.band.minPercent, b.ok ? "ok" : "FAIL");
    fmt::print("  flakiness index FI = {:.1f}%, shape index SI = {:.1f}% (EN 13450: ≤ 35%)\n",
               flakinessIndex(m, scales), shapeIndex(m, scales));
    if (!o.gradingCsvPath.empty()) {
        writeGradingCsv(o.gradingCsvPath, check);
        fmt::print("wrote {}\n", o.gradingCsvPath);
    }
}

void runShape(const ShapeOptions& o) {
    const TriangleMesh mesh = generateBallastShape(o.stone);
    const ShapeMeasures m = measureShape(mesh);
    fmt::print("ballast stone, seed {}: {} vertices, {} triangles\n", o.stone.seed,
               mesh.vertices.size(), mesh.triangles.size());
    fmt::print("principal extents L W T   {:.6f} {:.6f} {:.6f}  (L/W {:.3f}, W/T {:.3f})\n",
               m.length, m.width, m.thickness, m.length / m.width, m.width / m.thickness);
    fmt::print("EN 933-4 length L         {:.6f}\n", m.feretLength);
    fmt::print("EN 933-4 thickness E      {:.6f}  (L/E {:.3f}: {})\n", m.feretThickness,
               shapeRatio(m), isNonCubical(m) ? "non-cubical" : "cubical");
    fmt::print("sieve size a              {:.6f}  (E/a {:.3f}: {})\n", m.sieveSize,
               m.feretThickness / m.sieveSize,
               m.feretThickness / m.sieveSize >= kNeverFlakyThicknessRatio
                   ? "not flaky at any scale"
                   : "flaky at some scales");
    fmt::print("volume                    {:.6f}\n", m.volume);
    if (!o.stlPath.empty()) {
        writeBinaryStl(o.stlPath, mesh, fmt::format("abrade ballast stone, seed {}", o.stone.seed));
        fmt::print("wrote {}\n", o.stlPath);
    }
    if (o.particles > 0) printGrading(o, m);
}

} // namespace

void registerShapeCommand(CLI::App& app) {
    auto o = std::make_shared<ShapeOptions>();
    CLI::App* cmd = app.add_subcommand("shape", "Generate a synthetic ballast stone");
    cmd->add_option("--seed", o->stone.seed, "random seed of the stone")->required();
    cmd->add_option("--out", o->stlPath, "write the stone as binary STL");
    cmd->add_option("--cuts", o->stone.cutPlanes, "number of fracture planes")
        ->capture_default_str();
    cmd->add_option("--length-ratio", o->stone.lengthRatio, "L/T of the principal extents")
        ->capture_default_str();
    cmd->add_option("--width-ratio", o->stone.widthRatio, "W/T of the principal extents")
        ->capture_default_str();
    cmd->add_option("--irregularity", o->stone.irregularity, "chips and waviness, 0 to 1")
        ->capture_default_str();
    cmd->add_option("--vertices", o->stone.vertexCount, "vertices of the mesh")
        ->capture_default_str();
    cmd->add_option("--particles", o->particles,
                    "draw the EN 13450 31.5/50 A grading for this many copies");
    cmd->add_option("--grading-csv", o->gradingCsvPath,
                    "write the achieved grading curve (needs --particles)")
        ->needs(cmd->get_option("--particles"));
    cmd->callback([o] { runShape(*o); });
}

} // namespace abrade::app
