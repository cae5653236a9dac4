#!/usr/bin/env bash
# Set up (apt-get what is missing), configure, build, then run the main job: the demo
# experiment examples/demo.toml, whose output goes to out/demo.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release > /dev/null
cmake --build --preset release -j "$(nproc)" --target abrade
./build/release/abrade run examples/demo.toml --out out/demo
echo "demo: time series out/demo/series.csv; open out/demo/particles.pvd and walls.pvd in ParaView"
