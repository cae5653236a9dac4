#pragma once
/// The validated contents of an experiment file, in SI units. Produced only by
/// loadExperiment() / parseExperiment() (ExperimentLoader.hpp); every other module reads these
/// plain structs and never sees a string key or a TOML node. The file format and the choices
/// behind its defaults are described in docs/experiment-file.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace abrade {

/// [simulation]: duration, time step, global loads and run settings.
struct SimulationConfig {
    /// Simulated time to run (s), > 0.
    Real duration = 0;
    /// A fixed time step (s), > 0 and at most the Rayleigh step of the smallest particle
    /// sphere (checked by the loader). std::nullopt: the run chooses the step itself from the
    /// contact state (physics.md §4), scaled by safetyFactor.
    std::optional<Real> fixedTimeStep;
    /// Fraction of the critical step used with an automatic step, in (0, 1]. 0 when
    /// fixedTimeStep is set (the file may not give a safety factor that would be ignored).
    Real safetyFactor = 0;
    /// Gravitational acceleration (m/s^2), world frame.
    Vec3 gravity = Vec3::Zero();
    /// Local damping coefficient alpha (physics.md §2), in [0, 1).
    Real damping = 0;
    /// Worker threads, >= 1. std::nullopt: use all cores (the run asks OpenMP).
    std::optional<int> threads;
    /// Verlet skin (m), > 0. When the file omits it the loader sets it to 0.1 x the smallest
    /// particle sphere radius (smallestSphereRadius()).
    Real skin = 0;
    /// Seed of the random number generator (placement, scales, orientations).
    std::uint64_t seed = 1;
};

/// Elastic and inertial properties of a deformable material (Hertz–Mindlin, physics.md §1).
struct ElasticProperties {
    /// Shear modulus G (Pa), > 0.
    Real shearModulus = 0;
    /// Poisson ratio nu, in (-1, 0.5).
    Real poissonRatio = 0;
    /// Solid density (kg/m^3), > 0.
    Real density = 0;
};

/// One [[material]] entry. Other sections refer to it by its MaterialId, the index of the
/// entry in ExperimentConfig::materials (file order).
struct MaterialConfig {
    /// The name as written in the file, unique; kept for reports and output only.
    std::string name;
    /// Coulomb friction coefficient mu, >= 0.
    Real friction = 0;
    /// Elastic properties; std::nullopt for a rigid material (rigid = true), which only walls
    /// may use: a sphere-wall contact takes its stiffness from the sphere (physics.md §1).
    std::optional<ElasticProperties> elastic;
};

/// [box]: an open-top box of planes, floor z = 0 and walls x = 0, x = Lx, y = 0, y = Ly.
struct BoxConfig {
    /// Lx, Ly, Lz (m), each > 0. Lz is the height of the walls.
    Vec3 size = Vec3::Zero();
    /// Material of the floor and the walls.
    MaterialId material = 0;
};

/// [particles]: how many clumps of which shape and material to drop.
struct ParticlesConfig {
    /// Number of clumps, >= 1.
    std::int32_t count = 0;
    /// Material of every clump; never a rigid one.
    MaterialId material = 0;
    /// Each clump is the template scaled by a factor drawn uniformly from
    /// [scaleMin, scaleMax], 0 < scaleMin <= scaleMax.
    Real scaleMin = 1;
    /// Upper end of the scale range (see scaleMin).
    Real scaleMax = 1;
    /// The clump template at scale 1, at least one sphere. A lone sphere
    /// (shape = { radius = r }) is one member at the origin.
    std::vector<Sphere> spheres; ///< in the frame the file gives them (about any origin)
};

/// [output]: where and how often to write.
struct OutputConfig {
    /// Output directory as written in the file (relative paths are relative to the working
    /// directory of the run). The run creates it; the loader does not touch the disk.
    std::filesystem::path directory;
    /// Interval between CSV rows (s of simulated time), > 0.
    Real csvInterval = 0;
    /// Interval between VTK snapshots (s of simulated time), > 0; std::nullopt: no VTK
    /// (vtk_interval = 0 in the file).
    std::optional<Real> vtkInterval;
};

/// A whole experiment file.
struct ExperimentConfig {
    /// [simulation].
    SimulationConfig simulation;
    /// [[material]] entries in file order; MaterialId indexes this vector.
    std::vector<MaterialConfig> materials;
    /// [box].
    BoxConfig box;
    /// [particles].
    ParticlesConfig particles;
    /// [output].
    OutputConfig output;
};

/// Radius (m) of the smallest sphere any clump can have: the smallest member radius times the
/// smallest scale. It sets the default skin and bounds the critical time step.
inline Real smallestSphereRadius(const ParticlesConfig& particles) {
    Real smallest = particles.spheres.empty() ? Real(0) : particles.spheres.front().radius;
    for (const Sphere& sphere : particles.spheres) {
        smallest = std::min(smallest, sphere.radius);
    }
    return smallest * particles.scaleMin;
}

} // namespace abrade
