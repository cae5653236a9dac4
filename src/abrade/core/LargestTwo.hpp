#pragma once

#include "abrade/core/Types.hpp"

namespace abrade {

/// The two largest of a set of values, a repeated value counted twice (0 for the missing).
struct LargestTwo {
    Real first = 0, second = 0;
    void add(Real v) {
        if (v > first) {
            second = first;
            first = v;
        } else if (v > second) {
            second = v;
        }
    }
};

} // namespace abrade
