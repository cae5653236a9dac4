#!/usr/bin/python3
"""Tests of tools/abrade_plot.py on synthetic runs whose verdicts are known by construction.

Each synthetic test has q/p = A (1 − exp(−εa/ε0)) and εv = v (εa/εm)(2 − εa/εm): the volume
is smallest at εa = εm, where q/p = A (1 − exp(−εm/ε0)); the net dilation at the end falls as
εm grows; the mass lost grows linearly to a chosen final value.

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

import numpy as np

TOOLS = Path(__file__).resolve().parent
sys.path.insert(0, str(TOOLS))

import abrade_plot  # noqa: E402
from abrade_findings import evaluate  # noqa: E402
from abrade_rundata import load_run, moving_average  # noqa: E402

HEADER = ("axial_strain,volumetric_strain,sigma1,sigma3,q,p,stress_ratio,sin_phi_mob,"
          "coordination,kinetic_energy,inertial_number,mass_lost_pct,membrane_stress,time")
PRESSURES = (30e3, 60e3, 120e3)
END = 0.10
STEP = 0.0005


def series_rows(pressure, amplitude=1.5, e0=0.01, em=0.035, contraction=0.01, mass=0.0,
                noise=0.0, seed=1, inertial=1e-4, coordination=5.0):
    """The rows of one synthetic series.csv, with uniform multiplicative noise ±noise."""
    rng = np.random.default_rng(seed)
    axial = STEP * np.arange(int(round(END / STEP)) + 1)
    ratio = amplitude * (1 - np.exp(-axial / e0)) * (1 + rng.uniform(-noise, noise, axial.size))
    volume = contraction * (axial / em) * (2 - axial / em) * (
        1 + rng.uniform(-noise, noise, axial.size))
    p = pressure * 3 / (3 - ratio)  # σ3 = pressure and q = ratio · p
    q = ratio * p
    sin_phi = q / (q + 2 * pressure)
    lost = mass * axial / END
    return [(a, v, pressure + qq, pressure, qq, pp, r, s, coordination, 1e-3, inertial, m,
             pressure, 0.1 * a)
            for a, v, qq, pp, r, s, m in zip(axial, volume, q, p, ratio, sin_phi, lost)]


def write_run(folder, series):
    """Writes run.json and the CSVs of {series name: (k, {test name: (σ3, rows or None)})}."""
    folder.mkdir(parents=True, exist_ok=True)
    manifest = {"experiment": "synthetic.toml", "series": []}
    for name, (k, tests) in series.items():
        entry = {"name": name, "wear_coefficient": k, "tests": []}
        for test, (pressure, rows) in tests.items():
            relative = f"{name}/{test}/series.csv"
            entry["tests"].append(
                {"name": test, "confining_pressure": pressure, "csv": relative})
            if rows is not None:
                path = folder / relative
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(HEADER + "\n" + "".join(
                    ",".join(f"{x:.10g}" for x in row) + "\n" for row in rows))
        manifest["series"].append(entry)
    (folder / "run.json").write_text(json.dumps(manifest, indent=1))


def paper_like(k0_amplitudes=(1.5, 1.5, 1.5)):
    """The paper's matrix as synthetic data: k = 0 identical up to 3 % noise; with wear the
    early curve flattens (ε0 grows) and the volume turns later (εm grows) with σ3 and k, with
    εm/ε0 = 3.5 everywhere (the same q/p at minimum volume); k = 1e-7 loses 10× the mass."""
    series = {"k0": (0.0, {f"p{p / 1e3:g}": (p, series_rows(p, amplitude=a, noise=0.03, seed=i))
                           for i, (p, a) in enumerate(zip(PRESSURES, k0_amplitudes))})}
    for k, first_em, mass in ((1e-8, 0.036, 0.02), (1e-7, 0.046, 0.2)):
        tests = {}
        for i, p in enumerate(PRESSURES):
            em = first_em + 0.004 * i
            tests[f"p{p / 1e3:g}"] = (p, series_rows(p, e0=em / 3.5, em=em, mass=mass * (1 + i / 4),
                                                     noise=0.03, seed=10 + i))
        series[f"k{k:g}"] = (k, tests)
    return series


def run_tool(folder):
    """Runs the tool in this process; returns (exit code, stdout + stderr)."""
    output = io.StringIO()
    with contextlib.redirect_stdout(output), contextlib.redirect_stderr(output):
        code = abrade_plot.main(["abrade_plot.py", str(folder)])
    return code, output.getvalue()


def report_only(folder):
    """The report.md text of a run, without drawing its figures (faster)."""
    run = load_run(folder)
    return abrade_plot.report_text(run, [], evaluate(run))


def verdict(report, key):
    """The verdict line of finding `key` in report.md."""
    section = report.split(f"### ({key})")[1]
    return section.split("**Verdict: ")[1].split(".**")[0]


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

    def test_nothing_left_but_the_outputs_and_rerun_replaces_them(self):
        code, output = run_tool(self.folder)
        self.assertEqual(code, 0, output)
        self.assertEqual(sorted(p.name for p in self.folder.iterdir()),
                         ["figures", "k0", "k1e-07", "k1e-08", "report.md", "run.json"])


class FindingsNotReproduced(unittest.TestCase):
    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()
        self.folder = Path(self.temp.name) / "run"

    def tearDown(self):
        self.temp.cleanup()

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
        series["k1e-07"] = (k, {n: (p, [row[:11] + (row[11] / 2,) + row[12:] for row in rows])
                                for n, (p, rows) in tests.items()})
        write_run(self.folder, series)
        report = report_only(self.folder)
        self.assertEqual(verdict(report, "d"), "not reproduced")
        self.assertIn("the k1e-07 tests did 0.50, 0.50, 0.50 times the frictional work of the "
                      "k1e-08 ones", report)

    def test_steeper_early_curve_and_more_dilation_at_higher_pressure(self):
        series = paper_like()
        k, tests = series["k1e-08"]
        names = list(tests)
        reversed_tests = {n: (tests[n][0], tests[m][1]) for n, m in zip(names, reversed(names))}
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


class BadInput(unittest.TestCase):
    def setUp(self):
        self.temp = tempfile.TemporaryDirectory()
        self.folder = Path(self.temp.name) / "run"
        write_run(self.folder, {"k0": (0.0, {"p30": (30e3, series_rows(30e3)),
                                             "p60": (60e3, series_rows(60e3))})})
        self.csv = self.folder / "k0/p60/series.csv"

    def tearDown(self):
        self.temp.cleanup()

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
