#!/usr/bin/env bash
# Extra wall time of abrasion: one shear test of an experiment with two wear series (k = 0 and
# k > 0), each from its own stage checkpoint, timed side by side with hyperfine.
#
#   bench/wear_overhead.sh [EXPERIMENT.toml] [TEST] [RUNS]
#
# Defaults: examples/quick.toml, its test p60, 3 runs. The experiment's first two wear
# coefficients are compared; the sample and stages are made once in out/bench-wear (reused
# afterwards). Prints hyperfine's table; the ratio of the means is the overhead.
set -euo pipefail
cd "$(dirname "$0")/.."
experiment=${1:-examples/quick.toml}
test=${2:-p60}
runs=${3:-3}
out=out/bench-wear
abrade=./build/release/abrade
series=($(/usr/bin/python3 -c "
import tomllib, sys
k = tomllib.load(open('$experiment', 'rb'))['wear']['coefficients'][:2]
print(' '.join('k' + format(v, 'g') for v in k))"))
[ -f "$out/sample/sample.ckpt" ] || "$abrade" sample "$experiment" --out "$out" > /dev/null
for s in "${series[@]}"; do
  "$abrade" run "$experiment" --out "$out" --job "$s" --resume > /dev/null
done
hyperfine --runs "$runs" \
  "$abrade run $experiment --out $out --job ${series[0]}/$test" \
  "$abrade run $experiment --out $out --job ${series[1]}/$test"
