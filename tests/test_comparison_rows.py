"""The rows the comparison report and the readings study judge: their ids, labels and
prediction targets, against hand-written lists (mutmut found them unpinned)."""

from pathlib import Path

from test_completion_deficit import InMemory, table

from neuroarm.analysis import verdicts as v
from neuroarm.analysis.comparison import Comparison
from neuroarm.analysis.prediction import MIN_SEEDS
from neuroarm.analysis.readings import holdout_ids
from neuroarm.analysis.study import published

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
