#!/usr/bin/env bash
# What two threads can get from this machine, beside what abrade's two threads get: for each
# B1d size, ROUNDS rounds (default 3) of
#   - one thread alone,
#   - two one-thread runs at once, each pinned to its own core (the machine's capacity for two
#     independent jobs, as a multiple of one alone),
#   - two threads,
# then the medians of the per-round ratios. On a shared virtual machine the two cores are not
# always two (docs/performance.md, "The two cores are not always two"): a two-thread speed-up
# is only the program's to the extent that the side-by-side capacity of the same round is near 2.
# Usage: bench/two_cores.sh [ROUNDS] [SIZES...]   (run on an otherwise idle machine)
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-3}
shift || true
SIZES=("${@:-8000 27000}")
read -r -a SIZES <<< "${SIZES[*]}"
STATES=$(cd ../shared/bench/states && pwd)
ABRADE=./build/release/abrade
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}
declare -A STEPS=([1000]=20000 [8000]=5000 [27000]=2000)
rate() { grep -o '"particle_steps_per_s": [0-9.e+]*' | awk '{print $2}'; }
median() { sort -n | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
for n in "${SIZES[@]}"; do
  state="$STATES/b1d_$n.txt.gz" steps=${STEPS[$n]:?no step count for size $n}
  # run THREADS [CORES]: one bench run, pinned to CORES if given; prints its rate.
  run() { taskset -c "${2:-0,1}" "$ABRADE" bench b1d --state "$state" --steps "$steps" --threads "$1" | rate; }
  capacity=() speedup=()
  for round in $(seq "$R"); do
    alone=$(run 1)
    side=$(mktemp)
    run 1 0 > "$side" &
    second=$(run 1 1)
    wait
    first=$(cat "$side")
    rm -f "$side"
    two=$(run 2)
    capacity+=("$(awk -v a="$alone" -v x="$first" -v y="$second" 'BEGIN{printf "%.3f", (x + y) / a}')")
    speedup+=("$(awk -v a="$alone" -v t="$two" 'BEGIN{printf "%.3f", t / a}')")
    echo "B1d $n round $round: 1T $alone, side by side $first + $second, 2T $two" >&2
  done
  echo "B1d $n: side-by-side capacity ${capacity[*]} (median $(printf '%s\n' "${capacity[@]}" | median)), 2T/1T ${speedup[*]} (median $(printf '%s\n' "${speedup[@]}" | median))"
done
