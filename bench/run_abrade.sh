#!/usr/bin/env bash
# Runs abrade on every benchmark case of ../shared/bench (B1, B1d, B2; every size; 1 and 2
# threads), REPEATS times (default 3), and prints the median particle-steps/s per case with
# the peers' figures from ../shared/bench/README.md for comparison.
# Usage: bench/run_abrade.sh [REPEATS]   (run on an otherwise idle machine)
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-3}
SHARED=$(cd ../shared/bench && pwd)
ABRADE=./build/release/abrade
# Threads spin at the barriers between stages instead of sleeping: a step is short, and a
# sleeping thread costs a wake-up per barrier (docs/performance.md). Override to compare.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}
OUT=${OUT:-/tmp/abrade_bench.jsonl}
T=$(mktemp -d /tmp/abrade_bench.XXXXXX)
: > "$OUT"
for n in 1000 8000 27000; do /usr/bin/python3 "$SHARED/common/lattice.py" b1 $n "$T/b1_$n.txt"; done
/usr/bin/python3 "$SHARED/common/lattice.py" b2 1000 "$T/b2_1000.txt"
run() { echo ">> $*" >&2; "$ABRADE" bench "$@" | tee -a "$OUT" >&2; }
for rep in $(seq "$R"); do
  for th in 1 2; do
    run b1 --state "$T/b1_1000.txt" --steps 20000 --threads $th
    run b1 --state "$T/b1_8000.txt" --steps 20000 --threads $th
    run b1 --state "$T/b1_27000.txt" --steps 5000 --threads $th
    run b1d --state "$SHARED/states/b1d_1000.txt.gz" --steps 20000 --threads $th
    run b1d --state "$SHARED/states/b1d_8000.txt.gz" --steps 5000 --threads $th
    run b1d --state "$SHARED/states/b1d_27000.txt.gz" --steps 2000 --threads $th
    run b2 --state "$T/b2_1000.txt" --steps 20000 --threads $th
  done
done
rm -rf "$T"
/usr/bin/python3 bench/table.py "$OUT"
