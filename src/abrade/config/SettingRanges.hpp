#pragma once
/// Admissible ranges of the run settings every kind of experiment file shares. Internal to
/// config/.

#include "abrade/config/TomlReader.hpp"

namespace abrade {

/// Local damping coefficients, [0, 1): alpha = 1 would cancel all unbalanced force.
inline const Interval kDampingRange{0, 1, true, false};
/// Safety factors on the critical step, (0, 1].
inline const Interval kSafetyRange{0, 1, false, true};

} // namespace abrade
