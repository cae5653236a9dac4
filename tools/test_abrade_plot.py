#!/usr/bin/python3
"""Tests of tools/abrade_plot.py on synthetic runs whose verdicts are known by construction.

Each synthetic test has q/p = A (1 − exp(−εa/ε0)) and εv = v (εa/εm)(2 − εa/εm): the volume
is smallest at εa = εm, where q/p = A (1 − exp(−εm/ε0)); the net dilation at the end falls as
εm grows; the mass lost grows linearly to a chosen final value. A rate check is the same
curve scaled (with the same noise, from the same seed) or cut short.

Run: /usr/bin/python3 test_abrade_plot.py [unittest options]
     /usr/bin/python3 test_abrade_plot.py --write-run DIR   (the paper-like run, for the CLI test)
"""

import contextlib
import io
import json
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path
from unittest import mock

import numpy as np
from PIL import Image

TOOLS = Path(__file__).resolve().parent
sys.path.insert(0, str(TOOLS))

import abrade_plot  # noqa: E402
import abrade_findings  # noqa: E402
from abrade_findings import confinement, evaluate, quasi_static  # noqa: E402
from abrade_rundata import load_run, moving_average  # noqa: E402

HEADER = ("axial_strain,volumetric_strain,sigma1,sigma3,q,p,stress_ratio,sin_phi_mob,"
          "coordination,kinetic_energy,inertial_number,mass_lost_pct,membrane_stress,time")
ENERGY_HEADER = ",damping_work,boundary_work"
PRESSURES = (30e3, 60e3, 120e3)
END = 0.10
STEP = 0.0005
# The strain rates of examples/paper.toml (1/s): 30 kPa is sheared slower to keep I below 1e-3.
PAPER_RATES = {30e3: 0.08, 60e3: 0.1, 120e3: 0.1}


def series_rows(pressure, amplitude=1.5, e0=0.01, em=0.035, contraction=0.01, mass=0.0,
                noise=0.0, seed=1, inertial=1e-4, coordination=5.0, end=END, membrane_drift=0.0,
                damping_share=None):
    """The rows of one synthetic series.csv up to εa = end, with uniform multiplicative noise
    ±noise (the rows a seed gives up to a shorter end are the first rows of a longer test);
    the membrane's stress rises linearly to (1 + membrane_drift) σ3 at εa = END. With a
    damping_share, the energy columns follow (ENERGY_HEADER): the walls' work 1000 J per unit
    of εa, that share of it to the damping."""
    rng = np.random.default_rng(seed)
    axial = STEP * np.arange(int(round(end / STEP)) + 1)
    ratio = amplitude * (1 - np.exp(-axial / e0)) * (1 + rng.uniform(-noise, noise, axial.size))
    volume = contraction * (axial / em) * (2 - axial / em) * (
        1 + rng.uniform(-noise, noise, axial.size))
    p = pressure * 3 / (3 - ratio)  # σ3 = pressure and q = ratio · p
    q = ratio * p
    sin_phi = q / (q + 2 * pressure)
    lost = mass * axial / END
    membrane = pressure * (1 + membrane_drift * axial / END)
    energy = [] if damping_share is None else [(damping_share * 1e3 * a, 1e3 * a) for a in axial]
    return [(a, v, pressure + qq, pressure, qq, pp, r, s, coordination, 1e-3, inertial, m,
             c, 0.1 * a) + (energy[i] if energy else ())
            for i, (a, v, qq, pp, r, s, m, c) in enumerate(zip(axial, volume, q, p, ratio,
                                                               sin_phi, lost, membrane))]


def write_run(folder, series):
    """Writes run.json and the CSVs of {series name: (k, {test name: (σ3, rows or None[, keys])})},
    keys: more of the test's run.json keys ("from", "axial_strain_rate"; an older run.json has
    neither)."""
    folder.mkdir(parents=True, exist_ok=True)
    manifest = {"experiment": "synthetic.toml", "series": []}
    for name, (k, tests) in series.items():
        entry = {"name": name, "wear_coefficient": k, "tests": []}
        for test, (pressure, rows, *keys) in tests.items():
            relative = f"{name}/{test}/series.csv"
            entry["tests"].append(
                {"name": test, "confining_pressure": pressure, "csv": relative, **dict(*keys)})
            if rows is not None:
                path = folder / relative
                path.parent.mkdir(parents=True, exist_ok=True)
                header = HEADER + (ENERGY_HEADER if len(rows[0]) > HEADER.count(",") + 1 else "")
                path.write_text(header + "\n" + "".join(
                    ",".join(f"{x:.10g}" for x in row) + "\n" for row in rows))
        manifest["series"].append(entry)
    (folder / "run.json").write_text(json.dumps(manifest, indent=1))


def shear_keys(pressure, rate=None):
    """The run.json keys of a test sheared from its σ3's stage, at the paper's rate unless
    `rate` is given."""
    return {"from": f"iso{pressure / 1e3:g}", "axial_strain_rate": rate or PAPER_RATES[pressure]}


def paper_like(k0_amplitudes=(1.5, 1.5, 1.5)):
    """The paper's matrix as synthetic data: k = 0 identical up to 3 % noise; with wear the
    early curve flattens (ε0 grows) and the volume turns later (εm grows) with σ3 and k, with
    εm/ε0 = 3.5 everywhere (the same q/p at minimum volume); k = 1e-7 loses 10× the mass. The
    k = 0 test at 60 kPa is repeated at half the rate to εa = 5 % (other noise, same curve)."""
    series = {"k0": (0.0, {f"p{p / 1e3:g}": (p, series_rows(p, amplitude=a, noise=0.03, seed=i),
                                             shear_keys(p))
                           for i, (p, a) in enumerate(zip(PRESSURES, k0_amplitudes))})}
    series["k0"][1]["p60-half-rate"] = (60e3, series_rows(60e3, noise=0.03, seed=5, end=0.05,
                                                          inertial=5e-5),
                                        shear_keys(60e3, rate=0.05))
    for k, first_em, mass in ((1e-8, 0.036, 0.02), (1e-7, 0.046, 0.2)):
        tests = {}
        for i, p in enumerate(PRESSURES):
            em = first_em + 0.004 * i
            tests[f"p{p / 1e3:g}"] = (p, series_rows(p, e0=em / 3.5, em=em, mass=mass * (1 + i / 4),
                                                     noise=0.03, seed=10 + i), shear_keys(p))
        series[f"k{k:g}"] = (k, tests)
    return series


def rate_check_run(folder, amplitude=1.515, end=END, inertial=8e-4,
                   keys=("from", "axial_strain_rate"), quarter=None, damping=(None, None)):
    """A k = 0 series at 30 and 60 kPa at 0.1 /s, and 60 kPa again from the same stage at
    0.05 /s up to εa = end, its q/p amplitude/1.5 times the main test's at every row (the same
    seed: the same noise); with `quarter`, at 0.025 /s too, with that amplitude. keys: which
    of the new run.json keys are written. damping: the damping shares of p60 and
    p60-half-rate (None: no energy columns)."""
    def given(stage, rate):
        return {key: value for key, value in (("from", stage), ("axial_strain_rate", rate))
                if key in keys}
    tests = {
        "p30": (30e3, series_rows(30e3, noise=0.01, seed=1, inertial=inertial),
                given("iso30", 0.1)),
        "p60": (60e3, series_rows(60e3, noise=0.01, seed=2, inertial=inertial,
                                  damping_share=damping[0]), given("iso60", 0.1)),
        "p60-half-rate": (60e3, series_rows(60e3, amplitude=amplitude, noise=0.01, seed=2,
                                            inertial=inertial / 2, end=end,
                                            damping_share=damping[1]),
                          given("iso60", 0.05))}
    if quarter is not None:
        tests["p60-quarter-rate"] = (60e3, series_rows(60e3, amplitude=quarter, noise=0.01,
                                                       seed=2, inertial=inertial / 4, end=end),
                                     given("iso60", 0.025))
    write_run(folder, {"k0": (0.0, tests)})


def run_tool(folder):
    """Runs the tool in this process; returns (exit code, stdout + stderr)."""
    output = io.StringIO()
    with contextlib.redirect_stdout(output), contextlib.redirect_stderr(output):
        code = abrade_plot.main(["abrade_plot.py", str(folder)])
    return code, output.getvalue()


def report_only(folder):
    """The report.md text of a run, without drawing its figures (faster)."""
    run = load_run(folder)
    return abrade_plot.report_text(run, [], evaluate(run), quasi_static(run), confinement(run))


def verdict_of(section):
    """The verdict of the first section in `section`."""
    return section.split("**Verdict: ")[1].split(".**")[0]


def verdict(report, key):
    """The verdict line of finding `key` in report.md."""
    return verdict_of(report.split(f"### ({key})")[1])


def quasi_static_section(report):
    """The report's quasi-static check, up to the figures."""
    return report.split("## Quasi-static check")[1].split("## Figures")[0]


def drawn_lines(series, folder):
    """{label: (q/p line, εv line)} of the series figure, drawn but not saved."""
    figures = []
    with mock.patch.object(abrade_plot, "save", lambda fig, where, name: figures.append(fig)):
        abrade_plot.series_figure(series, folder)
    top, bottom = figures[0].axes
    lines = {line.get_label(): (line, other)
             for line, other in zip(top.get_lines(), bottom.get_lines())}
    abrade_plot.plt.close(figures[0])
    return lines


class MovingAverage(unittest.TestCase):
    def test_centred_window_of_nine_points_cut_at_the_ends(self):
        values = np.arange(20.0)
        smoothed = moving_average(values)
        np.testing.assert_allclose(smoothed[4:16], values[4:16])  # linear: centred mean = value
        self.assertAlmostEqual(smoothed[0], np.mean(values[0:5]))
        self.assertAlmostEqual(smoothed[1], np.mean(values[0:6]))
        self.assertAlmostEqual(smoothed[19], np.mean(values[15:20]))

    def test_alternating_noise_falls_to_one_ninth(self):
        values = np.array([(-1.0) ** i for i in range(30)])
        np.testing.assert_allclose(np.abs(moving_average(values)[4:26]), 1 / 9)


class PaperLikeRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.temp = tempfile.TemporaryDirectory()
        cls.folder = Path(cls.temp.name) / "run"
        write_run(cls.folder, paper_like())
        cls.code, cls.output = run_tool(cls.folder)
        cls.report = (cls.folder / "report.md").read_text()

    @classmethod
    def tearDownClass(cls):
        cls.temp.cleanup()

    def test_exits_zero_and_writes_small_figures(self):
        self.assertEqual(self.code, 0, self.output)
        names = sorted(p.name for p in (self.folder / "figures").iterdir())
        self.assertEqual(names, ["friction.png", "series_k0.png", "series_k1e-07.png",
                                 "series_k1e-08.png", "wear.png"])
        for name in names:
            size = (self.folder / "figures" / name).stat().st_size
            self.assertTrue(5_000 < size < 300_000, f"{name}: {size} bytes")
            self.assertIn(f"](figures/{name})", self.report)

    def test_every_finding_reproduced(self):
        for key in "abcde":
            self.assertEqual(verdict(self.report, key), "reproduced", key)

    def test_mass_ratio_and_minimum_volume_numbers(self):
        # k = 1e-7 was given 10× the mass of k = 1e-8 at every pressure.
        self.assertEqual(self.report.count("ratio 10.0 (k ratio 10.0)"), 3)
        # q/p at minimum volume 1.5 (1 − e^−3.5) = 1.455 within the noise; εa at the turn.
        section = self.report.split("### (e)")[1].split("###")[0]
        found = re.findall(r"kPa q/p (\d\.\d+) at εa = (\d\.\d+) %", section)
        self.assertEqual(len(found), 9, section)
        for ratio, strain in found:
            self.assertAlmostEqual(float(ratio), 1.5 * (1 - np.exp(-3.5)), delta=0.03)
        # The turns were put at εm = 3.5 % (k = 0) to 5.4 % (k = 1e-7, 120 kPa).
        strains = sorted(float(strain) for _, strain in found)
        self.assertAlmostEqual(strains[0], 3.5, delta=0.3)
        self.assertAlmostEqual(strains[-1], 5.4, delta=0.3)

    def test_rate_check_quasi_static_and_in_the_table_not_in_the_findings(self):
        section = quasi_static_section(self.report)
        self.assertEqual(verdict_of(section), "quasi-static")
        self.assertIn("k0 σ3 = 60 kPa from iso60: p60 at 0.1 /s and p60-half-rate at 0.05 /s, "
                      "over εa 2.00 %–5.00 %", section)
        self.assertIn("| k0 | 0 | p60-half-rate (rate check) | 60 | 101 | 5.00 % |", self.report)
        # One curve per σ3 in the findings: (e) lists 3 tests a series, as without the check.
        self.assertEqual(self.report.split("### (e)")[1].count("k0: 30 kPa"), 1)
        self.assertNotIn("p60-half-rate", self.report.split("## Findings")[1].split(
            "## Quasi-static")[0])

    def test_rate_check_dashed_in_its_main_tests_colour(self):
        k0 = next(s for s in load_run(self.folder).series if s.name == "k0")
        lines = drawn_lines(k0, self.folder)
        # Each rate check follows its main test, which shows its rate too.
        self.assertEqual(list(lines), ["σ3 = 30 kPa", "σ3 = 60 kPa, ε̇ = 0.1 /s",
                                       "σ3 = 60 kPa, ε̇ = 0.05 /s", "σ3 = 120 kPa"])
        for check, main in zip(lines["σ3 = 60 kPa, ε̇ = 0.05 /s"],
                               lines["σ3 = 60 kPa, ε̇ = 0.1 /s"]):
            self.assertEqual((check.get_linestyle(), main.get_linestyle()), ("--", "-"))
            self.assertEqual(check.get_color(), main.get_color())
        self.assertIn("dashed: the same shear at a lower rate", self.report)

    def test_nothing_left_but_the_outputs_and_rerun_replaces_them(self):
        code, output = run_tool(self.folder)
        self.assertEqual(code, 0, output)
        self.assertEqual(sorted(p.name for p in self.folder.iterdir()),
                         ["figures", "k0", "k1e-07", "k1e-08", "report.md", "run.json"])


class InRunFolder(unittest.TestCase):
    """A test that writes a run of its own in a temporary folder, self.folder."""

    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()
        self.folder = Path(self.temp.name) / "run"

    def tearDown(self):
        self.temp.cleanup()


class FindingsNotReproduced(InRunFolder):
    def test_k0_curves_twenty_percent_apart(self):
        write_run(self.folder, paper_like(k0_amplitudes=(1.35, 1.5, 1.65)))
        report = report_only(self.folder)
        self.assertEqual(verdict(report, "a"), "not reproduced")
        # The largest deviation is 0.15/1.5 = 10 % of the mean, at 30 or 120 kPa.
        self.assertRegex(report, r"q/p largest deviation (9|10|11)\.\d% of the mean")
        # Uniform ±3 % noise scatters by 3 %/√3 = 1.7 % rms (a little less about the moving
        # average): a 10 % deviation is about 6 times that, more than the noise.
        reasons = report.split("### (a)")[1].split("###")[0].split("Likely reasons")[1]
        self.assertRegex(reasons, r"not row-to-row noise: the largest q/p deviation of "
                                  r"(9|10|11)\.\d% is [5-7]\.\d times the 1\.[5-8]% \(rms\)")
        self.assertIn("coordination numbers 5.00 at 30 kPa, 5.00 at 60 kPa, 5.00 at 120 kPa",
                      reasons)
        self.assertNotIn("inertial number", reasons)

    def test_k0_deviation_within_the_noise_and_a_fast_shear(self):
        series = paper_like()
        series["k0"] = (0.0, {f"p{p / 1e3:g}": (p, series_rows(
            p, amplitude=a, noise=0.3, seed=i, inertial=2e-3 / (i + 1)))
            for i, (p, a) in enumerate(zip(PRESSURES, (1.4, 1.5, 1.6)))})
        write_run(self.folder, series)
        report = report_only(self.folder)
        self.assertEqual(verdict(report, "a"), "not reproduced")
        reasons = report.split("### (a)")[1].split("###")[0].split("Likely reasons")[1]
        # ±30 % uniform noise: 17 % rms, more than any deviation of the smoothed curves.
        self.assertRegex(reasons, r"noise of the sample: the raw q/p scatters by 1[5-8]\.\d%")
        self.assertIn("the inertial number reaches 0.002 (k0 30 kPa), above 0.001", reasons)

    def test_mass_ratio_off_gives_the_ratio_of_frictional_works(self):
        series = paper_like()
        k, tests = series["k1e-07"]
        series["k1e-07"] = (k, {n: (p, [row[:11] + (row[11] / 2,) + row[12:] for row in rows],
                                    *keys)
                                for n, (p, rows, *keys) in tests.items()})
        write_run(self.folder, series)
        report = report_only(self.folder)
        self.assertEqual(verdict(report, "d"), "not reproduced")
        self.assertIn("the k1e-07 tests did 0.50, 0.50, 0.50 times the frictional work of the "
                      "k1e-08 ones", report)

    def test_steeper_early_curve_and_more_dilation_at_higher_pressure(self):
        series = paper_like()
        k, tests = series["k1e-08"]
        names = list(tests)
        reversed_tests = {n: (tests[n][0], tests[m][1], *tests[n][2:])
                          for n, m in zip(names, reversed(names))}
        series["k1e-08"] = (k, reversed_tests)
        write_run(self.folder, series)
        report = report_only(self.folder)
        self.assertEqual(verdict(report, "b"), "not reproduced")
        self.assertEqual(verdict(report, "c"), "not reproduced")
        # The k = 1e-8 tests lost 0.02–0.03 %: that is named as a likely reason.
        section = report.split("### (b)")[1].split("###")[0]
        self.assertRegex(section, r"largest mass lost by a worn test is 0\.0[23]\d+ %")

    def test_missing_series_and_csv(self):
        series = paper_like()
        del series["k1e-08"]
        k, tests = series["k1e-07"]
        tests["p60"] = (60e3, None)
        write_run(self.folder, series)
        code, output = run_tool(self.folder)
        self.assertEqual(code, 0, output)
        self.assertIn("warning: test k1e-07/p60 skipped: k1e-07/p60/series.csv is missing",
                      output)
        report = (self.folder / "report.md").read_text()
        self.assertIn("skipped k1e-07/p60", report)
        self.assertEqual(verdict(report, "d"),
                         "not evaluated (missing data: fewer than two k > 0 series with data)")


class RateCheck(InRunFolder):
    def check_section(self, **options):
        """The quasi-static section of the report of rate_check_run(**options)."""
        rate_check_run(self.folder, **options)
        return quasi_static_section(report_only(self.folder))

    def test_agrees_within_one_percent(self):
        section = self.check_section(amplitude=1.515)
        self.assertEqual(verdict_of(section), "quasi-static")
        # The same noise, 1.01 times the q/p: exactly 1 % at every εa. Uniform ±1 % noise
        # scatters by about 0.5 % (rms) about the moving average: about twice that.
        self.assertRegex(section, r"k0 σ3 = 60 kPa from iso60: p60 at 0\.1 /s and "
                                  r"p60-half-rate at 0\.05 /s, over εa 2\.00 %–10\.00 %: "
                                  r"largest q/p difference 1\.0% of p60's \(at εa = \d\.\d\d %\), "
                                  r"[1-3]\.\d times the noise \(0\.[4-6]% rms")
        self.assertIn("largest inertial number 0.0008 (p60) and 0.0004 (p60-half-rate)", section)
        self.assertNotIn("Likely reasons", section)
        run = load_run(self.folder)
        self.assertEqual([t.name for t in run.all_tests()], ["p30", "p60"])
        self.assertEqual([(c.name, m.name) for c, m in run.rate_checks()],
                         [("p60-half-rate", "p60")])
        self.assertEqual((run.rate_checks()[0][0].stage, run.rate_checks()[0][0].axial_strain_rate),
                         ("iso60", 0.05))

    def test_ten_percent_apart(self):
        section = self.check_section(amplitude=1.65)
        self.assertEqual(verdict_of(section), "not quasi-static")
        self.assertIn("largest q/p difference 10.0% of p60's", section)
        reasons = section.split("Likely reasons")[1]
        self.assertRegex(reasons, r"not row-to-row noise: k0/p60-half-rate's largest q/p "
                                  r"difference of 10\.0% is \d+\.\d times the 0\.[4-6]% \(rms\)")
        self.assertIn("a real dependence on the rate", reasons)
        self.assertNotIn("too fast", reasons)

    def test_main_test_too_fast(self):
        section = self.check_section(amplitude=1.5, inertial=1.5e-3)
        self.assertEqual(verdict_of(section), "not quasi-static")
        self.assertIn("largest q/p difference 0.0%", section)
        reasons = section.split("Likely reasons")[1]
        # I ∝ ε̇: 0.1 /s × 1e-3 / 1.5e-3 = 0.067 /s keeps it at the limit.
        self.assertIn("shear too fast: k0/p60 at 0.1 /s reaches an inertial number of 0.0015, "
                      "above 0.001", reasons)
        self.assertIn("at 0.067 /s or less", reasons)
        self.assertNotIn("p60-half-rate at 0.05 /s reaches", reasons)

    def test_rate_check_shorter_than_the_main_test(self):
        section = self.check_section(amplitude=1.515, end=0.05)
        self.assertEqual(verdict_of(section), "quasi-static")
        # Near its end the shorter test's moving average is cut (5 rows, not 9): not 1 % there.
        self.assertRegex(section, r"over εa 2\.00 %–5\.00 %: largest q/p difference 1\.\d%")
        report = report_only(self.folder)
        self.assertIn("| p60-half-rate (rate check) | 60 | 101 | 5.00 % |", report)
        self.assertIn("| p60 | 60 | 201 | 10.00 % |", report)

    def test_rate_check_stopping_before_the_comparison_starts(self):
        section = self.check_section(end=0.015)
        self.assertEqual(verdict_of(section), "not evaluated (missing data: q/p beyond "
                                              "εa = 2.00 % in k0/p60-half-rate)")
        self.assertIn("not compared, p60-half-rate stops at εa = 1.50 %, not beyond 2.00 %",
                      section)

    def test_older_run_json_without_the_new_keys(self):
        section = self.check_section(keys=())
        self.assertEqual(verdict_of(section),
                         "not evaluated (missing data: no test repeated at a lower rate)")
        run = load_run(self.folder)
        # Without rates nothing is a rate check: every test is a main test, as before.
        self.assertEqual([t.name for t in run.all_tests()], ["p30", "p60", "p60-half-rate"])
        self.assertEqual(run.rate_checks(), [])
        self.assertEqual({(t.stage, t.axial_strain_rate) for t in run.all_tests()}, {(None, None)})

    def test_rates_without_from_group_by_pressure(self):
        rate_check_run(self.folder, keys=("axial_strain_rate",))
        run = load_run(self.folder)
        self.assertEqual([(c.name, m.name) for c, m in run.rate_checks()],
                         [("p60-half-rate", "p60")])
        self.assertIn("k0 σ3 = 60 kPa: p60 at 0.1 /s", quasi_static_section(report_only(
            self.folder)))

    def test_a_quarter_rate_checks_the_half_rate(self):
        """Halved again: the quarter rate is compared with the half rate, not the main test.
        p60-half-rate is 1.6/1.5 = 6.7% above p60; p60-quarter-rate 1.56/1.6 = 2.5% below it
        (and 4% above p60, which a comparison with the main test would call within ±5%)."""
        section = self.check_section(amplitude=1.6, quarter=1.56)
        run = load_run(self.folder)
        self.assertEqual([(c.name, m.name) for c, m in run.rate_checks()],
                         [("p60-half-rate", "p60"), ("p60-quarter-rate", "p60-half-rate")])
        [series] = run.series
        self.assertEqual([c.name for c in series.checks_of(series.tests[1])],
                         ["p60-half-rate", "p60-quarter-rate"])
        self.assertEqual(verdict_of(section), "not quasi-static")
        self.assertRegex(section, r"p60 at 0\.1 /s and p60-half-rate at 0\.05 /s, over εa "
                                  r"2\.00 %–10\.00 %: largest q/p difference 6\.7% of p60's .*; "
                                  r"beyond ±5%")
        self.assertRegex(section, r"p60-half-rate at 0\.05 /s and p60-quarter-rate at "
                                  r"0\.025 /s, over εa 2\.00 %–10\.00 %: largest q/p difference "
                                  r"2\.5% of p60-half-rate's .*; within ±5%")
        self.assertIn("| p60-quarter-rate (rate check) | 60 |", report_only(self.folder))
        # Drawn dashed, then dotted, in the main test's colour.
        lines = drawn_lines(series, self.folder)
        main = lines["σ3 = 60 kPa, ε̇ = 0.1 /s"][0]
        for label, style in (("σ3 = 60 kPa, ε̇ = 0.05 /s", "--"),
                             ("σ3 = 60 kPa, ε̇ = 0.025 /s", ":")):
            self.assertEqual((lines[label][0].get_linestyle(), lines[label][0].get_color()),
                             (style, main.get_color()))
        self.assertEqual(abrade_plot.rate_checks_caption(series),
                         "; dashed, dotted: the same shear at lower rates")

    def test_the_damping_share_of_each_rate(self):
        section = self.check_section(damping=(0.08, 0.04))
        self.assertIn("p60 at 0.1 /s and p60-half-rate at 0.05 /s: the local damping took "
                      "8.0% (p60) and 4.0% (p60-half-rate) of the walls' work over εa "
                      "2.00 %–10.00 %", section)
        # Without the energy columns (an older series.csv) the line is left out.
        self.assertNotIn("the local damping took", self.check_section())

    def test_different_stages_are_not_rate_checks(self):
        rate_check_run(self.folder)
        manifest = json.loads((self.folder / "run.json").read_text())
        manifest["series"][0]["tests"][2]["from"] = "iso60-dense"
        (self.folder / "run.json").write_text(json.dumps(manifest))
        run = load_run(self.folder)
        self.assertEqual(run.rate_checks(), [])
        self.assertEqual(len(run.all_tests()), 3)


class Replicates(InRunFolder):
    """Repeats of one shear whose rates differ at the rounding level (docs/plots-and-report.md)
    are averaged: the findings judge their mean."""

    def write(self, p30_scales=(0.9, 1.0, 1.1), p120_amplitude=1.5, half_rate=False,
              rate_step=1e-6):
        """A k = 0 series: p30 three times at 0.08 /s × (1, 1 + rate_step, 1 − rate_step), its
        q/p scaled by `p30_scales` (mean 1.5 · their mean), p60 at 1.5, p120 at p120_amplitude;
        with half_rate, p30 twice again at 0.04 /s to εa = 5 %, scaled by 0.9 and 1.1."""
        tests = {}
        for name, scale, step in zip(("p30", "p30-r2", "p30-r3"), p30_scales,
                                     (0, rate_step, -rate_step)):
            tests[name] = (30e3, series_rows(30e3, amplitude=1.5 * scale),
                           shear_keys(30e3, rate=0.08 * (1 + step)))
        tests["p60"] = (60e3, series_rows(60e3), shear_keys(60e3))
        tests["p120"] = (120e3, series_rows(120e3, amplitude=p120_amplitude), shear_keys(120e3))
        if half_rate:
            for name, scale, step in (("p30-half-rate", 0.9, 0), ("p30-half-rate-r2", 1.1, 1e-6)):
                tests[name] = (30e3, series_rows(30e3, amplitude=1.5 * scale, end=0.05),
                               shear_keys(30e3, rate=0.04 * (1 + step)))
        write_run(self.folder, {"k0": (0.0, tests)})

    def test_the_runs_are_averaged_into_one_main_test(self):
        self.write()
        run = load_run(self.folder)
        self.assertEqual([t.name for t in run.all_tests()], ["p30", "p60", "p120"])
        self.assertEqual(run.rate_checks(), [])
        mean = run.all_tests()[0]
        self.assertEqual([r.name for r in mean.runs], ["p30", "p30-r2", "p30-r3"])
        # Row by row the mean of 0.9, 1.0 and 1.1 times one curve is that curve.
        rows = np.array(series_rows(30e3))
        np.testing.assert_allclose(mean.axial, rows[:, 0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(mean.column("stress_ratio"), rows[:, 6], rtol=1e-9)
        self.assertEqual(mean.label(), "σ3 = 30 kPa, mean of 3 runs")

    def test_finding_a_judges_the_mean_and_reports_the_runs_scatter(self):
        self.write()
        report = report_only(self.folder)
        # Any one run is 10 % off the others; the mean is not.
        self.assertEqual(verdict(report, "a"), "reproduced")
        self.assertIn("q/p largest deviation 0.0% of the mean", report)
        # Deviations −10 %, 0, +10 % of the mean: rms √(200/3) % = 8.2 %.
        self.assertIn("k0 30 kPa: the mean of 3 runs (p30, p30-r2, p30-r3); each run's q/p "
                      "deviates from their mean by 8.2% rms, 10.0% at most, over εa ≥ 2.00 %",
                      report)
        self.assertIn("| k0 | 0 | p30 (mean of 3 runs) | 30 | 201 |", report)
        self.assertIn("| k0 | 0 | p30-r3 (run of the mean) | 30 | 201 |", report)

    def test_a_deviation_beyond_the_mean_is_weighed_against_the_runs_scatter(self):
        self.write(p120_amplitude=1.65)
        report = report_only(self.folder)
        self.assertEqual(verdict(report, "a"), "not reproduced")
        # Mean curve 1.55: 0.1/1.55 = 6.5 %, against 8.2 %/√2 = 5.8 % for a mean of 3 runs.
        self.assertIn("q/p largest deviation 6.5% of the mean", report)
        self.assertIn("their mean (k0 30 kPa, 3 runs) is uncertain by about 5.8% (rms); the "
                      "largest q/p deviation of 6.5% is 1.1 times that", report)

    def test_rates_a_percent_apart_are_not_replicates(self):
        self.write(rate_step=0.01)
        run = load_run(self.folder)
        # 0.0808 /s is the fastest: the main test, and the other two rate checks of it.
        self.assertEqual([t.name for t in run.all_tests()], ["p30-r2", "p60", "p120"])
        self.assertEqual(sorted(c.name for c, _ in run.rate_checks()), ["p30", "p30-r3"])
        self.assertFalse(any(t.runs for t in run.all_tests()))

    def test_rate_check_of_means(self):
        self.write(half_rate=True)
        run = load_run(self.folder)
        [(check, main)] = run.rate_checks()
        self.assertEqual(([r.name for r in main.runs], [r.name for r in check.runs]),
                         (["p30", "p30-r2", "p30-r3"], ["p30-half-rate", "p30-half-rate-r2"]))
        section = quasi_static_section(report_only(self.folder))
        self.assertEqual(verdict_of(section), "quasi-static")
        # Near the check's end its moving average is cut (as in RateCheck): 0.1 % there.
        self.assertRegex(section, r"largest q/p difference 0\.[01]% of p30's")
        self.assertIn("k0 30 kPa: the mean of 2 runs (p30-half-rate, p30-half-rate-r2); each "
                      "run's q/p deviates from their mean by 10.0% rms, 10.0% at most", section)
        # Beyond the rows' noise, means are not said to differ by their fabrics: each averages
        # the differences between its runs.
        reason = abrade_findings.noise_reason([main, check], 0.5, "the difference", "the rate")
        self.assertIn("as what is left of the differences between runs may or as a real "
                      "dependence on the rate would", reason)
        self.assertNotIn("fabrics", reason)

    def test_figure_draws_the_mean_and_its_runs_faint(self):
        self.write()
        lines = drawn_lines(load_run(self.folder).series[0], self.folder)
        self.assertIn("σ3 = 30 kPa, mean of 3 runs", lines)
        faint = [line for line, _ in lines.values() if line.get_alpha() == 0.3]
        self.assertEqual(len(faint), 3)

    def test_confinement_checks_every_run(self):
        self.write()
        section = report_only(self.folder).split("## Confining pressure check")[1]
        for name in ("p30", "p30-r2", "p30-r3", "p60", "p120"):
            self.assertIn(f"k0/{name}: membrane stress", section)


class ConfiningPressure(InRunFolder):
    def section(self, drift, header=HEADER):
        """The confining pressure section of a k = 0 run at 30 and 60 kPa whose 60 kPa
        membrane drifts to (1 + drift) σ3, its CSVs written with `header`."""
        write_run(self.folder, {"k0": (0.0, {
            "p30": (30e3, series_rows(30e3)), "p60": (60e3, series_rows(60e3, membrane_drift=drift))})})
        if header != HEADER:
            for path in self.folder.glob("k0/*/series.csv"):
                lines = path.read_text().splitlines()
                kept = [i for i, name in enumerate(HEADER.split(",")) if name in header.split(",")]
                path.write_text("\n".join(",".join(line.split(",")[i] for i in kept)
                                          for line in lines) + "\n")
        return report_only(self.folder).split("## Confining pressure check")[1].split("## Figures")[0]

    def test_a_membrane_within_four_percent_holds(self):
        section = self.section(0.04)
        self.assertEqual(verdict_of(section), "held")
        self.assertIn("k0/p60: membrane stress +0.0% to +4.0% of σ3 = 60 kPa", section)

    def test_a_membrane_drifting_to_twice_the_pressure_does_not(self):
        section = self.section(1.0)
        self.assertEqual(verdict_of(section), "not held")
        self.assertIn("+0.5% to +100.0% of σ3 = 60 kPa (mean +50.2%", section)
        self.assertIn("–2.00 × σ3 while q/p′ takes σ3", section)
        self.assertIn("confined harder than σ3 on average", section)

    def test_a_series_csv_without_the_column_is_not_evaluated(self):
        header = ",".join(n for n in HEADER.split(",") if n != "membrane_stress")
        section = self.section(1.0, header=header)
        self.assertTrue(verdict_of(section).startswith("not evaluated"), section)


class WearPanels(InRunFolder):
    def run_with_pairs(self, pairs_in):
        """A k = 0 and a k = 1e-7 test at 60 kPa; the tests named in pairs_in get a
        sphere_pairs_per_contact column (1.5 on every row)."""
        write_run(self.folder, {"k0": (0.0, {"p60": (60e3, series_rows(60e3))}),
                                "k1e-07": (1e-7, {"p60": (60e3, series_rows(60e3, mass=0.2))})})
        for series in pairs_in:
            path = self.folder / series / "p60/series.csv"
            lines = path.read_text().splitlines()
            path.write_text("\n".join([lines[0] + ",sphere_pairs_per_contact"]
                                      + [line + ",1.5" for line in lines[1:]]) + "\n")
        return [t for s in load_run(self.folder).series for t in s.tests]

    def columns(self, tests):
        return [column for column, _, _ in abrade_plot.wear_panels(tests)]

    def test_the_pairs_panel_joins_when_every_test_has_the_column(self):
        tests = self.run_with_pairs(["k0", "k1e-07"])
        self.assertEqual(self.columns(tests), ["stress_ratio", "volumetric_strain",
                                               "mass_lost_pct", "sphere_pairs_per_contact"])
        self.assertEqual(list(tests[1].column("sphere_pairs_per_contact")[:2]), [1.5, 1.5])
        name = abrade_plot.wear_figure(load_run(self.folder), self.folder)
        # Four panels of 2.8 in at the tool's DPI: the panel reached the figure.
        with Image.open(self.folder / name) as image:
            self.assertEqual(image.size[1], round(4 * 2.8 * abrade_plot.DPI))

    def test_without_the_column_in_one_test_the_figure_keeps_three_panels(self):
        tests = self.run_with_pairs(["k1e-07"])
        self.assertEqual(self.columns(tests),
                         ["stress_ratio", "volumetric_strain", "mass_lost_pct"])


class BadInput(InRunFolder):
    def setUp(self):
        super().setUp()
        write_run(self.folder, {"k0": (0.0, {"p30": (30e3, series_rows(30e3)),
                                             "p60": (60e3, series_rows(60e3))})})
        self.csv = self.folder / "k0/p60/series.csv"

    def assert_refused(self, expected):
        """Exit 2, one message matching `expected`, and nothing written in the run folder."""
        before = sorted(p.name for p in self.folder.iterdir()) if self.folder.exists() else []
        code, output = run_tool(self.folder)
        self.assertEqual(code, 2, output)
        self.assertRegex(output, expected)
        after = sorted(p.name for p in self.folder.iterdir()) if self.folder.exists() else []
        self.assertEqual(after, before)
        self.assertNotIn("report.md", after)

    def test_missing_column(self):
        self.csv.write_text(self.csv.read_text().replace("sin_phi_mob", "sin_phi"))
        self.assert_refused(r"k0/p60/series\.csv:1: expected a column 'sin_phi_mob'")

    def test_non_numeric_cell(self):
        lines = self.csv.read_text().splitlines()
        cells = lines[3].split(",")
        cells[1] = "abc"
        lines[3] = ",".join(cells)
        self.csv.write_text("\n".join(lines) + "\n")
        self.assert_refused(r"series\.csv:4: column 'volumetric_strain': expected a finite "
                            r"number, got 'abc'")

    def test_short_row(self):
        with open(self.csv, "a") as f:
            f.write("0.5,0.1\n")
        self.assert_refused(r"series\.csv:\d+: expected 14 comma-separated cells")

    def test_missing_run_json(self):
        (self.folder / "run.json").unlink()
        self.assert_refused(r"run\.json: cannot read the run description")

    def test_malformed_json(self):
        (self.folder / "run.json").write_text('{"series": [\n  {"name": "k0",,}]}')
        self.assert_refused(r"run\.json:2:\d+: malformed JSON")

    def test_missing_key(self):
        manifest = json.loads((self.folder / "run.json").read_text())
        del manifest["series"][0]["tests"][1]["confining_pressure"]
        (self.folder / "run.json").write_text(json.dumps(manifest))
        self.assert_refused(r"run\.json: series\[0\]\.tests\[1\]: expected key "
                            r"'confining_pressure'")

    def write_key(self, key, value):
        """Sets `key` of the second test in run.json."""
        manifest = json.loads((self.folder / "run.json").read_text())
        manifest["series"][0]["tests"][1][key] = value
        (self.folder / "run.json").write_text(json.dumps(manifest))

    def test_from_not_a_string(self):
        self.write_key("from", 60)
        self.assert_refused(r"run\.json: series\[0\]\.tests\[1\]: expected key 'from' \(the "
                            r"isotropic stage it starts from, a string\)")

    def test_rate_not_a_positive_number(self):
        for value in ("fast", True, 0, -0.1):
            with self.subTest(value=value):
                self.write_key("axial_strain_rate", value)
                self.assert_refused(r"run\.json: series\[0\]\.tests\[1\]: expected key "
                                    r"'axial_strain_rate' \(ε̇ in 1/s, a positive number\)")

    def test_exit_code_of_the_script(self):
        (self.folder / "run.json").write_text("[]")
        result = subprocess.run([sys.executable, str(TOOLS / "abrade_plot.py"),
                                 str(self.folder)], capture_output=True, text=True)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("expected key 'series'", result.stderr)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--write-run":
        write_run(Path(sys.argv[2]), paper_like())
    else:
        unittest.main()
