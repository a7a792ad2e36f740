"""The prediction-interval column (prediction_rule.md), by hand."""

import math

import pandas as pd
import pytest
from scipy import stats

from neuroarm.studies.prediction.blocks import unpaired_clause
from neuroarm.studies.prediction.measure import Target, prediction_cell, prediction_interval


def test_the_interval_by_hand():
    values = [700.0, 800.0, 900.0, 1000.0]
    mean, sd, n = 850.0, math.sqrt(50000 / 3), 4
    half = stats.t.ppf(0.975, 3) * sd * math.sqrt(1 + 1 / n)
    got = prediction_interval(values)
    assert (got.value, got.low, got.high) == pytest.approx((mean, mean - half, mean + half))


@pytest.mark.parametrize(
    ("published", "where"),
    [(850.0, "inside"), (850.0 + 700.0, "outside"), (850.0 - 700.0, "outside")],
)
def test_inside_or_outside(published, where):
    # sd = 100 * sqrt(5/3), half-width = t(0.975, 3) * sd * sqrt(1.25) ~ 459
    assert prediction_cell([700.0, 800.0, 900.0, 1000.0], Target(published)).startswith(where)


def test_just_inside_and_just_outside_the_bound():
    values = [700.0, 800.0, 900.0, 1000.0]
    high = prediction_interval(values).high
    assert prediction_cell(values, Target(high - 1e-6)).startswith("inside")
    assert prediction_cell(values, Target(high + 1e-6)).startswith("outside")


def test_fewer_than_three_seeds_give_no_interval():
    assert prediction_cell([700.0, 800.0], Target(750.0)) == "n < 3"


def test_a_p_value_is_compared_on_log10():
    ps = [0.001, 0.01, 0.1]  # log10: -3, -2, -1
    cell = prediction_cell(ps, Target(0.011, log=True))
    assert cell.startswith("inside") and "n=3" in cell


def test_a_p_class_counts_the_seeds_on_its_side():
    assert (
        prediction_cell([0.01, 0.2, 0.04], Target(p_class="<0.05"))
        == "2 of 3 on the published side"
    )
    assert (
        prediction_cell([0.01, 0.2, 0.05], Target(p_class=">0.05"))
        == "2 of 3 on the published side"
    )


def test_a_bound_has_no_prediction():
    assert prediction_cell([1.0, 2.0, 3.0], None) == ""


@pytest.mark.parametrize(
    ("claim", "expected"),
    [
        ({"kind": "approx_mean", "value": 650.0}, Target(650.0)),
        ({"kind": "mean", "value": 560.63}, Target(560.63)),
        ({"kind": "all_timeouts"}, Target(100.0)),  # every task at 2000: 100% timeouts
        ({"kind": "p_below", "value": 0.011}, Target(0.011, log=True)),
        ({"kind": "mean_below", "value": 1000.0}, None),  # a bound
        ({"kind": "mostly_timeouts"}, None),  # a shape
    ],
)
def test_what_a_claims_prediction_compares_with(claim, expected):
    from neuroarm.studies.paper.comparison import claim_target

    assert claim_target(claim) == expected


def test_every_published_claim_of_a_value_has_its_target():
    from neuroarm.studies.common.experiments import published
    from neuroarm.studies.paper.comparison import claim_target

    targets = {c["id"]: claim_target(c) for c in published()["claims"]}
    assert targets["fig5d_p"] == Target(0.011, log=True)
    assert targets["fig5a_all_timeouts"] == Target(100.0)
    assert targets["fig5c_test_mean"] == Target(559.529)


def test_the_prediction_block_names_the_unpaired_cell_where_there_is_one():
    rows = pd.DataFrame({"prediction_unpaired": [None, "outside (2.0-12.0, n=10)", None]})
    assert unpaired_clause(rows) == (
        " Fig 2's deficit from unpaired draws (targets apart): outside (2.0-12.0, n=10)."
    )
    assert unpaired_clause(rows.iloc[[0, 2]]) == ""  # not run yet
    assert unpaired_clause(pd.DataFrame({"prediction": ["x"]})) == ""  # an older report
