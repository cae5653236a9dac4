#!/usr/bin/python3
"""The paper's figures and a report from a run folder written by `abrade run`.

Usage: abrade_plot.py RUN_DIR   (also run by `abrade plot RUN_DIR`)

Reads RUN_DIR/run.json and the series.csv of each test, writes RUN_DIR/figures/*.png (the
equivalents of the paper's Figs. 6–10) and RUN_DIR/report.md (a table of the run, the
findings (a)–(e) evaluated from the CSVs and the quasi-static check of the shear rate). Bad
input: one message naming the file (and line and column), exit code 2, nothing written. See
docs/plots-and-report.md.
"""

import io
import re
import shutil
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: the run machines have no display
import matplotlib.pyplot as plt
import numpy as np
from PIL import Image

from abrade_findings import FAILED, confinement, evaluate, k_text, pct, quasi_static
from abrade_rundata import InputError, load_run, min_volume_index

EXIT_INPUT_ERROR = 2
DPI = 100
PALETTE_COLOURS = 64  # a palette PNG is a quarter of the size of an RGBA one, and looks the same
FIGURE_PRESSURE = 60e3  # the paper's Fig. 10 pressure, preferred when several are as common

# The paper's figure for each of its wear coefficients (titles only).
PAPER_FIGURE = {0.0: "Fig. 6", 1e-8: "Fig. 7", 1e-7: "Fig. 9"}

LABEL_AXIAL = r"axial strain $\varepsilon_a$ (%)"
LABEL_RATIO = "stress ratio q/p (–)"
LABEL_VOLUME = "volumetric strain $\\varepsilon_v$ (%)\ncontraction +"
LABEL_FRICTION = r"mobilised friction sin$\,\phi_{mob}$ (–)"
LABEL_MASS = "mass lost\n(% of initial sample mass)"
LABEL_PAIRS = "sphere pairs per\nparticle contact (–)"


def file_stem(name):
    """A series name made safe as part of a file name."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", name)


def paper_figure(k):
    """The paper's figure that a series with wear coefficient k corresponds to."""
    for paper_k, figure in PAPER_FIGURE.items():
        if np.isclose(k, paper_k, rtol=1e-6, atol=0.0):
            return f"{figure} equivalent"
    return "Figs. 6, 7, 9 equivalent"


def save(fig, folder, name):
    """Writes the figure as a palette PNG folder/name and closes it; returns name."""
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    plt.close(fig)
    image = Image.open(buffer).convert("RGB").quantize(colors=PALETTE_COLOURS)
    image.save(folder / name, optimize=True)
    return name


def draw_test(top, bottom, test, label, **style):
    """One test's raw q/p (top) and εv (bottom) in one colour, and for the mean of repeated
    runs each run faint behind it; returns the colour."""
    line, = top.plot(100 * test.axial, test.column("stress_ratio"), lw=0.9, label=label,
                     **style)
    style["color"] = line.get_color()
    bottom.plot(100 * test.axial, 100 * test.column("volumetric_strain"), lw=0.9, label=label,
                **style)
    for run in test.runs:
        top.plot(100 * run.axial, run.column("stress_ratio"), lw=0.4, alpha=0.3, **style)
        bottom.plot(100 * run.axial, 100 * run.column("volumetric_strain"), lw=0.4, alpha=0.3,
                    **style)
    return line.get_color()


# The line styles of a main test's rate checks, slowest last, and how the captions name them.
CHECK_DASHES = ("--", ":", "-.")
RATE_CHECK_LINES = ("dashed", "dotted", "dash-dotted")


def rate_checks_caption(series):
    """The caption's words for the rate checks of a series figure ("" without any)."""
    chain = max(len(series.checks_of(t)) for t in series.tests)
    if chain == 0:
        return ""
    if chain == 1:
        return "; dashed: the same shear at a lower rate"
    return f"; {', '.join(RATE_CHECK_LINES[:chain])}: the same shear at lower rates"


def series_figure(series, folder):
    """Figs. 6, 7, 9: q/p (top) and εv (bottom) against εa, one line per σ3; the rate checks
    dashed (then dotted, at the next lower rate) in their main test's colour, all labelled
    with their rates to tell them apart."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 6.4), sharex=True)
    for test in series.tests:
        checks = series.checks_of(test)
        colour = draw_test(top, bottom, test, test.rate_label() if checks else test.label())
        for check, dashes in zip(checks, CHECK_DASHES):
            draw_test(top, bottom, check, check.rate_label(), ls=dashes, color=colour)
    top.set_ylabel(LABEL_RATIO)
    bottom.set_ylabel(LABEL_VOLUME)
    bottom.set_xlabel(LABEL_AXIAL)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    top.set_title(f"k = {k_text(series.wear_coefficient)} ({paper_figure(series.wear_coefficient)}"
                  f"): raw data", fontsize=10)
    return save(fig, folder, f"series_{file_stem(series.name)}.png")


def friction_figure(run, folder):
    """Fig. 8: sin φ_mob with the ±4-point moving average, one panel per series."""
    shown = [s for s in run.series if s.tests]
    fig, axes = plt.subplots(1, len(shown), figsize=(4.2 * len(shown), 3.6), sharey=True,
                             squeeze=False)
    for ax, series in zip(axes[0], shown):
        for test in series.tests:
            line, = ax.plot(100 * test.axial, test.smoothed("sin_phi_mob"), lw=1.2,
                            label=test.label())
            ax.plot(100 * test.axial, test.column("sin_phi_mob"), lw=0.5, alpha=0.3,
                    color=line.get_color())
        ax.set_title(f"k = {k_text(series.wear_coefficient)}", fontsize=10)
        ax.set_xlabel(LABEL_AXIAL)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel(LABEL_FRICTION)
    fig.suptitle("Fig. 8 equivalent: ±4-point moving average (bold), raw (faint)", fontsize=10)
    return save(fig, folder, "friction.png")


def comparison_pressure(run):
    """The σ3 run in the most series; among equals the one nearest FIGURE_PRESSURE."""
    counts = {}
    for test in run.all_tests():
        counts[test.confining_pressure] = counts.get(test.confining_pressure, 0) + 1
    return max(counts, key=lambda p: (counts[p], -abs(p - FIGURE_PRESSURE)))


def wear_panels(tests):
    """The panels of Fig. 10 for these tests: (column, y label, scale) each. The member
    sphere pairs per particle contact (docs/triaxial-cell.md) join when every test has them:
    they show whether worn stones meet at more points."""
    panels = [("stress_ratio", LABEL_RATIO, 1), ("volumetric_strain", LABEL_VOLUME, 100),
              ("mass_lost_pct", LABEL_MASS, 1)]
    if tests and all("sphere_pairs_per_contact" in t.columns for t in tests):
        panels.append(("sphere_pairs_per_contact", LABEL_PAIRS, 1))
    return panels


def wear_figure(run, folder):
    """Fig. 10: the series at one σ3: q/p, εv and mass lost (and, when the CSVs have them,
    the sphere pairs per particle contact) against εa."""
    pressure = comparison_pressure(run)
    tests = [(series, test) for series in run.series for test in series.tests
             if test.confining_pressure == pressure]
    panels = wear_panels([test for _, test in tests])
    fig, axes = plt.subplots(len(panels), 1, figsize=(6.0, 2.8 * len(panels)), sharex=True)
    for series, test in tests:
        label = f"k = {k_text(series.wear_coefficient)}"
        for ax, (column, _, scale) in zip(axes, panels):
            ax.plot(100 * test.axial, scale * test.column(column), lw=0.9, label=label)
    for ax, (_, label, _) in zip(axes, panels):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel(LABEL_AXIAL)
    axes[0].set_title(f"Fig. 10 equivalent: σ3 = {pressure / 1e3:g} kPa, raw data", fontsize=10)
    return save(fig, folder, "wear.png")


def draw_figures(run, folder):
    """Every figure into folder; returns [(file name, caption)]."""
    figures = [(series_figure(s, folder),
                f"k = {k_text(s.wear_coefficient)} ({paper_figure(s.wear_coefficient)}): "
                f"stress ratio and volumetric strain (contraction positive)"
                + rate_checks_caption(s)
               + ("; faint: the repeated runs of a mean" if any(
                   t.runs for t in s.tests + [c for c, _ in s.rate_checks]) else ""))
               for s in run.series if s.tests]
    figures.append((friction_figure(run, folder),
                    "Fig. 8 equivalent: mobilised friction sin φ_mob = (σ1 − σ3)/(σ1 + σ3), "
                    "±4-point moving average"))
    figures.append((wear_figure(run, folder),
                    "Fig. 10 equivalent: the effect of k at one confining pressure"))
    return figures


def test_row(test, note=None):
    """The report's table row of one test (peak and minimum volume on smoothed curves),
    `note` after its name."""
    ratio = test.smoothed("stress_ratio")
    volume = test.smoothed("volumetric_strain")
    peak = int(np.argmax(ratio))
    turn = min_volume_index(test)
    at_turn = (f"{pct(volume[turn])} | {pct(test.axial[turn])} | {ratio[turn]:.3f}"
               if turn is not None else "not reached | – | –")
    runs = f"mean of {len(test.runs)} runs" if test.runs else None
    name = test.name + "".join(f" ({n})" for n in (note, runs) if n)
    return (f"| {test.series} | {k_text(test.wear_coefficient)} | {name} | "
            f"{test.confining_pressure / 1e3:g} | {len(test.axial)} | {pct(test.axial[-1])} | "
            f"{ratio[peak]:.3f} | {pct(test.axial[peak])} | {at_turn} | "
            f"{pct(test.column('volumetric_strain')[-1])} | "
            f"{test.column('mass_lost_pct')[-1]:.4f} % |")


def rows_of(test, note=None):
    """The table rows of a test and, for a mean, of each of its runs after it."""
    return [test_row(test, note)] + [test_row(r, "run of the mean") for r in test.runs]


def table_rows(run):
    """The table rows of every test with data, series by series, each rate check after its
    main test."""
    rows = []
    for series in run.series:
        for test in series.tests:
            rows += rows_of(test)
            for check in series.checks_of(test):
                rows += rows_of(check, "rate check")
    return rows


def run_table(run):
    """The report's table of every test with data, and the tests skipped."""
    lines = ["| series | k | test | σ3 (kPa) | rows | final εa | peak q/p | εa at peak | "
             "εv at min volume | εa at min volume | q/p at min volume | final εv | "
             "final mass lost |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += table_rows(run)
    lines.append("")
    lines.append("Peak and minimum volume are taken on the ±4-point moving averages; εv is "
                 "positive in contraction, so the minimum volume is the largest εv. "
                 "\"not reached\": the volume is still falling within the last 9 rows. "
                 "\"(rate check)\": the test above it sheared again at a lower rate; the "
                 "findings use the faster test. \"(mean of n runs)\": repeats of one shear "
                 "whose rates differ at the rounding level, averaged row by row; the findings "
                 "use the mean, and its runs follow it.")
    for series, name, reason in run.skipped:
        lines.append(f"- skipped {series}/{name}: {reason}")
    return lines


def finding_lines(finding):
    """The report's section of one finding; a check without a key (the quasi-static one) has
    its section's heading, and its claim stands below it."""
    lines = [f"### ({finding.key}) {finding.claim}" if finding.key else f"*{finding.claim}.*",
             "",
             f"**Verdict: {finding.verdict}.**", "",
             f"Criterion: {finding.criterion}.", ""]
    lines += [f"- {n}" for n in finding.numbers]
    if finding.verdict in FAILED:
        lines += ["", "Likely reasons, from the same CSVs:" if finding.reasons else
                  "Likely reasons: none that the CSVs show."]
        lines += [f"- {r}" for r in finding.reasons]
    return lines + [""]


def report_text(run, figures, findings, check, cell):
    """The whole report.md: `findings` are the paper's, `check` the quasi-static one, `cell`
    the confining pressure check."""
    lines = ["# Run report", "",
             f"Experiment: `{run.experiment or 'not named in run.json'}`; run folder "
             f"`{run.folder.resolve().name}`. Every number below is computed from the series.csv files by "
             "tools/abrade_plot.py (docs/plots-and-report.md).", "",
             "## Tests", ""]
    lines += run_table(run)
    lines += ["", "## Findings of the paper", ""]
    for finding in findings:
        lines += finding_lines(finding)
    lines += ["## Quasi-static check", ""]
    lines += finding_lines(check)
    lines += ["## Confining pressure check", ""]
    lines += finding_lines(cell)
    lines += ["## Figures", ""]
    for name, caption in figures:
        lines += [f"![{caption}](figures/{name})", "", f"*{caption}.*", ""]
    return "\n".join(lines)


def publish(staging, folder):
    """Moves staging/figures and staging/report.md into folder, replacing older ones."""
    target = folder / "figures"
    if target.exists():
        target.rename(staging / "old-figures")
    (staging / "figures").rename(target)
    (staging / "report.md").replace(folder / "report.md")


def write_outputs(run):
    """Draws the figures and writes the report in a temporary folder inside the run, then
    moves them into place; nothing is left behind if anything fails."""
    staging = Path(tempfile.mkdtemp(prefix=".plot-", dir=run.folder))
    try:
        (staging / "figures").mkdir()
        figures = draw_figures(run, staging / "figures")
        (staging / "report.md").write_text(report_text(run, figures, evaluate(run),
                                                       quasi_static(run), confinement(run)))
        publish(staging, run.folder)
        return len(figures)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def main(argv):
    """Entry point; returns the exit code."""
    if len(argv) != 2:
        print("usage: abrade_plot.py RUN_DIR", file=sys.stderr)
        return EXIT_INPUT_ERROR
    try:
        run = load_run(argv[1])
        for series, name, reason in run.skipped:
            print(f"abrade: warning: test {series}/{name} skipped: {reason}", file=sys.stderr)
        if not run.all_tests():
            raise InputError(f"{run.folder / 'run.json'}: expected at least one test with data")
        count = write_outputs(run)
    except InputError as e:
        print(f"abrade: error: {e}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except OSError as e:
        print(f"abrade: error: {argv[1]}: cannot write the figures and report: {e}",
              file=sys.stderr)
        return EXIT_INPUT_ERROR
    print(f"wrote {run.folder / 'report.md'} and {count} figures in {run.folder / 'figures'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
