#!/usr/bin/env bash
# Usage: scripts/sanitize.sh [--no-build] [JOBS]
# Build the sanitized subset of the unit tests (tests/sanitized/: clang, AddressSanitizer and
# UndefinedBehaviorSanitizer; the parsers, checkpoints, contact kernels, wear geometry and
# state check) in the fuzz build, and run it: `ctest -L sanitize` with JOBS processes (default:
# all cores). Exits non-zero on a failing test or any sanitizer report (UB is not recoverable
# and ASan aborts). --no-build: the build is already done (scripts/test.sh builds it with the
# fuzz targets and runs this beside the fuzzers). Details in docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build=1
if [ "${1:-}" = "--no-build" ]; then
  build=0
  shift
fi
jobs="${1:-$(nproc)}"

if [ "$build" -eq 1 ]; then
  ./scripts/setup.sh --fuzz
  cmake --preset fuzz > /dev/null
  cmake --build --preset fuzz -j "$jobs" --target abrade_sanitized_tests
fi
# Passive OpenMP waiting: a spinning thread on a shared core slows the tests tenfold. The
# leak suppressions cover the OpenMP runtime's own per-thread structures only.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  LSAN_OPTIONS="suppressions=$PWD/tests/sanitized/lsan.supp" OMP_WAIT_POLICY=PASSIVE \
  ctest --test-dir build/fuzz -L sanitize -j "$jobs" --output-on-failure --no-tests=error
