#!/usr/bin/env bash
# Set up (apt-get what is missing), configure, build and run the whole test suite, then fuzz
# each input parser for 30 s (scripts/fuzz.sh; docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)"
./scripts/fuzz.sh 30
