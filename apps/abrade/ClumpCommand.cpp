/// `abrade clump MESH.stl [--spheres N] [--out TEMPLATE.txt]`: reads a surface scan, checks
/// that it bounds a solid, fits a clump of spheres (docs/clump-generation.md), prints the
/// report and saves the template (docs/clump-template-format.md). Without --out the template
/// goes next to the mesh as MESH.clump.txt.

#include "Commands.hpp"
#include "OptionChecks.hpp"

#include "abrade/io/ClumpTemplateFile.hpp"
#include "abrade/io/StlReader.hpp"
#include "abrade/shape/ClumpFitter.hpp"
#include "abrade/shape/MeshSolid.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

namespace abrade::app {

namespace {

struct ClumpOptions {
    std::string mesh;
    std::string out;
    int spheres = ClumpFitOptions{}.targetSpheres;
};

std::string angleText(Real radians) {
    return std::isnan(radians) ? std::string("undefined (equal moments)")
                               : fmt::format("{:.3f} deg", radians * 180 / std::numbers::pi);
}

void runClump(const ClumpOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    const ClosedSolid solid = checkClosedSolid(readStl(o.mesh), o.mesh);
    for (const std::string& note : solid.notes)
        fmt::print("[clump] {}: {}\n", o.mesh, note);
    ClumpFitOptions options;
    options.targetSpheres = o.spheres;
    const ClumpFit fit = fitClump(solid.mesh, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const std::string out =
        o.out.empty() ? std::filesystem::path(o.mesh).replace_extension(".clump.txt").string()
                      : o.out;
    saveClumpTemplate(out, fit.clump.shape);

    const ClumpFitReport& r = fit.report;
    fmt::print("[clump] {}: {} triangles, {} vertices ({} after refinement)\n", o.mesh,
               solid.mesh.triangles.size(), solid.mesh.vertices.size(), r.vertexCount);
    fmt::print("spheres                {}\n", r.sphereCount);
    fmt::print("particle size d        {:.6g} m (diameter of the sphere of equal volume)\n",
               r.particleSize);
    fmt::print("volume mesh / clump    {:.6g} / {:.6g} m^3 (ratio {:.4f})\n", r.meshVolume,
               r.clumpVolume, r.volumeRatio);
    fmt::print("volume match           ratio {:.4f} before, radius offset {:.4f} d\n",
               r.unmatchedVolumeRatio, r.radiusOffset);
    fmt::print("surface distance       mean {:.4f} d, largest {:.4f} d\n", r.meanSurfaceDistance,
               r.maxSurfaceDistance);
    fmt::print("centroid offset        {:.4f} d\n", r.centroidOffset);
    const Vec3& mm = r.meshPrincipalMoments;
    const Vec3& cm = r.clumpPrincipalMoments;
    fmt::print("moments / density      mesh {:.5g} {:.5g} {:.5g} m^5\n", mm[0], mm[1], mm[2]);
    fmt::print("                       clump {:.5g} {:.5g} {:.5g} m^5\n", cm[0], cm[1], cm[2]);
    for (int i = 0; i < 3; ++i)
        fmt::print("axis {} angle           {}\n", i + 1, angleText(r.axisAngles[i]));
    fmt::print("template               {} ({:.2f} s)\n", out, seconds);
}

} // namespace

void registerClumpCommand(CLI::App& app) {
    auto options = std::make_shared<ClumpOptions>();
    CLI::App* cmd = app.add_subcommand("clump", "Fit a clump of spheres to a closed STL mesh");
    cmd->add_option("mesh", options->mesh, "closed surface mesh (ASCII or binary STL, m)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--spheres", options->spheres, "largest number of spheres")->check(kPositive);
    cmd->add_option("--out", options->out, "template file to write (default MESH.clump.txt)");
    cmd->callback([options] { runClump(*options); });
}

} // namespace abrade::app
