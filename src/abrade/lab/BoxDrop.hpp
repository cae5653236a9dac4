#pragma once
/// The demo experiment: clumps of one template dropped into an open box of planes.

#include "abrade/config/Experiment.hpp"
#include "abrade/sim/Simulation.hpp"

#include <memory>

namespace abrade {

/// Builds the simulation of a box-drop experiment: its materials, the floor and four side
/// walls of [0, Lx] × [0, Ly], and `particles.count` clumps of the template at random
/// orientations and scales on a lattice filling the box from the floor up (no overlaps).
/// Throws InputError naming `box.size` if the box cannot hold that many clumps.
std::unique_ptr<Simulation> buildBoxDrop(const ExperimentConfig& config,
                                         const std::string& sourceName);

} // namespace abrade
