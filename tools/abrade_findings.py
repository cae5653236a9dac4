"""The paper's findings (a)–(e) (issue 6) evaluated on a run: each gives its criterion, the
numbers measured from the CSVs and a verdict, and for a finding not reproduced the likely
reasons the same CSVs point to. Beside them, the simulation's own quasi-static check: a shear
repeated at a lower rate must give the same q/p. The criteria and why they were chosen are in
docs/plots-and-report.md; the thresholds are the constants below.
"""

from dataclasses import dataclass, field

import numpy as np

from abrade_rundata import common_grid, min_volume_index, on_grid

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
QUASI_STATIC = "quasi-static"
NOT_QUASI_STATIC = "not quasi-static"
# The verdicts after which the report lists the likely reasons.
HELD = "held"
NOT_HELD = "not held"
FAILED = (NOT_REPRODUCED, NOT_QUASI_STATIC, NOT_HELD)

# (a), (e), quasi-static check: curves or values "the same" when within this fraction of their
# mean (the check: of the faster test's curve; the issue's ±5 %).
SAME_TOLERANCE = 0.05
# (a): εv curves "the same" when within this fraction of the mean curve's excursion.
VOLUME_TOLERANCE = 0.10
# (a): the comparison starts here, past the small-strain part where stiffness differs.
COMPARE_FROM = 0.02
# (b): "early" q/p: the mean over rows with 0 < εa <= this.
EARLY_UNTIL = 0.02
# (d): the mass ratio must be within this fraction of the ratio of the wear coefficients.
RATIO_TOLERANCE = 0.30
# (d): the paper's bound on the total mass lost (% of the sample mass).
MASS_LIMIT_PCT = 0.5
# Reasons, quasi-static check: a shear is quasi-static below this inertial number (physics.md §7).
QUASI_STATIC_INERTIAL = 1e-3
# Reasons: a difference of smoothed curves within this many times the scatter of the raw q/p
# about its moving average is the noise of one sample (the ±4-point average divides the
# scatter of independent points by 3).
NOISE_FACTOR = 3


def not_evaluated(missing):
    """The verdict when the run lacks the data a finding needs."""
    return f"not evaluated (missing data: {missing})"


@dataclass
class Finding:
    """One finding: the paper's claim, the criterion, the measured numbers and the verdict.
    The quasi-static check is one too, with the simulation's claim and no key."""

    key: str
    claim: str
    criterion: str
    verdict: str = ""
    numbers: list = field(default_factory=list)
    # For a finding not reproduced: what in the data most likely explains it.
    reasons: list = field(default_factory=list)


def pct(value):
    """A strain or fraction as a percentage with two decimals."""
    return f"{100 * value:.2f} %"


def k_text(k):
    """A wear coefficient as written in the report."""
    return "0" if k == 0 else f"{k:g} m²/N"


def kpa(test):
    """The confining pressure of a test in kPa."""
    return f"{test.confining_pressure / 1e3:g} kPa"


def strictly_decreasing(values):
    """True when each value is below the one before it."""
    return all(b < a for a, b in zip(values, values[1:]))


def by_pressure(run):
    """{σ3: [tests at that σ3, in order of increasing k]} over all series."""
    groups = {}
    for series in sorted(run.series, key=lambda s: s.wear_coefficient):
        for test in series.tests:
            groups.setdefault(test.confining_pressure, []).append(test)
    return groups


def _largest_deviation(curves):
    mean = curves.mean(axis=0)
    return np.abs(curves - mean), mean


def late_rows(test):
    """The rows beyond COMPARE_FROM, where scatter is measured (all rows when fewer than two
    go beyond it)."""
    rows = test.axial >= COMPARE_FROM
    return rows if rows.sum() >= 2 else np.ones_like(rows)


def ratio_scatter(test):
    """Rms scatter of the raw q/p about its ±4-point moving average beyond COMPARE_FROM, as a
    fraction of the mean q/p there: the noise of the sample's force network."""
    rows = late_rows(test)
    raw = test.column("stress_ratio")[rows]
    smooth = test.smoothed("stress_ratio")[rows]
    return float(np.sqrt(np.mean((raw - smooth) ** 2)) / np.mean(smooth))


def replicate_scatter(test):
    """(rms, largest) deviation of each run's q/p (±4-point moving average) from the mean of
    the runs of an ensemble, relative to the mean, beyond COMPARE_FROM: the scatter between
    runs of one sample that differ at the rounding level."""
    rows = late_rows(test)
    late = test.axial[rows]
    mean = test.smoothed("stress_ratio")[rows]
    relative = np.array([on_grid(run, "stress_ratio", late) / mean - 1 for run in test.runs])
    return float(np.sqrt(np.mean(relative ** 2))), float(np.max(np.abs(relative)))


def replicate_lines(tests):
    """One line for each of `tests` that is the mean of repeated runs: its runs and their
    scatter about the mean."""
    lines = []
    for t in tests:
        if not t.runs:
            continue
        rms, largest = replicate_scatter(t)
        lines.append(f"{t.series} {kpa(t)}: the mean of {len(t.runs)} runs ("
                     + ", ".join(r.name for r in t.runs)
                     + f"); each run's q/p deviates from their mean by {rms:.1%} rms, "
                     f"{largest:.1%} at most, over εa ≥ {pct(COMPARE_FROM)}")
    return lines


def replicate_reason(tests, deviation, what):
    """With means of repeated runs among `tests`: how far `deviation` is beyond the
    uncertainty of a mean of n runs (their rms scatter / √(n − 1), at the noisiest)."""
    spread = [(replicate_scatter(t)[0] / np.sqrt(len(t.runs) - 1), t) for t in tests if t.runs]
    if not spread:
        return None
    uncertainty, test = max(spread, key=lambda item: item[0])
    return (f"scatter between runs: repeated runs of one sample differ at the rounding level "
            f"only, yet their mean ({test.series} {kpa(test)}, {len(test.runs)} runs) is "
            f"uncertain by about {uncertainty:.1%} (rms); {what} of {deviation:.1%} is "
            f"{deviation / uncertainty:.1f} times that")


def noise_times(tests, deviation):
    """(noise, deviation / noise) for a relative `deviation` of smoothed q/p values: the noise
    is the largest ratio_scatter of `tests`, so that tests are judged by the noisiest."""
    scatter = max(ratio_scatter(t) for t in tests)
    return scatter, deviation / scatter if scatter > 0 else float("inf")


def noise_reason(tests, deviation, what, dependence="the pressure"):
    """Whether a relative `deviation` of smoothed q/p values of `tests` is within the noise;
    beyond it, `dependence` names what a real difference would depend on."""
    scatter, times = noise_times(tests, deviation)
    if times <= NOISE_FACTOR:
        return (f"noise of the sample: the raw q/p scatters by {scatter:.1%} (rms) about its "
                f"moving average, and {what} of {deviation:.1%} is {times:.1f} times that; a "
                f"larger sample, or several samples, would separate the curves from the noise")
    # Means of repeated runs average the run-to-run differences of a fabric: what is left
    # over many rows is weighed by the scatter between runs (replicate_reason) instead.
    cause = ("as what is left of the differences between runs may" if all(t.runs for t in tests)
             else "as the fabrics of a sample of few particles do")
    return (f"not row-to-row noise: {what} of {deviation:.1%} is {times:.1f} times the "
            f"{scatter:.1%} (rms) scatter of the raw q/p about its moving average, so the "
            f"curves differ over many rows, {cause} or as a real dependence on {dependence} "
            f"would")


def largest_inertial(test):
    """The largest inertial number a test reaches, over all its rows (of every run of a
    mean: averaging would hide a fast one)."""
    return max(float(np.max(r.column("inertial_number"))) for r in (test.runs or [test]))


def rate_reason(tests):
    """A reason when some test is not quasi-static (inertial number above the limit)."""
    value, test = max(((largest_inertial(t), t) for t in tests), key=lambda item: item[0])
    if value <= QUASI_STATIC_INERTIAL:
        return None
    return (f"shear not quasi-static: the inertial number reaches {value:.2g} "
            f"({test.series} {kpa(test)}), above {QUASI_STATIC_INERTIAL:g}, so the rate acts "
            f"differently at each pressure (I falls as 1/√p′); a slower shear would tell")


def fabric_reason(tests):
    """The coordination numbers the tests start from: unequal fabrics after the isotropic
    stages make a systematic difference that no abrasion explains."""
    values = [float(t.column("coordination")[0]) for t in tests]
    return ("different fabrics at the start of shear: coordination numbers "
            + ", ".join(f"{c:.2f} at {kpa(t)}" for t, c in zip(tests, values))
            + " (the sample was compressed further for each higher pressure)")


def loss_reason(tests):
    """The mass the tests lost: little loss cannot change the mechanics much."""
    lost = [(float(t.column("mass_lost_pct")[-1]), t) for t in tests]
    largest, test = max(lost, key=lambda item: item[0])
    return (f"little wear to act: the largest mass lost by a worn test is {largest:.4f} % "
            f"({test.series} {kpa(test)}, εa = {pct(test.axial[-1])}), against up to "
            f"{MASS_LIMIT_PCT:g} % in the paper's tests")


def add_reasons(finding, reasons):
    """Keeps the reasons that apply (None: the diagnostic found nothing), each once."""
    finding.reasons += [r for r in reasons if r and r not in finding.reasons]


def finding_a(run):
    """(a) Without abrasion q/p and εv do not depend on σ3."""
    f = Finding("a", "without abrasion, q/p and εv do not depend on σ3",
                f"for k = 0, every q/p curve (±4-point moving average) lies within "
                f"±{SAME_TOLERANCE:.0%} of the mean curve for εa ≥ {pct(COMPARE_FROM)}, and every "
                f"εv curve within ±{VOLUME_TOLERANCE:.0%} of the mean εv curve's excursion "
                f"(its max − min), over the εa range all tests cover")
    series = [s for s in run.series if s.wear_coefficient == 0 and len(s.tests) >= 2]
    if not series:
        f.verdict = not_evaluated("no k = 0 series with two or more tests")
        return f
    passed = True
    for s in series:
        grid = common_grid(s.tests)
        late = grid[grid >= COMPARE_FROM]
        if len(late) < 2:
            f.verdict = not_evaluated(f"the tests of {s.name} do not all go beyond "
                                      f"εa = {pct(COMPARE_FROM)}")
            return f
        ratio = np.array([on_grid(t, "stress_ratio", late) for t in s.tests])
        volume = np.array([on_grid(t, "volumetric_strain", grid) for t in s.tests])
        ratio_dev, ratio_mean = _largest_deviation(ratio)
        ratio_worst = np.unravel_index(np.argmax(ratio_dev / ratio_mean), ratio.shape)
        relative = float((ratio_dev / ratio_mean)[ratio_worst])
        volume_dev, volume_mean = _largest_deviation(volume)
        excursion = float(volume_mean.max() - volume_mean.min())
        volume_worst = np.unravel_index(np.argmax(volume_dev), volume.shape)
        volume_relative = float(volume_dev[volume_worst]) / excursion if excursion > 0 else 0.0
        f.numbers.append(
            f"{s.name}: q/p largest deviation {relative:.1%} of the mean "
            f"({kpa(s.tests[ratio_worst[0]])} at εa = {pct(late[ratio_worst[1]])}), over "
            f"εa {pct(late[0])}–{pct(late[-1])}")
        f.numbers.append(
            f"{s.name}: εv largest deviation {pct(volume_dev[volume_worst])} "
            f"= {volume_relative:.1%} of the mean curve's excursion {pct(excursion)} "
            f"({kpa(s.tests[volume_worst[0]])} at εa = {pct(grid[volume_worst[1]])})")
        f.numbers += replicate_lines(s.tests)
        if relative > SAME_TOLERANCE:
            add_reasons(f, [noise_reason(s.tests, relative, "the largest q/p deviation"),
                            replicate_reason(s.tests, relative, "the largest q/p deviation")])
        if relative > SAME_TOLERANCE or volume_relative > VOLUME_TOLERANCE:
            add_reasons(f, [fabric_reason(s.tests), rate_reason(s.tests)])
        passed &= relative <= SAME_TOLERANCE and volume_relative <= VOLUME_TOLERANCE
    f.verdict = REPRODUCED if passed else NOT_REPRODUCED
    return f


def early_ratio(test):
    """Mean q/p over the rows with 0 < εa <= EARLY_UNTIL, or None if the test stops before."""
    if test.axial[-1] < EARLY_UNTIL:
        return None
    rows = (test.axial > 0) & (test.axial <= EARLY_UNTIL)
    return float(test.column("stress_ratio")[rows].mean())


def finding_b(run):
    """(b) With abrasion the early q/p curve flattens as σ3 rises."""
    f = Finding("b", "with abrasion, the early q/p curve flattens as σ3 rises",
                f"for every k > 0 series, the mean q/p over 0 < εa ≤ {pct(EARLY_UNTIL)} "
                f"strictly decreases with σ3 (k = 0 listed for comparison)")
    evaluated = []
    for s in sorted(run.series, key=lambda s: s.wear_coefficient):
        values = [(t, early_ratio(t)) for t in s.tests]
        values = [(t, v) for t, v in values if v is not None]
        if len(values) < 2:
            continue
        f.numbers.append(f"{s.name} (k = {k_text(s.wear_coefficient)}): "
                         + ", ".join(f"{kpa(t)} {v:.3f}" for t, v in values))
        if s.wear_coefficient > 0:
            decreasing = strictly_decreasing([v for _, v in values])
            evaluated.append(decreasing)
            if not decreasing:
                early = [v for _, v in values]
                spread = (max(early) - min(early)) / float(np.mean(early))
                add_reasons(f, [noise_reason([t for t, _ in values], spread,
                                             f"the spread of {s.name}'s early q/p"),
                                loss_reason(s.tests), rate_reason(s.tests)])
    if not evaluated:
        f.verdict = not_evaluated(f"no k > 0 series with two tests reaching εa = "
                                  f"{pct(EARLY_UNTIL)}")
    else:
        f.verdict = REPRODUCED if all(evaluated) else NOT_REPRODUCED
    return f


def net_dilation(tests):
    """−εv (smoothed, dilation positive) of each test at the largest εa all of them reach."""
    end = min(t.axial[-1] for t in tests)
    return end, [float(-on_grid(t, "volumetric_strain", np.array([end]))[0]) for t in tests]


def finding_c(run):
    """(c) Abrasion suppresses dilation, more so at higher σ3 and higher k."""
    f = Finding("c", "abrasion suppresses dilation, more so at higher σ3 and higher k",
                "net dilation −εv (±4-point moving average) at the largest εa the compared "
                "tests all reach: (σ3) strictly decreases with σ3 in every k > 0 series, and "
                "(k) strictly decreases with k at every σ3 run with two or more k")
    checks = {"σ3": [], "k": []}
    for s in run.series:
        if s.wear_coefficient > 0 and len(s.tests) >= 2:
            end, values = net_dilation(s.tests)
            checks["σ3"].append(strictly_decreasing(values))
            f.numbers.append(f"(σ3) {s.name} at εa = {pct(end)}: " + ", ".join(
                f"{kpa(t)} {pct(v)}" for t, v in zip(s.tests, values)))
    for pressure, tests in sorted(by_pressure(run).items()):
        if len(tests) >= 2:
            end, values = net_dilation(tests)
            checks["k"].append(strictly_decreasing(values))
            f.numbers.append(f"(k) σ3 = {pressure / 1e3:g} kPa at εa = {pct(end)}: " + ", ".join(
                f"k = {k_text(t.wear_coefficient)} {pct(v)}" for t, v in zip(tests, values)))
    missing = {"σ3": "no k > 0 series with two or more tests",
               "k": "no σ3 run with two or more k"}
    if not all(all(c) for c in checks.values()):
        f.verdict = NOT_REPRODUCED
        worn = [t for t in run.all_tests() if t.wear_coefficient > 0]
        contracting = [t for t in run.all_tests() if min_volume_index(t) is None]
        add_reasons(f, [loss_reason(worn) if worn else None,
                        ("dilation not begun: " + ", ".join(
                            f"{t.series} {kpa(t)}" for t in contracting)
                         + " still contract at their last εa, so their net dilation is "
                           "a contraction and ranks them by how far they got")
                        if contracting else None,
                        rate_reason(run.all_tests())])
    elif all(checks.values()):
        f.verdict = REPRODUCED
    else:
        f.verdict = not_evaluated("; ".join(missing[c] for c in checks if not checks[c]))
    return f


def mass_at(tests):
    """Cumulative mass lost (% of the sample) of each test at the largest εa all reach."""
    end = min(t.axial[-1] for t in tests)
    return end, [float(on_grid(t, "mass_lost_pct", np.array([end]), smooth=False)[0])
                 for t in tests]


def finding_d(run):
    """(d) The larger k loses about k_hi/k_lo (paper: 10×) the mass, under 0.5 % in total."""
    f = Finding("d", "k = 1e-7 loses about 10× the mass of k = 1e-8, and under 0.5 % in total",
                f"for the two largest k > 0 (paper: 1e-8 and 1e-7), at every σ3 both ran, the "
                f"ratio of the mass lost at the largest εa both reach is within "
                f"±{RATIO_TOLERANCE:.0%} of the ratio of the k; and no test loses "
                f"{MASS_LIMIT_PCT:g} % or more of the sample mass")
    worn = sorted((s for s in run.series if s.wear_coefficient > 0 and s.tests),
                  key=lambda s: s.wear_coefficient)
    if len(worn) < 2:
        f.verdict = not_evaluated("fewer than two k > 0 series with data")
        return f
    low, high = worn[-2], worn[-1]
    expected = high.wear_coefficient / low.wear_coefficient
    ratios = []
    for pressure, tests in sorted(by_pressure(run).items()):
        pair = [t for t in tests if t.series in (low.name, high.name)]
        if len(pair) == 2:
            end, (lost_low, lost_high) = mass_at(pair)
            ratio = lost_high / lost_low if lost_low > 0 else float("inf")
            ratios.append(ratio)
            f.numbers.append(
                f"σ3 = {pressure / 1e3:g} kPa at εa = {pct(end)}: k = "
                f"{k_text(high.wear_coefficient)} lost {lost_high:.4f} %, k = "
                f"{k_text(low.wear_coefficient)} lost {lost_low:.4f} %, ratio {ratio:.1f} "
                f"(k ratio {expected:.1f})")
    if not ratios:
        f.verdict = not_evaluated(f"no σ3 run with both {low.name} and {high.name}")
        return f
    final = [(float(t.column("mass_lost_pct")[-1]), t) for t in run.all_tests()]
    total, worst = max(final, key=lambda item: item[0])
    f.numbers.append(f"largest total mass lost: {total:.4f} % ({worst.series}/{worst.name}, "
                     f"εa = {pct(worst.axial[-1])})")
    within = all(abs(r / expected - 1) <= RATIO_TOLERANCE for r in ratios)
    f.verdict = REPRODUCED if within and total < MASS_LIMIT_PCT else NOT_REPRODUCED
    if not within:
        # Archard: mass lost = ρ k W, W the frictional work; the ratio of the losses over the
        # ratio of the k is the ratio of the works.
        works = ", ".join(f"{r / expected:.2f}" for r in ratios)
        f.reasons.append(
            f"different sliding: by Archard's law the loss is k times the frictional work, so "
            f"the {high.name} tests did {works} times the frictional work of the {low.name} "
            f"ones (σ3 in increasing order): wear changes how much the particles slide")
    if total >= MASS_LIMIT_PCT:
        f.reasons.append(f"wear too fast for this sample: {worst.series}/{worst.name} lost "
                         f"{total:.4f} %, at or above the paper's {MASS_LIMIT_PCT:g} %")
    return f


def finding_e(run):
    """(e) The stress ratio at minimum volume is about the same for all σ3."""
    f = Finding("e", "the stress ratio at minimum volume is about the same for all σ3 "
                     "(paper: about 1.2 at εa = 3.5–4 %)",
                f"in every series with two or more tests whose volume turns (the smoothed εv "
                f"maximum lies before the last 9 rows), q/p at minimum volume (both ±4-point "
                f"moving averages) lies within ±{SAME_TOLERANCE:.0%} of the series mean; the "
                f"paper's 1.2 and 3.5–4 % are compared, not judged")
    evaluated = []
    every = []  # (q/p, εa) at the minimum volume of every test whose volume turns
    for s in run.series:
        points = [(t, min_volume_index(t)) for t in s.tests]
        turned = [(t, i) for t, i in points if i is not None]
        for t, i in points:
            if i is None:
                f.numbers.append(f"{s.name} {kpa(t)}: no minimum volume before εa = "
                                 f"{pct(t.axial[-1])} (still contracting)")
        if len(turned) < 2:
            continue
        ratios = np.array([t.smoothed("stress_ratio")[i] for t, i in turned])
        every += [(r, t.axial[i]) for (t, i), r in zip(turned, ratios)]
        mean = float(ratios.mean())
        spread = float(np.abs(ratios - mean).max() / mean)
        evaluated.append(spread <= SAME_TOLERANCE)
        f.numbers.append(f"{s.name}: " + ", ".join(
            f"{kpa(t)} q/p {r:.3f} at εa = {pct(t.axial[i])}" for (t, i), r in
            zip(turned, ratios)) + f"; mean {mean:.3f}, largest deviation {spread:.1%}")
        if spread > SAME_TOLERANCE:
            add_reasons(f, [noise_reason([t for t, _ in turned], spread,
                                         f"the largest deviation of {s.name}'s q/p at minimum "
                                         f"volume"),
                            rate_reason(s.tests)])
    if every:
        ratios, strains = zip(*every)
        f.numbers.append(f"paper: q/p about 1.2 at εa = 3.5–4 %; this run: q/p {min(ratios):.3f}"
                         f"–{max(ratios):.3f} at εa = {pct(min(strains))}–{pct(max(strains))}")
    if not evaluated:
        f.verdict = not_evaluated("no series with two tests whose volume turns")
    else:
        f.verdict = REPRODUCED if all(evaluated) else NOT_REPRODUCED
    return f




def rate_difference(check, main):
    """(εa grid, |Δ q/p| / q/p of the main test, pointwise) of the smoothed q/p of a rate check
    and its main test from COMPARE_FROM on, over the range both cover; the grid has fewer
    than two points when they do not both go beyond COMPARE_FROM."""
    grid = common_grid([check, main])
    late = grid[grid >= COMPARE_FROM]
    if len(late) < 2:
        return late, np.array([])
    reference = on_grid(main, "stress_ratio", late)
    return late, np.abs(on_grid(check, "stress_ratio", late) - reference) / reference


def too_fast_reason(test, inertial):
    """A reason when `test` reaches an inertial number above the limit, with the rate that
    would bring its largest I to the limit (I grows as ε̇ at a given p′)."""
    if inertial <= QUASI_STATIC_INERTIAL:
        return None
    return (f"shear too fast: {test.series}/{test.name} at {test.rate_text()} reaches an "
            f"inertial number of {inertial:.2g}, above {QUASI_STATIC_INERTIAL:g}; I grows as "
            f"ε̇ (I = ε̇ d √(ρ/p′)), so at "
            f"{test.axial_strain_rate * QUASI_STATIC_INERTIAL / inertial:.2g} /s or less it "
            f"would stay within the limit")


def shorter(check, main):
    """The test of a pair that stops first."""
    return min((check, main), key=lambda t: t.axial[-1])


def pair_text(check, main):
    """How the report names a rate check and its main test: series, σ3, stage and rates."""
    return (f"{check.series} σ3 = {kpa(main)}"
            + (f" from {main.stage}" if main.stage is not None else "")
            + f": {main.name} at {main.rate_text()} and {check.name} at {check.rate_text()}")


def damping_share(test, start, end):
    """The share of the walls' work that the local damping took between εa = start and end
    (the energy columns damping_work and boundary_work, J since the test began); None for a
    series.csv without them."""
    if not {"damping_work", "boundary_work"} <= set(test.columns):
        return None
    damping = np.interp([start, end], test.axial, test.column("damping_work"))
    walls = np.interp([start, end], test.axial, test.column("boundary_work"))
    return float((damping[1] - damping[0]) / (walls[1] - walls[0]))


def check_rate(f, check, main):
    """Compares one rate check with the next faster test `main` (the series' main test or a
    check at the rate above), adding the numbers and reasons to `f`; returns whether the pair
    is quasi-static, or None when it cannot be compared."""
    pair = pair_text(check, main)
    late, relative = rate_difference(check, main)
    if not relative.size:
        first = shorter(check, main)
        f.numbers.append(f"{pair}: not compared, {first.name} stops at εa = "
                         f"{pct(first.axial[-1])}, not beyond {pct(COMPARE_FROM)}")
        return None
    worst = int(np.argmax(relative))
    difference = float(relative[worst])
    scatter, times = noise_times([main, check], difference)
    f.numbers.append(f"{pair}, over εa {pct(late[0])}–{pct(late[-1])}: largest q/p difference "
                     f"{difference:.1%} of {main.name}'s (at εa = {pct(late[worst])}), "
                     f"{times:.1f} times the noise ({scatter:.1%} rms scatter of the raw q/p "
                     f"about its moving average); "
                     + ("within" if difference <= SAME_TOLERANCE else "beyond")
                     + f" ±{SAME_TOLERANCE:.0%}")
    f.numbers += replicate_lines([main, check])
    inertial = [(largest_inertial(t), t) for t in (main, check)]
    f.numbers.append(f"{pair}: largest inertial number "
                     + " and ".join(f"{value:.2g} ({t.name})" for value, t in inertial))
    shares = [(damping_share(t, late[0], late[-1]), t) for t in (main, check)]
    if any(share is not None for share, _ in shares):
        f.numbers.append(f"{pair}: the local damping took "
                         + " and ".join(f"{share:.1%} ({t.name})" for share, t in shares
                                        if share is not None)
                         + f" of the walls' work over εa {pct(late[0])}–{pct(late[-1])}")
    if difference > SAME_TOLERANCE:
        what = f"{check.series}/{check.name}'s largest q/p difference"
        add_reasons(f, [noise_reason([main, check], difference, what, dependence="the rate"),
                        replicate_reason([main, check], difference, what)])
    add_reasons(f, [too_fast_reason(t, value) for value, t in inertial])
    return difference <= SAME_TOLERANCE and all(v <= QUASI_STATIC_INERTIAL for v, _ in inertial)


def quasi_static(run):
    """The simulation's check (not the paper's): each test repeated at a lower rate gives the
    q/p of the next faster test, and no test of a pair is fast. Any failing pair decides the verdict,
    then any pair too short to compare."""
    f = Finding("", f"The shear is quasi-static: a lower shear rate changes q/p by less than "
                    f"±{SAME_TOLERANCE:.0%}, and the inertial number stays at or below "
                    f"{QUASI_STATIC_INERTIAL:g} (physics.md §7)",
                f"for each rate check (a test sheared from the same isotropic stage as its "
                f"series' main test, at a lower rate) against the next faster test (the main "
                f"test, or the check at the rate above), over the εa range both tests cover from "
                f"εa = {pct(COMPARE_FROM)} on, the rate check's q/p (±4-point moving average) "
                f"lies within ±{SAME_TOLERANCE:.0%} of the faster test's at every εa (pointwise, "
                f"relative to the faster test's q/p there), and the inertial number of neither "
                f"test exceeds {QUASI_STATIC_INERTIAL:g}; the noise the difference is compared "
                f"with (reported, not judged) is the larger rms scatter of the two raw q/p "
                f"about their moving averages (εa ≥ {pct(COMPARE_FROM)})")
    pairs = run.rate_checks()
    if not pairs:
        f.verdict = not_evaluated("no test repeated at a lower rate")
        return f
    results = [check_rate(f, check, main) for check, main in pairs]
    short = [shorter(check, main) for (check, main), result in zip(pairs, results)
             if result is None]
    if False in results:
        f.verdict = NOT_QUASI_STATIC
    elif short:
        f.verdict = not_evaluated(f"q/p beyond εa = {pct(COMPARE_FROM)} in "
                                  + ", ".join(f"{t.series}/{t.name}" for t in short))
    else:
        f.verdict = QUASI_STATIC
    return f


# The membrane holds σ3 when its measured stress stays within this fraction of it.
MEMBRANE_TOLERANCE = 0.05


def confinement(run):
    """The simulation's check (not the paper's) that the membrane holds the confining
    pressure. q/p′ is computed with σ3 = p (physics.md §7), so a membrane that carries more
    than p confines the sample harder than the stress ratio says (as a servo that lagged the
    bulging sample once did, docs/triaxial-cell.md)."""
    f = Finding("", f"The membrane holds the confining pressure: its measured stress stays "
                    f"within ±{MEMBRANE_TOLERANCE:.0%} of σ3 in every test",
                f"for every test whose series.csv has the column membrane_stress (rate checks "
                f"included), |membrane stress / σ3 − 1| ≤ {MEMBRANE_TOLERANCE:.0%} at every row "
                f"after the first (the end of the isotropic stage)")
    tests = [r for t in run.all_tests() + [check for check, _ in run.rate_checks()]
             for r in (t.runs or [t]) if "membrane_stress" in r.columns and len(r.axial) > 1]
    if not tests:
        f.verdict = not_evaluated("no series.csv with a membrane_stress column and two rows")
        return f
    held = True
    for t in tests:
        ratio = t.column("membrane_stress")[1:] / t.confining_pressure - 1
        worst = int(np.argmax(np.abs(ratio)))
        f.numbers.append(f"{t.series}/{t.name}: membrane stress {ratio.min():+.1%} to "
                         f"{ratio.max():+.1%} of σ3 = {kpa(t)} (mean {ratio.mean():+.1%}; "
                         f"furthest at εa = {pct(t.axial[1 + worst])})")
        if abs(ratio[worst]) > MEMBRANE_TOLERANCE:
            held = False
            harder = "harder" if ratio.mean() > 0 else "less"
            add_reasons(f, [f"{t.series}/{t.name}: the membrane carried {1 + ratio.min():.2f}–"
                            f"{1 + ratio.max():.2f} × σ3 while q/p′ takes σ3, so its stress "
                            f"ratios and volumetric strains are those of a sample confined "
                            f"{harder} than σ3 on average"])
    f.verdict = HELD if held else NOT_HELD
    return f


def evaluate(run):
    """Every finding (a)–(e), in order."""
    return [finding(run) for finding in (finding_a, finding_b, finding_c, finding_d, finding_e)]
