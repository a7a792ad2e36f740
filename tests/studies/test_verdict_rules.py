"""Known answers for every verdict rule, the seeds rule, the statistics and the readings
score: each threshold is tried just inside, exactly at and just outside, and every
expected value is worked by hand or computed independently of the code under test."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.comparison import Comparison
from neuroarm.studies.common.stats import (
    Estimate,
    PhaseComparison,
    bootstrap_mean,
    bootstrap_speedup,
    welch_p,
)
from neuroarm.studies.readings.measure import best_first, is_measured, score, tie_break
from neuroarm.task.schedule import TEST, TRAIN

MAX_STEPS = 2000


def measured(
    train: float = 1000.0,
    test: float = 900.0,
    *,
    test_ci: tuple[float, float] = (880.0, 920.0),
    speedup: float = 10.0,
    p: float = 0.01,
    steps: list[float] | None = None,
) -> v.Measured:
    """A condition whose phase statistics are given directly (no bootstrap)."""
    comparison = PhaseComparison(
        train=Estimate(train, train - 20, train + 20),
        test=Estimate(test, *test_ci),
        speedup=Estimate(speedup, speedup - 1, speedup + 1),
        p_value=p,
        completion_train=1.0,
        completion_test=1.0,
        n_train=10,
        n_test=10,
    )
    steps = [500.0] * 10 if steps is None else steps
    tasks = pd.DataFrame({"phase": [TEST] * len(steps), "steps": steps, "reached": True})
    return v.Measured(tasks, comparison, MAX_STEPS)


# --- means: within ±15% of the published value -------------------------------------------


@pytest.mark.parametrize(
    ("ours", "verdict"),
    [
        (1149.0, v.REPRODUCED),  # inside: 14.9% above
        (1150.0, v.REPRODUCED),  # exactly 15% above: |d| <= margin
        (1151.0, v.NOT_REPRODUCED),  # just outside
        (851.0, v.REPRODUCED),
        (850.0, v.REPRODUCED),
        (849.0, v.NOT_REPRODUCED),
        (1120.0, v.REPRODUCED),  # inside 15%, outside a 10% margin
    ],
)
def test_a_mean_is_reproduced_within_the_default_margin(ours, verdict):
    rule = v.mean_rule(TEST, 1000.0, None, v.DEFAULT_MARGIN)
    assert rule(measured(test=ours, test_ci=(ours - 5, ours + 5))).verdict == verdict


def test_a_mean_outside_the_margin_keeps_the_direction_of_the_difference():
    # published test - training = -100 (test faster); ours 700 - 1000 < 0: same sign
    same = v.mean_rule(TEST, 1000.0, -100.0, 0.15)(measured(train=1000, test=700))
    assert same.verdict == v.DIRECTION
    other = v.mean_rule(TEST, 1000.0, -100.0, 0.15)(measured(train=600, test=700))
    assert other.verdict == v.NOT_REPRODUCED


def test_in_ci_is_shown_but_decides_nothing():
    # published 1000 inside our CI (600-1100) but our mean 700 is 30% off
    result = v.mean_rule(TEST, 1000.0, None, 0.15)(measured(test=700, test_ci=(600, 1100)))
    assert result.inside_ci is True and result.verdict == v.NOT_REPRODUCED


# --- intervals: our CI's centre within ±15% of the published centre ----------------------


@pytest.mark.parametrize(
    ("ci", "verdict", "overlap"),
    [
        ((1100.0, 1200.0), v.REPRODUCED, False),  # centre 1150 = 1000 + 15%
        ((1101.0, 1201.0), v.NOT_REPRODUCED, False),  # centre 1151
        ((950.0, 1050.0), v.REPRODUCED, True),
        ((1010.0, 1030.0), v.REPRODUCED, True),  # touching the published high end
        ((1010.5, 1030.0), v.REPRODUCED, False),  # just above it
        ((970.0, 990.0), v.REPRODUCED, True),  # touching the published low end
        ((970.0, 989.5), v.REPRODUCED, False),  # just below it
    ],
)
def test_an_interval_is_judged_by_its_centre(ci, verdict, overlap):
    rule = v.interval_rule(TEST, (990.0, 1010.0), 0.15)  # published centre 1000
    result = rule(measured(test=ci[0], test_ci=ci))  # a mean off the centre
    assert (result.verdict, result.inside_ci) == (verdict, overlap)
    assert result.ci == f"{ci[0]:.1f}-{ci[1]:.1f}"
    assert result.judged_value == sum(ci) / 2, "judged on the centre, shown as the mean"


def test_the_flagged_interval_is_used_as_printed_with_its_bounds_sorted():
    # Table 1's 6-target training interval is printed as 854.61-853.07
    rule = v.interval_rule(TEST, (854.61, 853.07), 0.15)
    centre = (854.61 + 853.07) / 2
    assert rule(measured(test=centre, test_ci=(centre - 1, centre + 1))).inside_ci is True


# --- p values: the same side of 0.05 ------------------------------------------------------


@pytest.mark.parametrize(
    ("published", "p", "verdict"),
    [
        ("<0.05", 0.0499, v.REPRODUCED),
        ("<0.05", 0.05, v.NOT_REPRODUCED),  # 0.05 is not below 0.05
        ("<0.05", 0.0501, v.NOT_REPRODUCED),
        (">0.05", 0.05, v.REPRODUCED),
        (">0.05", 0.0499, v.NOT_REPRODUCED),
        (">0.05", math.nan, v.NOT_REPRODUCED),
    ],
)
def test_a_p_class_is_the_same_side_of_005(published, p, verdict):
    got = v.p_class_rule(published)(measured(p=p))
    assert got.verdict == verdict
    assert got.ci == "", "a p has no interval"
    assert got.value == p or (math.isnan(p) and math.isnan(got.value))


@pytest.mark.parametrize(
    ("p", "verdict"),
    [(0.0499, v.REPRODUCED), (0.05, v.NOT_REPRODUCED), (math.nan, v.NOT_REPRODUCED)],
)
def test_a_published_p_below_005(p, verdict):
    assert v.p_below_rule()(measured(p=p)).verdict == verdict


@pytest.mark.parametrize(
    ("p", "text"),
    [
        (0.0123456, "0.0123"),
        (6.7e-250, "6.7e-250"),
        (0.5, "0.5"),
        (0.04999, "0.05"),
        (math.nan, "nan"),
    ],
)
def test_p_is_printed_with_three_significant_digits(p, text):
    assert v.fmt_p(p) == text


# --- "~15% faster in test": within 5 percentage points --------------------------------------


@pytest.mark.parametrize(
    ("speedup", "verdict"),
    [
        (15.0, v.REPRODUCED),
        (20.0, v.REPRODUCED),  # exactly 5 points above
        (20.01, v.DIRECTION),
        (10.0, v.REPRODUCED),
        (9.99, v.DIRECTION),
        (21.0, v.DIRECTION),  # inside a 10-point window, outside the rule's 5
        (0.01, v.DIRECTION),
        (0.0, v.NOT_REPRODUCED),
        (-3.0, v.NOT_REPRODUCED),
    ],
)
def test_the_speedup_rule(speedup, verdict):
    assert v.speedup_rule(15.0)(measured(speedup=speedup)).verdict == verdict


@pytest.mark.parametrize(("speedup", "inside"), [(15.5, True), (14.0, True), (13.9, False)])
def test_the_speedup_rule_reports_our_value_its_ci_and_whether_the_ci_holds_15(speedup, inside):
    """measured() gives the speed-up's CI as value -+ 1: 15.5 gives 14.5-16.5."""
    got = v.speedup_rule(15.0)(measured(speedup=speedup))
    assert got.value == speedup
    assert got.ci == f"{speedup - 1:.1f}-{speedup + 1:.1f}"
    assert got.inside_ci is inside


# --- "under N steps": the CI below N ---------------------------------------------------------


def test_under_n_steps_is_judged_on_the_ci_not_the_mean():
    rule = v.mean_below_rule(1000.0, n_resamples=999, seed=0)
    assert rule(measured(steps=[999.0] * 20)).verdict == v.REPRODUCED  # CI = 999-999
    assert rule(measured(steps=[1000.0] * 20)).verdict == v.NOT_REPRODUCED  # at N
    # mean 990 below N, but the spread puts the CI's top above it
    straddling = [490.0, 1490.0] * 10
    assert np.mean(straddling) == 990.0
    assert rule(measured(steps=straddling)).verdict == v.DIRECTION
    assert rule(measured(steps=[1200.0, 1300.0] * 10)).verdict == v.NOT_REPRODUCED


# --- "about N steps per task": the mean of every task within the margin ---------------------


@pytest.mark.parametrize(
    ("steps", "verdict"),
    [
        ([1610.0] * 10, v.REPRODUCED),  # exactly 15% above 1400
        ([1611.0] * 10, v.NOT_REPRODUCED),  # just above
        ([1190.0] * 10, v.REPRODUCED),  # exactly 15% below
        ([1189.0] * 10, v.NOT_REPRODUCED),  # just below
        ([400.0, 2400.0] * 5, v.REPRODUCED),  # mean 1400: the spread does not matter
        ([2000.0] * 10, v.NOT_REPRODUCED),
    ],
)
def test_about_n_steps_is_judged_on_the_mean_of_every_task(steps, verdict):
    got = v.approx_mean_rule(1400.0, 0.15)(measured(steps=steps))
    assert (got.value, got.verdict) == (pytest.approx(np.mean(steps)), verdict)


# --- "every task at 2000": >= 99% time out ----------------------------------------------------


@pytest.mark.parametrize(
    ("timeouts", "verdict"),
    [
        (100, v.REPRODUCED),
        (99, v.REPRODUCED),  # exactly 99%
        (98, v.DIRECTION),  # inside a 90% threshold, outside the rule's 99%
        (50, v.DIRECTION),  # exactly 50%
        (49, v.NOT_REPRODUCED),
    ],
)
def test_every_task_at_2000(timeouts, verdict):
    steps = [float(MAX_STEPS)] * timeouts + [300.0] * (100 - timeouts)
    result = v.timeouts_rule(TEST, mode_only=False)(measured(steps=steps))
    assert result.value == pytest.approx(timeouts)
    assert result.verdict == verdict


def test_peak_at_2000_needs_the_timeout_bin_as_mode_and_half_timing_out():
    rule = v.timeouts_rule(TEST, mode_only=True)
    assert rule(measured(steps=[2000.0] * 50 + [300.0] * 50)).verdict == v.NOT_REPRODUCED, (
        "a tie with the 300 bin: argmax takes the first, not the timeout bin"
    )
    assert rule(measured(steps=[2000.0] * 51 + [300.0] * 49)).verdict == v.REPRODUCED
    spread = [2000.0] * 49 + list(np.linspace(100, 1900, 51))
    assert rule(measured(steps=spread)).verdict == v.NOT_REPRODUCED, "49% time out"
    half = [2000.0] * 50 + list(np.linspace(100, 1900, 50))
    assert rule(measured(steps=half)).verdict == v.REPRODUCED, "exactly half time out"
    got = rule(measured(steps=half))
    assert (got.value, got.ci) == (50.0, "% timeouts")


# --- the seeds rule: a pooled reproduced needs more than half of the seeds -----------------


@pytest.mark.parametrize(
    ("n_reproduced", "n_seeds", "disagree"),
    [(2, 3, False), (1, 3, True), (1, 2, True), (2, 2, False), (2, 4, True), (3, 4, False)],
)
def test_seeds_disagree_unless_more_than_half_reproduce(n_reproduced, n_seeds, disagree):
    comparison = Comparison({}, {}, n_resamples=9, seed=0)
    assert comparison._disagree(v.REPRODUCED, n_reproduced, n_seeds) is disagree
    assert comparison._disagree(v.DIRECTION, n_reproduced, n_seeds) is False
    off = Comparison({}, {}, n_resamples=9, seed=0, seeds_must_agree=False)
    assert off._disagree(v.REPRODUCED, n_reproduced, n_seeds) is False


# --- the statistics ---------------------------------------------------------------------------


def welch_by_hand(a: np.ndarray, b: np.ndarray) -> float:
    """Welch's t and the Welch-Satterthwaite degrees of freedom, two-sided p."""
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    t = (a.mean() - b.mean()) / math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    return 2 * stats.t.sf(abs(t), df)


@pytest.mark.parametrize(
    ("train", "test"),
    [([900.0], [800.0, 700.0]), ([900.0, 800.0], [700.0]), ([5.0, 5.0], [3.0, 3.0, 3.0])],
)
def test_the_p_value_is_nan_below_two_tasks_a_phase_or_with_no_spread_at_all(train, test):
    assert math.isnan(welch_p(np.array(train), np.array(test)))


@pytest.mark.parametrize(
    ("train", "test"),
    [([2000.0, 2000.0, 2000.0], [400.0, 600.0, 900.0]), ([400.0, 600.0], [2000.0, 2000.0])],
)
def test_one_phase_without_spread_is_still_a_welch_test(train, test):
    """Every training task a timeout is a valid test: the other phase's spread carries it."""
    a, b = np.array(train), np.array(test)
    assert welch_p(a, b) == pytest.approx(welch_by_hand(a, b), rel=1e-9, abs=0)


def test_the_p_value_is_welchs_not_students():
    """Unequal sizes and spreads, where the two tests disagree by a factor ~6."""
    rng = np.random.default_rng(3)
    train = rng.normal(1000, 400, 30)
    test = rng.normal(850, 60, 300)
    expected = welch_by_hand(train, test)
    pooled = stats.ttest_ind(train, test, equal_var=True).pvalue
    assert abs(math.log(expected / pooled)) > 1.0, "the data separate the two tests"
    assert welch_p(train, test) == pytest.approx(expected, rel=1e-9, abs=0)


def test_the_mean_ci_is_a_95_percent_interval():
    """On 400 normal values the BCa interval is within 5% of the t interval's half-width
    (1.966 s / sqrt(n)); an 80% or 99% interval is 35% narrower or 31% wider."""
    rng = np.random.default_rng(5)
    values = rng.normal(800, 300, 400)
    half_t = stats.t.ppf(0.975, 399) * values.std(ddof=1) / math.sqrt(400)
    estimate = bootstrap_mean(values, n_resamples=9999, seed=0)
    assert (estimate.high - estimate.low) / 2 == pytest.approx(half_t, rel=0.05)
    assert estimate.low < values.mean() < estimate.high


def test_the_mean_ci_covers_the_true_mean_about_95_times_in_100():
    """200 samples of 40 from N(0, 1): a 95% interval covers 0 in 190 (sd 3.1) of them;
    the bounds 180-198 reject an 80% interval (160) and a 99.9% one (~200)."""
    rng = np.random.default_rng(11)
    hits = sum(
        bootstrap_mean(rng.normal(0, 1, 40), n_resamples=999, seed=i).contains(0.0)
        for i in range(200)
    )
    assert 180 <= hits <= 198


def test_the_speedup_ci_is_a_95_percent_interval():
    """Against the delta method: s = 100 (1 - m_te / m_tr), var(s) ~ 100^2 (v_te / m_tr^2
    + m_te^2 v_tr / m_tr^4) with v the variances of the means."""
    rng = np.random.default_rng(7)
    train, test = rng.normal(1000, 300, 500), rng.normal(850, 250, 800)
    m_tr, m_te = train.mean(), test.mean()
    v_tr, v_te = train.var(ddof=1) / 500, test.var(ddof=1) / 800
    half = 1.96 * 100 * math.sqrt(v_te / m_tr**2 + m_te**2 * v_tr / m_tr**4)
    estimate = bootstrap_speedup(train, test, n_resamples=9999, seed=0)
    assert estimate.value == pytest.approx(100 * (1 - m_te / m_tr), rel=1e-12)
    assert (estimate.high - estimate.low) / 2 == pytest.approx(half, rel=0.07)


# --- the readings score ----------------------------------------------------------------------


def test_the_score_counts_reproduced_only():
    verdicts = [v.REPRODUCED, v.DIRECTION, v.SEEDS_DISAGREE, v.NOT_REPRODUCED, v.REPRODUCED]
    assert score(verdicts) == 2


@pytest.mark.parametrize(
    ("verdict", "counts"),
    [
        (v.REPRODUCED, True),
        (v.NOT_REPRODUCED, True),
        (v.NOT_RUN, False),
        ("partial: 3 of 9 tasks", False),
    ],
)
def test_a_partial_or_missing_number_is_not_measured(verdict, counts):
    assert is_measured(verdict) is counts


def test_the_tie_break_is_the_mean_absolute_log_ratio():
    # |log 2| and |log 1/2| are both log 2: an undershoot is as far as an overshoot
    assert tie_break([(200.0, 100.0), (50.0, 100.0)]) == pytest.approx(math.log(2))
    assert tie_break([(100.0, 100.0)]) == 0.0
    assert tie_break([]) == math.inf


def test_the_ranking_breaks_ties_by_the_tie_break_whatever_the_input_order():
    rows = pd.DataFrame(
        {
            "reading": ["a", "b", "c", "d"],
            "score": [5, 6, 6, 4],
            "tie-break": [0.01, 0.30, 0.10, 0.0],
        }
    )
    assert list(best_first(rows).reading) == ["c", "b", "a", "d"]
    assert list(best_first(rows.iloc[::-1]).reading) == ["c", "b", "a", "d"]


def test_an_undershooting_reading_does_not_win_the_tie_break():
    """Without the absolute value, log(50 / 100) < 0 would rank the reading that is off by
    a factor 2 before the one off by 10%."""
    far = tie_break([(50.0, 100.0)])
    near = tie_break([(110.0, 100.0)])
    rows = pd.DataFrame({"reading": ["far", "near"], "score": [3, 3], "tie-break": [far, near]})
    assert list(best_first(rows).reading) == ["near", "far"]


@pytest.mark.parametrize("phase", [TRAIN, TEST])
def test_the_phase_estimate_is_the_phases_own(phase):
    m = measured(train=1000.0, test=700.0, test_ci=(690, 710))
    result = v.mean_rule(phase, 1000.0, None, 0.15)(m)
    assert result.value == (1000.0 if phase == TRAIN else 700.0)


@pytest.mark.parametrize(("margin", "shown"), [(0.15, "±15%"), (0.1, "±10%"), (0.125, "±12.5%")])
def test_the_rules_text_states_the_margin_it_judges_by(margin, shown):
    text = v.rules_text(margin)
    assert f"equivalence margin = {shown})" in text
    assert f"within {shown} of the published value" in text


# --- gaps mutmut found (its count at f8993fe) --------------------------------------------


def test_a_phase_mean_of_no_phase_is_an_error():
    with pytest.raises(ValueError, match="phase=None"):
        v.mean_rule(None, 900.0, None, 0.15)(measured())


def test_under_n_steps_gives_the_same_ci_every_time_and_shows_it():
    rule = v.mean_below_rule(1000.0, n_resamples=999, seed=0)
    steps = list(np.linspace(500, 1500, 40))
    first, again = rule(measured(steps=steps)), rule(measured(steps=steps))
    assert first.ci == again.ci, "the bootstrap is seeded"
    low, high = (float(x) for x in first.ci.split("-"))
    assert low < np.mean(steps) < high


def test_about_n_steps_and_p_below_show_no_interval():
    assert v.approx_mean_rule(1400.0, 0.15)(measured(steps=[1400.0] * 10)).ci == ""
    assert v.p_below_rule()(measured(p=0.01)).ci == ""


def test_timeouts_of_a_phase_without_tasks_are_not_a_number():
    got = v.timeouts_rule(TRAIN, mode_only=False)(measured(steps=[2000.0] * 10))
    assert math.isnan(got.value) and got.verdict == v.NOT_REPRODUCED


def test_the_timeout_bin_holds_the_timeouts_alone():
    """Bins of 100 steps from 0: 1950 lies in 1900-2000, a timeout (2000) in 2000-2100.
    Fifty of each tie, and the tie goes to the first bin: no peak at 2000. A bin from
    1901 would pool both (100 tasks) and call it one."""
    rule = v.timeouts_rule(TEST, mode_only=True)
    assert rule(measured(steps=[1950.0] * 50 + [2000.0] * 50)).verdict == v.NOT_REPRODUCED
    # the timeouts the mode by one task over the bin just below: a peak
    assert rule(measured(steps=[1999.0] * 50 + [2000.0] * 51)).verdict == v.REPRODUCED
    # bins 100 steps wide, not one: 50 timeouts against 25 + 25 in 1900-2000 is a tie
    # with the bin just below (one-step bins would see 50 against 25: a peak)
    tied = [1920.0] * 25 + [1980.0] * 25 + [2000.0] * 50
    assert rule(measured(steps=tied)).verdict == v.NOT_REPRODUCED


def test_a_diverged_run_names_its_first_diverged_task_and_has_no_value():
    tasks = pd.DataFrame(
        {
            "phase": [TRAIN, TRAIN, TRAIN, TEST],
            "task": [0, 1, 2, 0],
            "steps": [400, 37, 120, 55],
            "diverged": [False, True, False, True],
        }
    )
    got = v.diverged(tasks)
    assert (got.ci, got.verdict) == (f"{TRAIN} task 1, step 37 (2 diverged)", v.DIVERGED)
    assert math.isnan(got.value)
    assert v.diverged(tasks.assign(diverged=False)) is None


def test_an_interval_is_printed_with_the_digits_asked_for():
    assert v.fmt_ci(Estimate(1.0, 1.234, 5.678), 2) == "1.23-5.68"
    assert v.fmt_ci(Estimate(1.0, 1.234, 5.678)) == "1.2-5.7"


def test_a_missing_or_nan_value_is_shown_as_nan_and_others_at_their_digits():
    assert (v.fmt(None), v.fmt(float("nan"), 3)) == ("nan", "nan")
    assert (v.fmt(1.25), v.fmt(1.234, 2), v.fmt(-0.04)) == ("1.2", "1.23", "-0.0")
