#!/usr/bin/env bash
# Set up (apt-get what is missing), configure, build and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)"
