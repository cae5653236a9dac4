#pragma once
/// Test scenes shared by the determinism and checkpoint tests.

#include "abrade/sim/Simulation.hpp"

#include <cstdint>

namespace abrade::test {

/// A clump of four spheres of 3.5 mm (centres ±2.5 mm on x, ±1.5 mm on y) of density 2650,
/// at rest at the origin: the caller sets its pose and velocities.
BodyDescription fourSphereClump(MaterialId material);

/// Lone spheres and clumps thrown onto a bumpy triangulated floor whose vertices each move
/// with their own velocity, inside a triangulated side wall and four planes: its size and
/// extras.
struct FloorScene {
    int cellsPerSide = 9;   ///< lattice of 12 mm cells; the floor has twice as many per side
    int layers = 3;         ///< lattice layers
    int loneSpheres = 200;  ///< radii 5.65–5.95 mm
    int clumps = 30;        ///< of four spheres of 3.5 mm
    Real pushVelocity = 0;  ///< m/s: the plane x = 0 moves at this speed along +x
    bool idleClump = false; ///< one more clump far above the others, with no candidate contact
};

/// Gravity, local damping 0.7 and an automatic time step, on `threads` threads.
SimulationSettings floorSceneSettings(int threads);

/// Adds the scene to `sim` (an empty simulation): always the same for the same `scene`.
void addFloorScene(Simulation& sim, const FloorScene& scene);

} // namespace abrade::test
