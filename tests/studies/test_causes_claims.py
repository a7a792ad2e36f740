"""The cause column and the default reading's decision (causes_rule.md), each case worked
by hand on stand-in comparison rows."""

from types import SimpleNamespace

import pandas as pd
import pytest

from neuroarm.studies.causes import claims as c
from neuroarm.studies.causes import judge as j
from neuroarm.studies.causes import measure as m
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.stats import TInterval
from neuroarm.studies.distance.measure import Law


@pytest.mark.parametrize(
    "row_id, causes",
    [
        ("table1_6_mean_test", ("H1", "H2", "H3")),
        ("table1_4_train_ci", ("H1", "H2", "H3")),
        ("table1_9_p_value", ()),
        ("fig5c_test_mean", ("H1", "H2", "H3")),
        ("fig5d_p", ()),
        ("speedup_5_6_9_5", ("H1", "H3")),
        ("fewer_tasks_2500", ("H4", "side test")),
        ("lr_1e-3_steps", ("H5", "H2")),
        ("lr_1e-5_timeouts", ("H5", "H2")),
        ("fig5b_test_timeouts", ()),
        ("lr_5e-5_under_1000", ()),
    ],
)
def test_the_causes_the_rules_table_names(row_id, causes):
    assert c.claim_causes(row_id) == causes


@pytest.mark.parametrize(
    "row_id, sources",
    [
        ("table1_6_mean_test", ("table1_6_mean_test",)),
        ("table1_4_mean_test", ("table1_6_mean_test", "table1_9_mean_test")),
        ("speedup_5_6_9_5", ("speedup_5_6_9_6", "speedup_5_6_9_9")),
        ("fig5c_test_mean", ("fig5d_test_mean",)),
        ("lr_1e-3_steps", ("lr_1e-3_steps",)),
    ],
)
def test_a_row_the_study_did_not_run_takes_its_kinds_effect(row_id, sources):
    assert c.measured_on(row_id) == sources


@pytest.mark.parametrize(
    "text, value", [("757.324", 757.324), ("743.93-770.68", 757.305), ("~15", 15.0),
                    ("10-15", 12.5), ("< 1000", 1000.0), ("", float("nan")),
                    ("-2.5", -2.5), ("-3.0--1.0", -2.0)],
)  # fmt: skip
def test_numbers_of_the_comparisons_cells(text, value):
    assert c.number(text) == pytest.approx(value, nan_ok=True)


def row(row_id="table1_6_mean_test", ours="500.0", published="800", verdict=v.NOT_REPRODUCED,
        quantity="mean test [steps]"):  # fmt: skip
    return SimpleNamespace(id=row_id, ours=ours, published=published, verdict=verdict,
                           quantity=quantity)  # fmt: skip


def hypothesis(name, verdict):
    interval = TInterval(1.0, 0.9, 1.1, 36)
    return j.Hypothesis(name, [j.Group({}, interval, verdict)], verdict)


CAUSES = ("H1", "H2", "H3", "H4", "H5")


def evidence(values, verdicts=None, hypotheses=None, side_test=None, runs=m.EXPECTED_RUNS):
    """Evidence whose comparison rows are given: reading -> row id -> ours."""
    found = c.Evidence(
        runs=pd.DataFrame(index=range(runs)),
        hypotheses=hypotheses or {h: hypothesis(h, j.CONFIRMED) for h in CAUSES},
        laws={"joint_range": Law(40.0, 2000.0, (0, 0), (0, 0), 1)},
        side_test=side_test,
        settings=None,
    )  # fmt: skip
    rows = {}
    for reading in {r for pair in c.CONTRASTS.values() for r in pair}:
        rows[reading] = {
            rid: SimpleNamespace(id=rid, ours=str(value),
                                 verdict=(verdicts or {}).get((reading, rid), v.NOT_REPRODUCED))
            for rid, value in values.get(reading, {}).items()
        }  # fmt: skip
    found.__dict__["_rows"] = rows
    return found


def test_a_confirmed_cause_that_moves_our_value_towards_the_paper_explains_it():
    # reference/mid = 700/500 = x1.4: ours 500 -> 700, nearer 800; H2's x0.8 moves away
    values = {c.DEFAULT: {"table1_6_mean_test": 500.0},
              c.REFERENCE: {"table1_6_mean_test": 700.0},
              c.CONTRASTS["H2"][1]: {"table1_6_mean_test": 400.0}}  # fmt: skip
    cell = c.cause_cell(row(), evidence(values))
    assert cell.startswith("explained by H1.")
    assert "H1 confirmed: reference x1.40, towards the paper" in cell
    assert "H2 confirmed: calibrate x0.80, away from the paper" in cell
    assert "H3 confirmed, effect not measured" in cell
    # d* = (800 - 40) / 2000
    assert "implies a mean reach of 0.380 m" in cell


def test_an_overshoot_past_twice_the_gap_is_not_towards():
    # ours 500, paper 800: x2.21 gives 1105, 305 away against 300: not nearer
    values = {c.DEFAULT: {"table1_6_mean_test": 100.0}, c.REFERENCE: {"table1_6_mean_test": 221.0}}
    assert c.cause_cell(row(), evidence(values)).startswith(c.NONE_EXPLAINS)
    values[c.REFERENCE]["table1_6_mean_test"] = 219.0  # x2.19: 1095, 295 away: nearer
    assert c.cause_cell(row(), evidence(values)).startswith("explained by H1")


def test_an_unconfirmed_cause_explains_nothing_even_towards_the_paper():
    values = {c.DEFAULT: {"table1_6_mean_test": 500.0}, c.REFERENCE: {"table1_6_mean_test": 700.0}}
    hypotheses = {h: hypothesis(h, j.INCONCLUSIVE) for h in CAUSES}
    cell = c.cause_cell(row(), evidence(values, hypotheses=hypotheses))
    assert cell.startswith(c.NONE_EXPLAINS) and "H1 inconclusive: reference x1.40, towards" in cell


def test_a_percentage_moves_by_its_difference():
    speed = row("speedup_5_6_9_6", ours="2.0", published="~15",
                quantity="speed-up test vs training [%], 6 targets")  # fmt: skip
    values = {c.DEFAULT: {"speedup_5_6_9_6": 1.0}, c.REFERENCE: {"speedup_5_6_9_6": 6.0}}
    cell = c.cause_cell(speed, evidence(values))
    assert "H1 confirmed: reference +5.0 points, towards the paper" in cell
    assert "implies" not in cell  # no reach for a percentage


def test_reproduced_none_tested_and_unfinished():
    assert c.cause_cell(row(verdict=v.REPRODUCED), evidence({})) == ""
    assert c.cause_cell(row("fig5b_test_timeouts"), evidence({})) == "none tested"
    assert c.cause_cell(row(), evidence({}, runs=10)) == (
        f"causes study not finished (10 of {m.EXPECTED_RUNS} runs)"
    )
    assert c.cause_cell(row(), None).startswith("causes study not finished (0 of")


def test_reproduced_under_the_reference_region_says_so():
    values = {c.DEFAULT: {"table1_6_mean_test": 500.0}, c.REFERENCE: {"table1_6_mean_test": 790.0}}
    verdicts = {(c.REFERENCE, "table1_6_mean_test"): v.REPRODUCED}
    cell = c.cause_cell(row(), evidence(values, verdicts))
    assert cell.startswith("explained by H1; reproduced under the reference region.")


def test_fig2s_deficit_by_h4_and_the_side_test():
    deficit = row("fewer_tasks_2500", ours="0.1", published="10-15",
                  quantity="fewer tasks completed, 2500 vs 5000 neurons [%]")  # fmt: skip
    from neuroarm.studies.pes_scaling import measure as pes

    cell = c.cause_cell(deficit, evidence({}, side_test=(pes.SUPPORTS, 11.0, 0.2)))
    assert cell.startswith("explained by side test.")
    assert "H4 confirmed (1.00 [0.90, 1.10] (n = 36); a null effect moves nothing)" in cell
    cell = c.cause_cell(deficit, evidence({}, side_test=(pes.DIRECTION_ONLY, 3.0, 0.2)))
    assert cell.startswith(c.NONE_EXPLAINS) and "direction only (deficit 3.0%" in cell


def scores(best, others):
    readings = [c.DEFAULT, c.REFERENCE, ("spec", "joint_range", m.FIRST_TOUCH)]
    values = [best, *others]
    return pd.DataFrame([dict(zip(j.READING, r, strict=True), score=s)
                         for r, s in zip(readings, values, strict=True)])  # fmt: skip


@pytest.mark.parametrize(
    "best, others, expected",
    [
        (3, (5, 4), "reference / joint_range / first touch replaces best_fit"),
        (3, (4, 4), "best_fit stays the default (its score 3; no reading scores 5 or more)"),
        (3, (5, 5), "best_fit stays the default: 2 readings tie at 5"),
        (3, (2, 6), "spec / joint_range / first touch replaces best_fit"),
    ],
)
def test_the_default_readings_decision_at_its_threshold(best, others, expected):
    assert c.decision(scores(best, others), finished=True).startswith(expected)


def test_no_decision_before_every_run_is_in():
    assert c.decision(scores(3, (9, 0)), finished=False).startswith("not decided yet")
