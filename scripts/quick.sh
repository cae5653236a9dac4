#!/usr/bin/env bash
# Set up (apt-get what is missing), configure, build, then run the main job: the paper's
# pipeline on a small sample (examples/quick.toml: two pressures, k = 0 and 1e-7), whose
# series, figures and report go to out/quick. Pass --resume to continue an interrupted run.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target abrade
./build/release/abrade run examples/quick.toml --out out/quick --jobs 2 "$@"
echo "quick: report out/quick/report.md, figures out/quick/figures/, series out/quick/k*/*/series.csv"
