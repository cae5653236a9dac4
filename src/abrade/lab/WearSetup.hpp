#pragma once
/// The wear settings of one series of an experiment file.

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/wear/ClumpWear.hpp"

namespace abrade {

/// WearSettings for Archard coefficient `coefficient` (one of config.coefficients).
inline WearSettings wearSettings(const WearConfig& config, Real coefficient) {
    WearSettings settings;
    settings.coefficient = coefficient;
    settings.batchFraction = config.batchFraction;
    settings.interval = config.interval;
    settings.realiseInterval = config.realiseInterval;
    settings.abradeWalls = config.abradeWalls;
    settings.recession.volumeTolerance = config.volumeTolerance;
    return settings;
}

} // namespace abrade
