#!/usr/bin/python3
"""Plot Chung & Ooi test 4 (oblique impact on a rigid plane) from the CSV the
verification test ChungOoiTest4 writes.

Usage: plot_chung_ooi_test4.py [CSV] [PNG]
Defaults: build/release/test-output/chung_ooi_test4.csv -> docs/figures/chung_ooi_test4.png
"""

import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the build machines have no display
import matplotlib.pyplot as plt

ROOT = Path(__file__).resolve().parent.parent
# The test's parameters, to draw the impulse solution as a continuous curve.
FRICTION, RADIUS, SPEED = 0.092, 2.5e-3, 3.9


def impulse_solution(degrees, e):
    """Rigid-body impulse solution (e_t, ω') as in ChungOoiObliqueImpact.cpp."""
    t = math.radians(degrees)
    vn, vt = SPEED * math.cos(t), SPEED * math.sin(t)
    if math.tan(t) >= 3.5 * FRICTION * (1 + e):
        return 1 - FRICTION * (1 + e) / math.tan(t), 5 * FRICTION * (1 + e) * vn / (2 * RADIUS)
    return 5 / 7, 5 * vt / (7 * RADIUS)


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def main():
    source = Path(sys.argv[1]) if len(sys.argv) > 1 else (
        ROOT / "build/release/test-output/chung_ooi_test4.csv")
    target = Path(sys.argv[2]) if len(sys.argv) > 2 else (
        ROOT / "docs/figures/chung_ooi_test4.png")
    rows = read_rows(source)
    theta = [r["theta_deg"] for r in rows]
    e = sum(r["en_sim"] for r in rows) / len(rows)
    sliding = math.degrees(math.atan(3.5 * FRICTION * (1 + e)))

    dense = [0.5 + 0.25 * i for i in range(358)]
    solution = [impulse_solution(d, e) for d in dense]

    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6))
    left.plot(theta, [r["et_sim"] for r in rows], "o", label="abrade")
    left.plot(dense, [s[0] for s in solution], "-", color="k", lw=1,
              label="rigid-body impulse solution")
    left.set_ylabel("tangential restitution $e_t = v_t'/v_t$")
    right.plot(theta, [r["omega_sim"] for r in rows], "o", label="abrade")
    right.plot(dense, [s[1] for s in solution], "-", color="k", lw=1,
               label="rigid-body impulse solution")
    right.set_ylabel("rebound angular velocity $\\omega'$ (rad/s)")
    for ax in (left, right):
        ax.axvline(sliding, color="grey", ls=":", lw=1)
        ax.set_xlabel("incidence angle $\\theta$ (degrees from the normal)")
        ax.set_xlim(0, 90)
        ax.grid(alpha=0.3)
    left.text(sliding + 1, 0.95, "gross sliding\n$\\tan\\theta \\geq 3.5\\mu(1+e)$", fontsize=8)
    right.legend(fontsize=8, loc="upper right")
    fig.suptitle("Chung & Ooi (2011) test 4: alumina sphere on a rigid plane, |v| = 3.9 m/s",
                 fontsize=10)
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=100)
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
