"""The rows the comparison report and the readings study judge: their ids, labels and
prediction targets, against hand-written lists (mutmut found them unpinned)."""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from test_completion_deficit import InMemory, table

from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.claim_sets import holdout_ids
from neuroarm.studies.common.comparison import Comparison, Row
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.prediction import (
    MIN_SEEDS,
    NOT_PLAUSIBLE,
    PLAUSIBLE,
    UNINFORMATIVE,
)
from neuroarm.studies.common.reading_names import spec_reading
from neuroarm.studies.readings.holdout import holdout_rows
from neuroarm.studies.readings.measure import Reading, fit_claims, judge
from neuroarm.task.schedule import TEST, TRAIN

# readings_holdout_rule.md: Table 1's mean test, mean training, test CI, training CI and p
# at 5 and at 9 targets, the ~15% speed-up at 5 and at 9, and Fig 2's completion deficit
HOLDOUT_5_9 = {
    "table1_5_mean_test", "table1_5_mean_train", "table1_5_test_ci", "table1_5_train_ci",
    "table1_5_p_value", "table1_9_mean_test", "table1_9_mean_train", "table1_9_test_ci",
    "table1_9_train_ci", "table1_9_p_value", "speedup_5_6_9_5", "speedup_5_6_9_9",
    "fewer_tasks_2500",
}  # fmt: skip


def test_the_hold_outs_thirteen_numbers_are_the_rules_and_the_reports_rows():
    assert holdout_ids((5, 9)) == HOLDOUT_5_9
    rows = Comparison({}, published(), n_resamples=9, seed=0).rows()
    assert HOLDOUT_5_9 <= {row.id for row in rows}, "each is a row of comparison.md"
    assert holdout_ids((4,)) == {
        "table1_4_mean_test", "table1_4_mean_train", "table1_4_test_ci", "table1_4_train_ci",
        "table1_4_p_value", "speedup_5_6_9_4", "fewer_tasks_2500",
    }  # fmt: skip


def speedup_claim() -> dict:
    (claim,) = [c for c in published()["claims"] if c["id"] == "speedup_5_6_9"]
    return claim


def test_the_speedup_row_names_its_claim_and_target_count():
    row = Comparison({}, published(), n_resamples=9, seed=0).speedup_row(speedup_claim(), 9)
    assert (row.id, row.where, row.published) == (
        "speedup_5_6_9_9",
        "text on Fig 4 / Table 1",
        "~15",
    )
    assert row.quantity == "speed-up test vs training [%], 9 targets"
    assert row.verdict == v.NOT_RUN


def test_the_speedup_rows_prediction_is_judged_against_the_published_15():
    """Two seeds are fewer than a prediction interval needs: the cell says so, which it
    does only when the row has a target (a row without one leaves the cell empty)."""
    runs = {seed: Path(".") for seed in (0, 1)}
    frames = {0: table(60, 64), 1: table(50, 64)}
    condition = InMemory(5, "paper", runs, dict.fromkeys(runs, "complete"), frames)
    study = {"fig4_target_count": {5: condition}}
    row = Comparison(study, published(), n_resamples=9, seed=0).speedup_row(speedup_claim(), 5)
    assert row.seeds.startswith("0/2 reproduced")
    assert row.prediction == f"n < {MIN_SEEDS}"
    assert MIN_SEEDS > 2


def test_every_published_claim_is_a_row_in_the_files_order():
    """published.yaml's 11 claims; the speed-up at each of its three target counts."""
    ids = [row.id for row in Comparison({}, published(), n_resamples=9, seed=0).claim_rows()]
    assert ids == [
        "speedup_5_6_9_5", "speedup_5_6_9_6", "speedup_5_6_9_9", "fewer_tasks_2500",
        "lr_1e-3_steps", "lr_1e-5_timeouts", "lr_5e-5_under_1000", "fig5a_all_timeouts",
        "fig5b_test_timeouts", "fig5d_train_mean", "fig5d_test_mean", "fig5d_p",
        "fig5c_test_mean",
    ]  # fmt: skip


def test_no_claims_rows_are_lost_whatever_the_files_order():
    """The speed-up's three rows after the other claims: every claim still has its row."""
    reordered = {**published(), "claims": published()["claims"][::-1]}
    ids = [row.id for row in Comparison({}, reordered, n_resamples=9, seed=0).claim_rows()]
    assert ids == [
        "fig5c_test_mean", "fig5d_p", "fig5d_test_mean", "fig5d_train_mean",
        "fig5b_test_timeouts", "fig5a_all_timeouts", "lr_5e-5_under_1000",
        "lr_1e-5_timeouts", "lr_1e-3_steps", "fewer_tasks_2500",
        "speedup_5_6_9_5", "speedup_5_6_9_6", "speedup_5_6_9_9",
    ]  # fmt: skip


def phases(train: list[float], test: list[float]) -> pd.DataFrame:
    steps = [*train, *test]
    return pd.DataFrame(
        {
            "phase": [TRAIN] * len(train) + [TEST] * len(test),
            "steps": steps,
            "reached": [s < 2000 for s in steps],
            "diverged": False,
        }
    )


def table1_at(n_targets: int) -> dict[str, object]:
    """Table 1's five rows at ``n_targets`` for two identical seeds: training 800 and
    1000 steps in turn (mean 900), test 500 and 700 (mean 600), 20 tasks each."""
    frame = phases([800.0, 1000.0] * 10, [500.0, 700.0] * 10)
    runs = {seed: Path(".") for seed in (0, 1)}
    condition = InMemory(n_targets, "paper", runs, dict.fromkeys(runs, "complete"),
                         {0: frame, 1: frame})  # fmt: skip
    comparison = Comparison({"fig4_target_count": {n_targets: condition}}, published(), 99, 0)
    return {
        row.id: row for row in comparison.table1_rows() if row.id.startswith(f"table1_{n_targets}_")
    }


def test_table1s_rows_judge_each_phase_by_its_own_tasks():
    """At 5 targets the paper has test 1207.44 < training 1390.44. Ours: test 600, training
    900, both more than 15% off, the test phase faster as in the paper: direction only.
    The CIs' centres are as far off: not reproduced. Welch's p of the two phases is far
    below 0.05 (t = 300 / sqrt(2 * 10526.3 / 20) = 9.2), the paper's class."""
    rows = table1_at(5)
    assert [rows[f"table1_5_{k}"].ours for k in ("mean_test", "mean_train")] == ["600.0", "900.0"]
    assert rows["table1_5_mean_test"].verdict == v.DIRECTION
    assert rows["table1_5_mean_train"].verdict == v.DIRECTION
    assert (rows["table1_5_test_ci"].ours, rows["table1_5_test_ci"].verdict) == (
        "600.0",
        v.NOT_REPRODUCED,
    )
    assert (rows["table1_5_train_ci"].ours, rows["table1_5_train_ci"].verdict) == (
        "900.0",
        v.NOT_REPRODUCED,
    )
    assert float(rows["table1_5_p_value"].ours) < 1e-6
    assert rows["table1_5_p_value"].verdict == v.REPRODUCED
    assert rows["table1_5_p_value"].ci == "", "a p has no interval"
    for key in ("mean_test", "mean_train", "test_ci", "train_ci"):
        assert rows[f"table1_5_{key}"].prediction == f"n < {MIN_SEEDS}", key
    assert rows["table1_5_p_value"].prediction == "2 of 2 on the published side"


def test_table1s_direction_follows_the_papers_sign_of_test_minus_training():
    """At 4 targets the paper's test phase is the slower (757.3 against 714.1); ours is the
    faster, and both means are more than 15% off: not reproduced, not direction only."""
    rows = table1_at(4)
    assert rows["table1_4_mean_test"].verdict == v.NOT_REPRODUCED
    assert rows["table1_4_mean_train"].verdict == v.NOT_REPRODUCED
    assert rows["table1_4_p_value"].verdict == v.NOT_REPRODUCED, "the paper has p > 0.05"


def test_only_the_flagged_training_ci_says_it_is_kept_as_printed():
    rows = table1_at(6)
    assert rows["table1_6_train_ci"].published == "854.61-853.07 (as printed; flagged)"
    assert rows["table1_6_test_ci"].published == "764.12-791.15"
    assert table1_at(5)["table1_5_train_ci"].published == "1367.86-1413.02"
    labels = {key: row.quantity for key, row in rows.items()}
    assert labels == {
        "table1_6_mean_test": "mean test [steps]",
        "table1_6_mean_train": "mean training [steps]",
        "table1_6_test_ci": "test 95% CI [steps]",
        "table1_6_train_ci": "training 95% CI [steps]",
        "table1_6_p_value": "t-test p",
    }


def reading_with(condition: str, test_steps: dict[int, float]) -> Reading:
    """One reading whose ``condition`` has a run per seed: 20 training tasks at 800 steps,
    20 test tasks at the seed's ``test_steps``."""
    frames = {seed: phases([800.0] * 20, [steps] * 20) for seed, steps in test_steps.items()}
    runs = {seed: Path(".") for seed in frames}
    runs_of = InMemory(condition, "paper", runs, dict.fromkeys(runs, "complete"), frames)
    return Reading("a reading", {}, "readings_confirm", "paper", {condition: runs_of}, [])


def test_the_readings_rules_score_the_pooled_verdict_without_the_seeds_rule():
    """readings_rule.md and readings_holdout_rule.md were committed scoring the pooled
    verdict alone. Seed 0's test mean is inside the margin, seed 1's is not, the pooled
    mean is inside: `reproduced` for the readings study, `seeds disagree` in the report."""
    # Table 1 at 5 targets: published test mean 1207.44, +-15% is 1026.3-1388.6
    reading = reading_with("table1_t5", {0: 1200.0, 1: 900.0})  # pooled 1050
    rows = {r.id: r for r in holdout_rows(reading, published(), (5,), n_resamples=9, seed=0)}
    assert rows["table1_5_mean_test"].verdict == v.REPRODUCED
    report = Comparison(reading.study(), published(), n_resamples=9, seed=0).table1_rows()
    assert {r.id: r for r in report}["table1_5_mean_test"].verdict == v.SEEDS_DISAGREE
    # Fig 5 D's test mean 650.85, +-15% is 553.2-748.5
    reading = reading_with("fig3d_lr5e-5", {0: 650.0, 1: 500.0})  # pooled 575
    claims = fit_claims(published(), ["fig5d_test_mean"])
    row = judge(reading, claims, {"published": published(), "n_resamples": 9, "seed": 0})
    assert row["fig5d_test_mean: verdict"] == v.REPRODUCED
    assert (row["score"], row["seeds"]) == (1, 2)


def test_the_spec_readings_name_carries_a_map_other_than_the_references():
    """The names the reports use (learning.md's key: `gravity x4 / spec / map tfww`)."""
    assert spec_reading("sct") == spec_reading() == "gravity x4 / spec"
    assert spec_reading("tfww") == "gravity x4 / spec / map tfww"


def test_each_single_condition_claims_quantity_and_published_text():
    """The report's "quantity" and "published" columns of every single-condition claim,
    written out by hand from published.yaml (mutmut found the labels unpinned)."""
    comparison = Comparison({}, published(), n_resamples=9, seed=0)
    claims = {c["id"]: c for c in published()["claims"]}
    found = {cid: comparison.claim_rule(claims[cid])[:2] for cid in (
        "lr_1e-3_steps", "lr_1e-5_timeouts", "lr_5e-5_under_1000", "fig5a_all_timeouts",
        "fig5b_test_timeouts", "fig5d_train_mean", "fig5d_test_mean", "fig5d_p",
        "fig5c_test_mean",
    )}  # fmt: skip
    assert found == {
        "lr_1e-3_steps": ("mean steps per task", "~1400.0"),
        "lr_1e-5_timeouts": ("timeouts [%]", "not completed, peak at 2000"),
        "lr_5e-5_under_1000": ("mean steps per task", "< 1000.0"),
        "fig5a_all_timeouts": ("timeouts [%]", "every task at 2000"),
        "fig5b_test_timeouts": ("timeouts [%] (test)", "every task at 2000"),
        "fig5d_train_mean": ("mean train [steps]", "560.63"),
        "fig5d_test_mean": ("mean test [steps]", "650.85"),
        "fig5d_p": ("t-test p", "0.011"),
        "fig5c_test_mean": ("mean test [steps]", "559.529"),
    }


def test_the_under_1000_rows_interval_is_the_same_on_every_build():
    """Its bootstrap CI is drawn from the comparison's seed: two builds on the same
    tasks print the same interval, a build with another seed another one."""
    rng = np.random.default_rng(3)
    runs = {seed: Path(".") for seed in (0, 1, 2)}
    frames = {s: phases(list(rng.integers(300, 2000, 60)), list(rng.integers(300, 1500, 40)))
              for s in runs}  # fmt: skip
    condition = InMemory(5e-5, "paper", runs, dict.fromkeys(runs, "complete"), frames)
    claim = next(c for c in published()["claims"] if c["id"] == "lr_5e-5_under_1000")

    def interval(seed: int) -> str:
        comparison = Comparison({"fig3_learning_rate": {5e-5: condition}}, published(), 99, seed)
        return comparison.claim_row(claim, "fig3_learning_rate", 5e-5).ci

    assert interval(0) == interval(0)
    assert interval(0) != interval(1)
    row = Comparison({"fig3_learning_rate": {5e-5: condition}}, published(), 99, 0).claim_row(
        claim, "fig3_learning_rate", 5e-5
    )
    assert (row.id, row.where, row.quantity, row.published) == (
        "lr_5e-5_under_1000", "text on Fig 3", "mean steps per task", "< 1000.0",
    )  # fmt: skip
    assert row.prediction == ""  # a bound has no prediction target (prediction_rule.md)
    # about 1400 steps has one: three seeds make its prediction interval
    about = next(c for c in published()["claims"] if c["id"] == "lr_1e-3_steps")
    row = Comparison({"fig3_learning_rate": {1e-3: condition}}, published(), 99, 0).claim_row(
        about, "fig3_learning_rate", 1e-3
    )
    assert MIN_SEEDS <= 3
    assert row.prediction.startswith((PLAUSIBLE, NOT_PLAUSIBLE, UNINFORMATIVE)), row.prediction


def test_the_tie_break_logs_every_positive_mean_and_leaves_out_the_others():
    """|log(0.5 / 650.85)| = 7.1716 for a (never seen) mean of half a step: any mean
    above 0 enters the tie-break; a negative one cannot be logged and is left out."""
    claims = fit_claims(published(), ["fig5d_test_mean"])
    args = {"published": published(), "n_resamples": 9, "seed": 0}
    half = judge(reading_with("fig3d_lr5e-5", {0: 0.5}), claims, args)
    assert half["tie-break"] == pytest.approx(abs(math.log(0.5 / 650.85)))
    negative = judge(reading_with("fig3d_lr5e-5", {0: -5.0}), claims, args)
    assert negative["tie-break"] == math.inf


def test_a_timeouts_claim_judges_its_own_phase_and_an_unknown_kind_is_named():
    """60 training tasks at 2000 steps, 40 test tasks at 300: "peak at 2000" holds for the
    tasks pooled (60% time out, the mode at 2000), not for the test phase (none do)."""
    comparison = Comparison({}, published(), n_resamples=9, seed=0)
    steps = [2000.0] * 60 + [300.0] * 40
    tasks = pd.DataFrame({"phase": [TRAIN] * 60 + [TEST] * 40, "steps": steps, "reached": True})
    measured = v.Measured(tasks, None, 2000)
    pooled = comparison.claim_rule({"kind": "mostly_timeouts"})[2]
    test_only = comparison.claim_rule({"kind": "mostly_timeouts", "phase": TEST})[2]
    assert pooled(measured).verdict == v.REPRODUCED
    assert test_only(measured).verdict == v.NOT_REPRODUCED
    with pytest.raises(ValueError, match=r"published\.yaml: unknown claim kind 'nope'"):
        comparison.claim_rule({"kind": "nope"})


def test_the_holdout_table_has_a_column_pair_per_stage_3_reading_with_holdout_runs():
    """Stage 3 readings with a hold-out condition only, in order, however the others are
    placed; the report's margin (10% here: 1352 steps is 12% above Table 1's 1207.44, a
    reproduction at the default 15% only); a CI beside a number only where it has one."""
    from dataclasses import replace
    from types import SimpleNamespace

    from neuroarm.studies.readings.holdout import holdout_frame

    first = replace(reading_with("table1_t5", {0: 1352.0}), name="first")
    screen = replace(first, name="screen", stage="readings_screen")
    elsewhere = replace(reading_with("fig3d_lr5e-5", {0: 650.0}), name="elsewhere")
    second = replace(reading_with("table1_t5", {0: 1200.0}), name="second")
    settings = SimpleNamespace(
        readings=SimpleNamespace(holdout_targets=(5,)), n_resamples=9, seed=0, margin=0.10
    )
    table = holdout_frame([screen, first, elsewhere, second], settings).set_index("number")
    assert list(table.columns) == ["published", "first", "first: verdict", "second",
                                   "second: verdict"]  # fmt: skip
    mean_test = table.loc["Table 1, 5 targets: mean test [steps]"]
    assert (mean_test["first: verdict"], mean_test["second: verdict"]) == (
        v.NOT_REPRODUCED,
        v.REPRODUCED,
    )
    assert mean_test["first"].startswith("1352.0 [CI ")
    # every task of a phase takes the same steps: no spread, no test, and no CI to show
    assert table.loc["Table 1, 5 targets: t-test p", "first"] == "nan"
    assert holdout_frame([screen, elsewhere], settings).empty


def test_a_rows_text_worked_by_hand():
    """Two seeds, 20 training tasks at 800 steps each and 20 test tasks at 500 (seed 0)
    or 700 (seed 1). Against a published test mean of 550 (margin 15%): pooled 600.00
    (+9.1%, inside), seed 0 500.00 (-9.1%, inside), seed 1 700.00 (+27%, outside), so one
    of two seeds: seeds disagree; their spread 600.00 ± 141.42. 550 lies 3 standard
    errors (100 / sqrt 40) below 600: outside our CI. "~600 steps per task" pools every
    task: 700.00 (+16.7%), seeds 650.00 (+8.3%) and 750.00 (+25%), and shows no CI. A
    one-seed condition has no seeds column, a diverged one names where instead of a
    number, and a diverged seed beside a finished one gives the seeds' verdicts but no
    spread (one value)."""
    runs = {0: Path("."), 1: Path(".")}

    def record(test_steps: float) -> pd.DataFrame:  # int steps and task numbers, as stored
        frame = phases([800.0] * 20, [test_steps] * 20).assign(task=range(40))
        return frame.astype({"steps": int})

    frames = {0: record(500.0), 1: record(700.0)}
    two = InMemory(1, "paper", runs, dict.fromkeys(runs, "complete"), frames)
    broken = record(500.0)
    broken.loc[3, ["steps", "diverged"]] = (37, True)
    diverged = InMemory(2, "quick", {0: Path(".")}, {0: "complete"}, {0: broken})
    single = InMemory(3, "quick", {0: Path(".")}, {0: "complete"}, {0: frames[0]})
    mixed = InMemory(4, "paper", runs, dict.fromkeys(runs, "complete"), {0: broken, 1: frames[1]})
    study = {"e": {1: two, 2: diverged, 3: single, 4: mixed}}
    comparison = Comparison(study, published(), n_resamples=99, seed=0)

    def row(value, quantity, rule, digits=2):
        return comparison.evaluate(Row("x", "w", quantity, "p"), "e", value, rule, digits)

    mean = row(1, "mean test [steps]", v.mean_rule(TEST, 550.0, None, 0.15))
    assert (mean.ours, mean.in_ci, mean.verdict, mean.profile) == (
        "600.00", "no", v.SEEDS_DISAGREE, "paper"
    )  # fmt: skip
    assert mean.seeds == "1/2 reproduced; s0: reproduced (500.00), s1: not reproduced (700.00)"
    assert mean.spread == "600.00 ± 141.42"
    every = row(1, "mean steps per task", v.approx_mean_rule(600.0, 0.15))
    assert (every.ours, every.ci, every.in_ci, every.verdict) == (
        "700.00", "", "", v.NOT_REPRODUCED
    )  # fmt: skip
    assert every.seeds == "1/2 reproduced; s0: reproduced (650.00), s1: not reproduced (750.00)"
    one = row(3, "mean test [steps]", v.mean_rule(TEST, 550.0, None, 0.15), digits=1)
    assert (one.ours, one.seeds, one.spread, one.profile) == ("500.0", "", "", "quick")
    broke = row(2, "mean test [steps]", v.mean_rule(TEST, 550.0, None, 0.15))
    assert (broke.ours, broke.verdict) == (f"{TRAIN} task 3, step 37 (1 diverged)", v.DIVERGED)
    # a diverged seed shows its verdict alone, and one seed left has no spread
    part = row(4, "mean test [steps]", v.mean_rule(TEST, 550.0, None, 0.15))
    assert (part.ours, part.verdict) == (f"{TRAIN} task 3, step 37 (1 diverged)", v.DIVERGED)
    assert part.seeds == "0/2 reproduced; s0: diverged, s1: not reproduced (700.00)"
    assert part.spread == ""


def test_a_p_rows_seeds_show_p_to_three_significant_digits():
    """Seed 0: 20 training tasks at 800, 820, ... and 20 test tasks at 500, 520, ...: Welch's
    t = 300 / sqrt(2 s^2 / 20) with s^2 = 100 * 20/19, df = 38, p by its formula; seed 1's
    test equals its training, t = 0, p = 1. Each seed's p is shown to 3 significant
    digits ("1", not "1.00"; seed 0's p is far below 0.005, not "0.00"); a condition
    without a stored profile shows an empty profile cell."""
    from scipy import stats as scipy_stats

    train = [800.0, 820.0] * 10
    runs = {0: Path("."), 1: Path(".")}
    frames = {0: phases(train, [500.0, 520.0] * 10), 1: phases(train, train)}
    condition = InMemory(1, None, runs, dict.fromkeys(runs, "complete"), frames)
    comparison = Comparison({"e": {1: condition}}, published(), n_resamples=99, seed=0)
    row = comparison.evaluate(Row("x", "w", "t-test p", "<0.05"), "e", 1, v.p_below_rule(), 2)
    variance = 100.0 * 20 / 19
    t = 300.0 / math.sqrt(2 * variance / 20)
    p0 = 2 * scipy_stats.t.sf(t, 38)
    assert 0 < p0 < 0.005
    assert row.seeds == f"1/2 reproduced; s0: reproduced ({p0:.3g}), s1: not reproduced (1)"
    assert row.profile == ""
