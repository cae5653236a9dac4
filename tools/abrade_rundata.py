"""Reading a run folder written by `abrade run` (run.json and one series.csv per shear test),
with the checks that turn bad input into one clear message, and the curve helpers the
figures and the findings share (moving average, common strain grid, per-test measures).

The run folder contract is in docs/plots-and-report.md.
"""

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# The columns this tool reads, by name (series.csv may carry more, in any order).
REQUIRED_COLUMNS = ("axial_strain", "volumetric_strain", "stress_ratio", "sin_phi_mob",
                    "coordination", "inertial_number", "mass_lost_pct")

# Columns read when present: an older series.csv may lack them.
OPTIONAL_COLUMNS = ("membrane_stress", "sphere_pairs_per_contact", "damping_work",
                    "boundary_work")

# The paper's moving average: ± 4 neighbouring data points (a centred window of 9).
HALF_WINDOW = 4

# The spacing of the common strain grid on which tests are compared (the rows' spacing).
GRID_STEP = 0.0005

# Tests from one stage whose strain rates differ by less than this fraction are repeats of one
# shear (replicates: the rates perturbed at the rounding level to sample the scatter between
# runs of one sample, docs/plots-and-report.md); a rate check differs by a factor, not 1e-3.
REPLICATE_TOLERANCE = 1e-3


class InputError(Exception):
    """Bad input: the message names the file and, for a CSV, the line and column."""


@dataclass
class ShearTest:
    """One shear test of the run with its series.csv columns (SI, strains as fractions)."""

    series: str
    wear_coefficient: float
    name: str
    confining_pressure: float
    csv: Path
    columns: dict = field(default_factory=dict)
    # The isotropic stage the test starts from (run.json "from"); None in an older run.json.
    stage: str = None
    # ε̇ in 1/s (run.json "axial_strain_rate"); None in an older run.json: no rate check then.
    axial_strain_rate: float = None
    # For the mean of replicates (see ensemble()): the runs averaged; empty for a single run.
    runs: list = field(default_factory=list)

    def column(self, name):
        """The raw column `name` as an array."""
        return self.columns[name]

    def smoothed(self, name):
        """The column `name` after the paper's ±4-point moving average."""
        return moving_average(self.columns[name])

    @property
    def axial(self):
        """Axial strain εa (fraction), one value per row."""
        return self.columns["axial_strain"]

    def label(self):
        """The legend entry of the test: its confining pressure (and the runs of a mean)."""
        runs = f", mean of {len(self.runs)} runs" if self.runs else ""
        return f"σ3 = {self.confining_pressure / 1e3:g} kPa{runs}"

    def rate_text(self):
        """The axial strain rate as written in the report and the legends."""
        return f"{self.axial_strain_rate:g} /s"

    def rate_label(self):
        """The legend entry where tests at one σ3 differ by their rate: σ3 and ε̇."""
        return f"{self.label()}, ε̇ = {self.rate_text()}"


@dataclass
class Series:
    """One wear coefficient of the run: its name, k (m²/N) and the tests that have data: the
    main test of each isotropic stage in `tests` (what the figures and findings (a)–(e) use,
    one per σ3) and the same shear repeated at a lower rate in `rate_checks`."""

    name: str
    wear_coefficient: float
    tests: list
    rate_checks: list = field(default_factory=list)  # (slower test, the next faster one)

    def checks_of(self, main):
        """The rate checks of one main test, each slower than the one before (by identity:
        tests hold arrays): the check of the main test, the check of that check, ..."""
        found = [main]
        for check, faster in self.rate_checks:
            if any(faster is t for t in found):
                found.append(check)
        return found[1:]


@dataclass
class Run:
    """A run folder: the experiment name, the series and the tests skipped for lack of data."""

    folder: Path
    experiment: str
    series: list
    skipped: list  # (series name, test name, reason)

    def all_tests(self):
        """Every main test that has data, series by series (rate checks are not among them)."""
        return [t for s in self.series for t in s.tests]

    def rate_checks(self):
        """Every (rate check, main test) pair, series by series."""
        return [pair for s in self.series for pair in s.rate_checks]


def moving_average(values, half_width=HALF_WINDOW):
    """Centred moving average over ±half_width points. Near the ends the window is cut to
    the points that exist (the first value is the mean of the first half_width + 1 points),
    so the curve keeps its length and is shifted by at most half_width / 2 points there."""
    values = np.asarray(values, dtype=float)
    n = len(values)
    sums = np.concatenate(([0.0], np.cumsum(values)))
    index = np.arange(n)
    low = np.maximum(index - half_width, 0)
    high = np.minimum(index + half_width + 1, n)
    return (sums[high] - sums[low]) / (high - low)


def common_grid(tests):
    """The axial strains, GRID_STEP apart, that every one of `tests` covers (may be empty)."""
    start = max(t.axial[0] for t in tests)
    end = min(t.axial[-1] for t in tests)
    if end < start:
        return np.array([])
    count = int(math.floor((end - start) / GRID_STEP + 1e-9)) + 1
    return start + GRID_STEP * np.arange(count)


def on_grid(test, name, grid, smooth=True):
    """Column `name` of `test` (smoothed unless smooth is False) interpolated on `grid`."""
    values = test.smoothed(name) if smooth else test.column(name)
    return np.interp(grid, test.axial, values)


def min_volume_index(test):
    """Row of the minimum volume (largest smoothed εv, contraction positive), or None when it
    falls within the last window of the test (the volume is still falling: no turning point)."""
    volumetric = test.smoothed("volumetric_strain")
    index = int(np.argmax(volumetric))
    return index if index < len(volumetric) - (2 * HALF_WINDOW + 1) else None


def _reason(error):
    """The OS's words for a failed read (without the path Python repeats), or the decoder's."""
    return getattr(error, "strerror", None) or str(error)


def _expect(condition, where, what):
    if not condition:
        raise InputError(f"{where}: expected {what}")


def _member(obj, key, kind, where, what):
    _expect(isinstance(obj, dict) and isinstance(obj.get(key), kind)
            and not isinstance(obj.get(key), bool), where, f"key '{key}' ({what})")
    return obj[key]


def _optional(obj, key, kind, where, what):
    """A key an older run.json lacks: None when absent, else checked as _member checks."""
    return _member(obj, key, kind, where, what) if key in obj else None


def _rate(entry, where):
    """The test's axial strain rate (1/s), a positive finite number, or None when absent."""
    what = "ε̇ in 1/s, a positive number"
    rate = _optional(entry, "axial_strain_rate", (int, float), where, what)
    _expect(rate is None or (math.isfinite(rate) and rate > 0), where,
            f"key 'axial_strain_rate' ({what}), got {rate}")
    return None if rate is None else float(rate)


def read_series_csv(path):
    """The REQUIRED_COLUMNS (and the OPTIONAL_COLUMNS it has) of one series.csv as arrays;
    None when it has no data rows yet.
    Raises InputError naming the file, line and column of the first defect."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read: {_reason(e)}") from e
    _expect(rows, f"{path}:1", "a header line naming the columns")
    header = [name.strip() for name in rows[0]]
    for name in REQUIRED_COLUMNS:
        _expect(name in header, f"{path}:1", f"a column '{name}' in the header")
    data = [(number, row) for number, row in enumerate(rows[1:], start=2) if row]
    if not data:
        return None
    names = REQUIRED_COLUMNS + tuple(n for n in OPTIONAL_COLUMNS if n in header)
    position = {name: header.index(name) for name in names}
    columns = {name: np.empty(len(data)) for name in names}
    for i, (number, row) in enumerate(data):
        _expect(len(row) == len(header), f"{path}:{number}",
                f"{len(header)} comma-separated cells as in the header, got {len(row)}")
        for name, j in position.items():
            cell = row[j].strip()
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            _expect(math.isfinite(value), f"{path}:{number}: column '{name}'",
                    f"a finite number, got '{cell}'")
            columns[name][i] = value
    axial = columns["axial_strain"]
    for i in range(1, len(axial)):
        _expect(axial[i] >= axial[i - 1], f"{path}:{data[i][0]}: column 'axial_strain'",
                f"rows in order of increasing axial strain, got {axial[i]:g} after "
                f"{axial[i - 1]:g}")
    return columns


def _read_test(folder, series, k, entry, where, skipped):
    name = _member(entry, "name", str, where, "the test name, a string")
    pressure = _member(entry, "confining_pressure", (int, float), where, "σ3 in Pa, a number")
    relative = _member(entry, "csv", str, where, "the series.csv path relative to the run")
    stage = _optional(entry, "from", str, where, "the isotropic stage it starts from, a string")
    rate = _rate(entry, where)
    path = folder / relative
    if not path.is_file():
        skipped.append((series, name, f"{relative} is missing"))
        return None
    columns = read_series_csv(path)
    if columns is None:
        skipped.append((series, name, f"{relative} has no data rows"))
        return None
    return ShearTest(series, float(k), name, float(pressure), path, columns, stage=stage,
                     axial_strain_rate=rate)


def _stage_key(test):
    """What makes tests repeats of one shear: the stage they start from, or, in an older
    run.json without "from", σ3 (each σ3 had its own stage)."""
    return ("from", test.stage) if test.stage is not None else ("σ3", test.confining_pressure)


def ensemble(runs):
    """The mean of replicate runs as one test: every column they all have, averaged row by
    row on the strain grid they all cover; named, placed and labelled as the first run."""
    grid = common_grid(runs)
    names = set.intersection(*(set(r.columns) for r in runs)) - {"axial_strain"}
    columns = {"axial_strain": grid}
    columns.update({name: np.mean([np.interp(grid, r.axial, r.column(name)) for r in runs],
                                  axis=0) for name in sorted(names)})
    first = runs[0]
    return ShearTest(first.series, first.wear_coefficient, first.name, first.confining_pressure,
                     first.csv, columns, stage=first.stage,
                     axial_strain_rate=first.axial_strain_rate, runs=list(runs))


def merge_replicates(group):
    """The tests of one stage with each set of replicates (rates within REPLICATE_TOLERANCE)
    replaced by its ensemble(), in the order of each set's first test."""
    sets = []
    for test in group:
        for members in sets:
            reference = members[0].axial_strain_rate
            if abs(test.axial_strain_rate - reference) <= REPLICATE_TOLERANCE * reference:
                members.append(test)
                break
        else:
            sets.append([test])
    return [ensemble(m) if len(m) > 1 else m[0] for m in sets]


def split_rate_checks(tests):
    """(main tests, [(rate check, the next faster test)]): replicates of one shear become
    their mean; then of the tests with a rate that start from one stage, the fastest (the
    first of equals) is the main test, so the figures and findings keep one curve per σ3, and
    each slower one a check of the next faster one (the quasi-static check halves the rate,
    and halves it again). Tests without a rate (an older run.json) are all main tests."""
    groups = {}
    for test in tests:
        if test.axial_strain_rate is not None:
            groups.setdefault(_stage_key(test), []).append(test)
    mains, checks = [], []
    for group in groups.values():
        group = sorted(merge_replicates(group), key=lambda t: -t.axial_strain_rate)
        mains.append(group[0])
        checks += list(zip(group[1:], group))
    # Main tests in the order of the given tests (by identity: tests hold arrays).
    main_of = {id(run): main for main in mains for run in (main.runs or [main])}
    ordered = {}
    for test in tests:
        if test.axial_strain_rate is None:
            ordered[id(test)] = test
        elif id(test) in main_of:
            ordered.setdefault(id(main_of[id(test)]), main_of[id(test)])
    return list(ordered.values()), checks


def load_run(folder):
    """Reads RUN_DIR/run.json and the CSVs it names; tests without data are listed as
    skipped, a shear repeated at a lower rate is a rate check of its series. Raises
    InputError on a missing or malformed run.json or CSV."""
    folder = Path(folder)
    manifest = folder / "run.json"
    try:
        text = manifest.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{manifest}: cannot read the run description: {_reason(e)}") from e
    try:
        document = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"{manifest}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}") from e
    series_list = _member(document, "series", list, str(manifest), "the list of series")
    experiment = document.get("experiment", "")
    skipped = []
    series = []
    for i, entry in enumerate(series_list):
        where = f"{manifest}: series[{i}]"
        name = _member(entry, "name", str, where, "the series name, a string")
        k = _member(entry, "wear_coefficient", (int, float), where, "k in m²/N, a number")
        test_list = _member(entry, "tests", list, where, "the list of tests")
        tests = [_read_test(folder, name, k, t, f"{where}.tests[{j}]", skipped)
                 for j, t in enumerate(test_list)]
        tests = sorted((t for t in tests if t is not None), key=lambda t: t.confining_pressure)
        series.append(Series(name, float(k), *split_rate_checks(tests)))
    return Run(folder, str(experiment), series, skipped)
