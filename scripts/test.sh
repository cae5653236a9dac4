#!/usr/bin/env bash
# Set up (apt-get what is missing), configure, build and run the whole test suite; then build
# the fuzz targets and the sanitized unit tests (one clang build), and run the sanitized tests
# two at a time while each input reader is fuzzed for 30 s beside them (the fuzzers' time is
# fixed, so they share the cores rather than wait) (scripts/sanitize.sh, scripts/fuzz.sh;
# docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)"

# ABRADE_SANITIZE=0 leaves the sanitized tests out (their build adds about 2 minutes).
if [ "${ABRADE_SANITIZE:-1}" = "0" ]; then
  ./scripts/fuzz.sh 30
  exit
fi
./scripts/setup.sh --fuzz
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz -j "$(nproc)"
log=build/fuzz/sanitize.log
./scripts/sanitize.sh --no-build 2 > "$log" 2>&1 &
sanitize=$!
fuzz_status=0
./scripts/fuzz.sh 30 || fuzz_status=$?
sanitize_status=0
wait "$sanitize" || sanitize_status=$?
if [ "$sanitize_status" -eq 0 ]; then
  grep -E 'tests passed|Total Test time' "$log"
else
  cat "$log"
  echo "sanitize: FAILED (log $log)"
fi
[ "$fuzz_status" -eq 0 ] && [ "$sanitize_status" -eq 0 ]
