#!/usr/bin/python3
"""Median table of abrade's benchmark JSON lines, beside the peers' figures measured on this
machine kind (shared/bench/README.md, 2026-12-14, median of 3, particle-steps/s)."""
import json, statistics, sys

# (case, N): (YADE 1 thread, LIGGGHTS 1 process, YADE mean_z, YADE contacts)
PEERS = {
    ("b1", 1000): (4.81e6, 4.28e7, 0.0616476, None),
    ("b1", 8000): (2.17e6, 3.82e7, 0.124633, None),
    ("b1", 27000): (1.69e6, 3.82e7, 0.188913, None),
    ("b1d", 1000): (1.18e6, 6.39e6, 0.0321153, 1952),
    ("b1d", 8000): (6.27e5, 5.77e6, 0.0615873, 16715),
    ("b1d", 27000): (6.69e5, 3.79e6, 0.0907698, 58307),
    ("b2", 1000): (5.34e5, None, 0.205767, None),
}

runs = {}
for line in open(sys.argv[1]):
    r = json.loads(line)
    runs.setdefault((r["case"], r["n_bodies"], r["threads"]), []).append(r)

print("| case | N | abrade 1 thread | abrade 2 threads | 2T/1T | vs YADE (1T) | vs LIGGGHTS (1T) "
      "| contacts (YADE) | mean_z abrade / YADE |")
print("|---|---|---|---|---|---|---|---|---|")
for (case, n), (yade, lig, yz, yc) in PEERS.items():
    one, two = runs.get((case, n, 1)), runs.get((case, n, 2))
    if not one:
        continue
    m1 = statistics.median(r["particle_steps_per_s"] for r in one)
    m2 = statistics.median(r["particle_steps_per_s"] for r in two) if two else float("nan")
    last = one[-1]
    print(f"| {case.upper()} | {n} | {m1:.3g} | {m2:.3g} | {m2 / m1:.2f} | {m1 / yade:.1f}x "
          f"| {'—' if lig is None else f'{m1 / lig:.2f}x'} "
          f"| {last['contacts']} ({'—' if yc is None else yc}) | {last['mean_z']:.7g} / {yz} |")
