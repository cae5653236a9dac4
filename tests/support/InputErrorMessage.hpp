#pragma once
/// Test helper: the message of the InputError an action throws.

#include "abrade/core/Error.hpp"

#include <gtest/gtest.h>

#include <string>

namespace abrade::test {

/// Runs `action`, expects an InputError and returns its message ("" and a test failure
/// if nothing, or something else, is thrown).
template <class F> std::string inputErrorMessage(F&& action) {
    try {
        action();
    } catch (const InputError& error) {
        return error.what();
    }
    ADD_FAILURE() << "no InputError thrown";
    return "";
}

} // namespace abrade::test
