#!/usr/bin/python3
"""Plot an achieved grading curve against its envelope, from the CSV that abrade writes
(`abrade shape --particles N --grading-csv FILE`, or the test Grading.WritesTheCurveOf...):
columns aperture_mm, passing_percent, min_percent, max_percent.

Usage: plot_grading.py [CSV] [PNG] [TITLE]
Defaults: docs/data/grading_800.csv -> docs/figures/grading_800.png
"""

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the build machines have no display
import matplotlib.pyplot as plt

ROOT = Path(__file__).resolve().parent.parent


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def main():
    source = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs/data/grading_800.csv"
    target = Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "docs/figures/grading_800.png"
    title = sys.argv[3] if len(sys.argv) > 3 else (
        "EN 13450 31.5/50 category A: 800 copies of one generated stone")
    rows = read_rows(source)
    aperture = [r["aperture_mm"] for r in rows]
    low = [r["min_percent"] for r in rows]
    high = [r["max_percent"] for r in rows]
    passing = [r["passing_percent"] for r in rows]
    inside = [lo <= p <= hi for p, lo, hi in zip(passing, low, high)]

    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    ax.fill_between(aperture, low, high, color="tab:blue", alpha=0.18, lw=0,
                    label="envelope (min–max % passing)")
    ax.plot(aperture, low, color="tab:blue", lw=0.8)
    ax.plot(aperture, high, color="tab:blue", lw=0.8)
    ax.plot(aperture, passing, "-", color="k", lw=1.2, label="drawn sample")
    for a, p, ok in zip(aperture, passing, inside):
        ax.plot(a, p, "o", ms=5, color="k" if ok else "tab:red", mfc="white" if ok else "tab:red")
    ax.set_xscale("log")
    ax.set_xticks(aperture)
    ax.set_xticklabels([f"{a:g}" for a in aperture])
    ax.minorticks_off()
    ax.set_xlabel("square sieve aperture (mm)")
    ax.set_ylabel("cumulative mass passing (%)")
    ax.set_ylim(-2, 102)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=100)
    print(f"wrote {target}" + ("" if all(inside) else " (some sieves outside the envelope)"))


if __name__ == "__main__":
    main()
