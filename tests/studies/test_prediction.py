"""The prediction-interval column (bounded_prediction_rule.md), by hand."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.studies.common.prediction import (
    NOT_PLAUSIBLE,
    P_VALUE,
    PERCENT,
    PLAUSIBLE,
    RELATIVE,
    STEPS,
    UNINFORMATIVE,
    Scale,
    Target,
    plausible,
    possible_range,
    prediction_cell,
    prediction_interval,
)
from neuroarm.studies.prediction.blocks import unpaired_clause


def test_the_raw_interval_by_hand():
    values = [700.0, 800.0, 900.0, 1000.0]
    mean, sd, n = 850.0, math.sqrt(50000 / 3), 4
    half = stats.t.ppf(0.975, 3) * sd * math.sqrt(1 + 1 / n)
    got = prediction_interval(values)
    assert (got.value, got.low, got.high) == pytest.approx((mean, mean - half, mean + half))


T_975_2 = math.sqrt(2 * 0.95**2 / (1 - 0.95**2))


def test_a_steps_interval_on_the_logit_scale_by_hand():
    """Three seeds, M = 2000: y = ln(f / (1 - f)), f = (x - 1)/1999, worked with math
    alone; t(0.975, 2) from Student's t with 2 degrees of freedom in closed form,
    F(t) = 1/2 + t / (2 sqrt(2 + t^2)), so t^2 = 2 * 0.95^2 / (1 - 0.95^2)."""
    y = [math.log(499 / 1500), math.log(699 / 1300), math.log(899 / 1100)]
    mean = sum(y) / 3
    sd = math.sqrt(sum((v - mean) ** 2 for v in y) / 2)
    half = T_975_2 * sd * math.sqrt(4 / 3)
    back = [1 + 1999 / (1 + math.exp(-e)) for e in (mean, mean - half, mean + half)]
    got = prediction_interval([500.0, 700.0, 900.0], Scale(STEPS, max_steps=2000))
    assert got.value == pytest.approx(back[0], abs=1e-9)
    assert got.low == pytest.approx(back[1], abs=1e-9)
    assert got.high == pytest.approx(back[2], abs=1e-9)


def test_a_relative_difference_by_hand_keeps_its_ends_in_order():
    """x = 100 (1 - ratio): y = ln(1 - x/100) falls as x rises, so the ends swap back."""
    y = [math.log(0.9), math.log(0.8), math.log(0.7)]
    mean = sum(y) / 3
    sd = math.sqrt(sum((v - mean) ** 2 for v in y) / 2)
    half = T_975_2 * sd * math.sqrt(4 / 3)
    got = prediction_interval([10.0, 20.0, 30.0], Scale(RELATIVE))
    assert got.low == pytest.approx(100 * (1 - math.exp(mean + half)), abs=1e-9)
    assert got.high == pytest.approx(100 * (1 - math.exp(mean - half)), abs=1e-9)
    assert got.high < 100


@pytest.mark.parametrize(
    ("scale", "low", "high"),
    [
        (Scale(STEPS, max_steps=2000), 1.0, 2000.0),
        (Scale(PERCENT, n_tasks=1000), 0.0, 100.0),
        (Scale(RELATIVE), -math.inf, 100.0),
        (Scale(P_VALUE), 0.0, 1.0),
    ],
)
def test_no_interval_leaves_the_possible_range(scale, low, high):
    """Values piled at and near the bounds, and spread across them: every end inside."""
    rng = np.random.default_rng(0)
    top = {STEPS: 2000.0, PERCENT: 100.0, RELATIVE: 99.99, P_VALUE: 1.0}[scale.kind]
    bottom = {STEPS: 1.0, PERCENT: 0.0, RELATIVE: -300.0, P_VALUE: 0.0}[scale.kind]
    draws = [[top] * 3, [bottom] * 3, [top, top, bottom], [bottom, top, top, top]]
    draws += [list(rng.uniform(bottom, top, size=3)) for _ in range(200)]
    for values in draws:
        got = prediction_interval(values, scale)
        assert low <= got.low <= got.high <= high, values


def test_the_clips_hold_at_their_thresholds():
    steps, percent = Scale(STEPS, max_steps=2001), Scale(PERCENT, n_tasks=50)
    h = 0.5 / 2000  # half a step of [1, 2001]
    assert steps.to(1.0) == steps.to(1.5) == pytest.approx(math.log(h / (1 - h)))
    assert steps.to(1.5001) > steps.to(1.5)  # just inside the clip
    assert steps.to(2001.0) == steps.to(2000.5) == pytest.approx(math.log((1 - h) / h))
    assert percent.to(0.0) == percent.to(1.0) == pytest.approx(math.log(0.01 / 0.99))
    assert percent.to(1.0001) > percent.to(1.0)  # half of 50 tasks is 1%
    relative = Scale(RELATIVE)
    assert relative.to(100.0) == relative.to(99.99995) == pytest.approx(math.log(1e-6))
    assert relative.to(99.9998) > relative.to(99.99995)
    assert Scale(P_VALUE).to(0.0) == pytest.approx(-300.0)


@pytest.mark.parametrize(
    ("scale", "low", "high", "uninformative"),
    [
        (Scale(STEPS, max_steps=2001), 100.0, 1099.999, False),  # half of [1, 2001]: 1000
        (Scale(STEPS, max_steps=2001), 100.0, 1100.0, True),
        (Scale(STEPS, max_steps=2001), 100.0, 1100.001, True),
        (Scale(PERCENT, n_tasks=100), 10.0, 59.999, False),
        (Scale(PERCENT, n_tasks=100), 10.0, 60.0, True),
        (Scale(PERCENT, n_tasks=100), 10.0, 60.001, True),
        (Scale(RELATIVE), -50.0, 49.999, False),
        (Scale(RELATIVE), -50.0, 50.0, True),
        (Scale(RELATIVE), -50.0, 50.001, True),
        (Scale(P_VALUE), 0.001, 0.5, True),
        (Scale(P_VALUE), 0.0011, 0.5, False),
        (Scale(P_VALUE), 0.001, 0.4999, False),
        (Scale(P_VALUE), 1e-9, 0.9, True),
    ],
)
def test_uninformative_at_just_inside_and_outside_each_threshold(scale, low, high, uninformative):
    assert scale.uninformative(low, high) is uninformative


STEPS_2000 = Scale(STEPS, max_steps=2000)


@pytest.mark.parametrize(
    ("published", "where"),
    [(850.0, PLAUSIBLE), (850.0 + 700.0, NOT_PLAUSIBLE), (850.0 - 700.0, NOT_PLAUSIBLE)],
)
def test_a_plausible_draw_or_not(published, where):
    cell = prediction_cell([800.0, 820.0, 850.0, 880.0, 900.0], Target(published), STEPS_2000)
    assert cell.startswith(where + " (") and cell.endswith(", n=5)")


def test_just_inside_and_just_outside_the_interval():
    values = [800.0, 820.0, 850.0, 880.0, 900.0]
    high = prediction_interval(values, STEPS_2000).high
    assert prediction_cell(values, Target(high - 1e-6), STEPS_2000).startswith(PLAUSIBLE)
    assert prediction_cell(values, Target(high + 1e-6), STEPS_2000).startswith(NOT_PLAUSIBLE)


N_TASKS = 200
HALF_A_TASK = 100 * 0.5 / N_TASKS  # h of a percentage of 200 tasks, in points


@pytest.mark.parametrize(
    ("seeds", "published", "where"),
    [
        ([100.0] * 3, 100.0, PLAUSIBLE),  # Fig 5 A: every seed and the paper at 100%
        ([100.0] * 3, 100.0 - HALF_A_TASK, PLAUSIBLE),  # the hold itself
        ([100.0] * 3, 100.0 - 2 * HALF_A_TASK, NOT_PLAUSIBLE),  # one step inside it
        ([0.0] * 3, 0.0, PLAUSIBLE),
        ([0.0] * 3, 2 * HALF_A_TASK, NOT_PLAUSIBLE),
    ],
)
def test_a_published_percentage_at_a_bound_is_held_as_the_seeds_are(seeds, published, where):
    """bounded_prediction_bounds_rule.md: the seeds' 100% are held at 100 (1 - h), so the
    interval is that one point; the published value is held the same way."""
    cell = prediction_cell(seeds, Target(published, PERCENT), Scale(PERCENT, n_tasks=N_TASKS))
    assert cell.startswith(where + " ("), cell


@pytest.mark.parametrize(("published", "where"), [(2000.0, PLAUSIBLE), (1999.0, NOT_PLAUSIBLE)])
def test_a_published_mean_at_the_step_cap_is_held_as_the_seeds_are(published, where):
    """Seeds at the M-step cap: held at 1 + (M - 1)(1 - h) = M - 1/2; M - 1 is below it."""
    cell = prediction_cell([2000.0] * 3, Target(published), STEPS_2000)
    assert cell.startswith(where + " ("), cell


def test_the_bound_amendment_leaves_a_value_inside_the_hold_unchanged():
    """Inside the hold, the moved-back ends judge as y does, just inside and outside each."""
    values = [800.0, 820.0, 850.0, 880.0, 900.0]
    got = prediction_interval(values, STEPS_2000)
    for published in (got.low + 1e-6, got.high - 1e-6, got.low - 1e-6, got.high + 1e-6):
        where = PLAUSIBLE if got.low <= published <= got.high else NOT_PLAUSIBLE
        assert prediction_cell(values, Target(published), STEPS_2000).startswith(where)


def test_a_wide_interval_is_uninformative_never_plausible():
    """Three seeds spread over much of [1, 2000] (Fig 3's lr 1e-3 in the old rule)."""
    cell = prediction_cell([300.0, 700.0, 1500.0], Target(650.0), STEPS_2000)
    assert cell.startswith(f"{UNINFORMATIVE} (3 seeds) (")


def test_fewer_than_three_seeds_give_no_interval():
    assert prediction_cell([700.0, 800.0], Target(750.0), STEPS_2000) == "n < 3"


def test_a_p_value_is_compared_on_its_log_odds():
    ps = [0.001, 0.002, 0.004]
    cell = prediction_cell(ps, Target(0.002, P_VALUE), Scale(P_VALUE))
    assert cell.startswith(PLAUSIBLE) and "n=3" in cell


def test_a_p_class_counts_the_seeds_on_its_side():
    p_class = Scale(P_VALUE)
    assert (
        prediction_cell([0.01, 0.2, 0.04], Target(p_class="<0.05"), p_class)
        == "2 of 3 on the published side"
    )
    assert (
        prediction_cell([0.01, 0.2, 0.05], Target(p_class=">0.05"), p_class)
        == "2 of 3 on the published side"
    )


def test_a_bound_has_no_prediction():
    assert prediction_cell([1.0, 2.0, 3.0], None, None) == ""


def test_an_unknown_scale_or_a_scale_without_its_bound_is_refused():
    with pytest.raises(ValueError, match="scale"):
        Target(1.0, "log")
    with pytest.raises(ValueError, match="max_steps"):
        Scale(STEPS)
    with pytest.raises(ValueError, match="tasks"):
        Scale(PERCENT)


@pytest.mark.parametrize(
    ("claim", "expected"),
    [
        ({"kind": "approx_mean", "value": 650.0}, Target(650.0, STEPS)),
        ({"kind": "mean", "value": 560.63}, Target(560.63, STEPS)),
        ({"kind": "all_timeouts"}, Target(100.0, PERCENT)),  # every task at 2000: 100% timeouts
        ({"kind": "all_timeouts", "phase": "test"}, Target(100.0, PERCENT, phase="test")),
        ({"kind": "p_below", "value": 0.011}, Target(0.011, P_VALUE)),
        ({"kind": "mean_below", "value": 1000.0}, None),  # a bound
        ({"kind": "mostly_timeouts"}, None),  # a shape
    ],
)
def test_what_a_claims_prediction_compares_with(claim, expected):
    from neuroarm.studies.common.comparison import claim_target

    assert claim_target(claim) == expected


def test_every_published_claim_of_a_value_has_its_target():
    from neuroarm.studies.common.comparison import claim_target
    from neuroarm.studies.common.experiments import published

    targets = {c["id"]: claim_target(c) for c in published()["claims"]}
    assert targets["fig5d_p"] == Target(0.011, P_VALUE)
    assert targets["fig5a_all_timeouts"] == Target(100.0, PERCENT)
    assert targets["fig5c_test_mean"] == Target(559.529)


def test_the_prediction_block_names_the_unpaired_cell_where_there_is_one():
    rows = pd.DataFrame(
        {"prediction_unpaired": [None, "not a plausible draw (2.0-12.0, n=10)", None]}
    )
    assert unpaired_clause(rows) == (
        " Fig 2's deficit from unpaired draws (targets apart): "
        "not a plausible draw (2.0-12.0, n=10)."
    )
    assert unpaired_clause(rows.iloc[[0, 2]]) == ""  # not run yet
    assert unpaired_clause(pd.DataFrame({"prediction": ["x"]})) == ""  # an older report


def test_what_a_quantity_can_be_by_its_scale():
    assert possible_range(STEPS, 2000) == (1.0, 2000.0)
    assert possible_range(PERCENT) == (0.0, 100.0)
    assert possible_range(RELATIVE) == (-math.inf, 100.0)
    assert possible_range(P_VALUE) == (0.0, 1.0)
    with pytest.raises(ValueError, match="steps need max_steps"):
        possible_range(STEPS)
    with pytest.raises(ValueError, match="none of"):
        possible_range("seconds")


def test_a_cell_says_what_the_interval_and_plausible_say():
    """The cell computes its interval once; its ends and its word are those of
    prediction_interval and plausible, computed apart, for draws either side."""
    rng = np.random.default_rng(3)
    judged = set()
    for _ in range(100):
        centre = rng.uniform(300, 1200)
        values = list(rng.normal(centre, 60, size=int(rng.integers(3, 8))))
        published = float(rng.uniform(centre - 300, centre + 300))
        interval = prediction_interval(values, STEPS_2000)
        word = PLAUSIBLE if plausible(values, published, STEPS_2000) else NOT_PLAUSIBLE
        shown = f"({interval.low:.1f}-{interval.high:.1f}, n={len(values)})"
        cell = prediction_cell(values, Target(published), STEPS_2000)
        if cell.startswith(UNINFORMATIVE):
            continue
        assert cell == f"{word} {shown}"
        judged.add(word)
    assert judged == {PLAUSIBLE, NOT_PLAUSIBLE}


def test_a_p_moves_back_without_overflow():
    """log10(p/(1-p)) back to p: 1/(1 + 10^-y) by hand where it is finite, 0 and 1 at
    the far ends, and no overflow warning there."""
    import warnings

    scale = Scale(P_VALUE)
    for y in (-300.0, -5.0, -1.0, 0.0, 2.0, 300.0):
        assert scale.back(y) == pytest.approx(1 / (1 + 10.0 ** (-y)), rel=1e-12, abs=1e-300)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert scale.back(-400.0) == 0.0 and scale.back(400.0) == 1.0
