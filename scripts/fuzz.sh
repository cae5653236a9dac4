#!/usr/bin/env bash
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
# Build the fuzz preset (clang, libFuzzer, ASan + UBSan; only the parsers) and run each fuzz
# target (all, or the TARGETs named: experiment stl clump_template bench_state checkpoint) for SECONDS
# (default 30) on a copy of its seed corpus fuzz/corpus/<target>/, one after the other, one
# process each. New corpus entries, logs and any crashing input go under build/fuzz/run/;
# the repository's corpus is never written. Exits non-zero if any target found something:
# an exception other than InputError, a crash, a sanitizer report, an input taking over
# the target's time limit (a hang: 1 s, 5 s for a checkpoint) or an allocation over 2 GB.
# Details in docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift $(( $# > 0 ? 1 : 0 ))
only=("$@")

./scripts/setup.sh --fuzz
cmake --preset fuzz > /dev/null
# Only the fuzz targets: the sanitized unit tests in the same build are scripts/sanitize.sh's.
cmake --build --preset fuzz -j "$(nproc)" --target FuzzExperiment FuzzStl FuzzClumpTemplate \
  FuzzBenchState FuzzCheckpoint

# target name, fuzz binary, dictionary, longest input (bytes; the seed checkpoints reach
# 9 kB), time limit per input (s: a restore builds a simulation, about 100 times the work of
# parsing a text file; 1 s stopped a run on an allocator stall of a loaded machine)
targets=(
  "experiment FuzzExperiment experiment.dict 8192 1"
  "stl FuzzStl stl.dict 8192 1"
  "clump_template FuzzClumpTemplate text.dict 8192 1"
  "bench_state FuzzBenchState text.dict 8192 1"
  "checkpoint FuzzCheckpoint checkpoint.dict 16384 5"
)
failed=()
ran=0
for entry in "${targets[@]}"; do
  read -r name binary dict max_len timeout <<< "$entry"
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " =~ " $name " ]]; then continue; fi
  ran=$((ran + 1))
  work="build/fuzz/run/$name"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp fuzz/corpus/"$name"/* "$work/corpus/"
  echo "fuzz: $name for ${seconds} s"
  # One process (libFuzzer's default; -jobs=N would fork children that log to ./fuzz-N.log).
  # -rss_limit_mb and -malloc_limit_mb: an input that makes a reader allocate over 2 GB (a
  # header claiming 2^31 triangles) is a finding, not a slow run.
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     "./build/fuzz/fuzz/$binary" "$work/corpus" -dict="fuzz/dict/$dict" \
       -max_total_time="$seconds" -max_len="$max_len" -timeout="$timeout" -rss_limit_mb=2048 \
       -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
       > "$work/log.txt" 2>&1; then
    grep -E '^#[0-9]+[[:space:]]+DONE' "$work/log.txt" | tr '\n' ' '
    echo
  else
    echo "fuzz: $name FOUND A BUG; log $work/log.txt, input in $work/artifacts/:"
    grep -E 'ERROR|SUMMARY|runtime error|terminate|Test unit written' "$work/log.txt" | head -10
    failed+=("$name")
  fi
done

if [ "$ran" -eq 0 ]; then
  echo "fuzz: no target named ${only[*]}; the targets are experiment stl clump_template bench_state checkpoint"
  exit 2
fi
[ ${#failed[@]} -eq 0 ] || echo "fuzz: findings in ${failed[*]}"
# The plain closing line of a test runner, one test per target.
echo "fuzz: $((ran - ${#failed[@]})) passed, ${#failed[@]} failed"
[ ${#failed[@]} -eq 0 ]
