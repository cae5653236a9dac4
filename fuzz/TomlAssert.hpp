#pragma once
/// toml++'s internal assertions in the fuzz build (forced into every file of it with -include,
/// so that all of them see one definition): off, as in Debian's libtomlplusplus that the
/// normal builds link (compiled by GCC with NDEBUG, where they are nothing). Some of them are
/// wrong in toml++ 3.3.0: parse_key() asserts that the next character starts a key, but "[(" or
/// "[[[1]]]" reach it, and parse_value() asserts that it is not at a value terminator, but
/// "y=[}" reaches it (fixed upstream after 3.3.0); in both the parser then reports a parse
/// error, which is the right outcome, and ExperimentLoaderTest checks that it does. abrade's
/// own assertions stay on; toml++'s undefined behaviour (UBSan) is still a finding.
#define TOML_ASSERT(expr) static_cast<void>(0)
