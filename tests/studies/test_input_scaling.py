"""The input-scaling rule's measures and thresholds, worked by hand
(src/neuroarm/studies/input_scaling/input_scaling_rule.md): the saturation label, a run's
step-weighted fraction, the equal-step measure of 2500 against 5000 neurons and its verdict, and the
paired verdict's thresholds."""

import math

import numpy as np
import pandas as pd
import pytest

from neuroarm.recording.saturation import (
    NOT_SATURATED,
    SATURATED,
    SATURATION_THRESHOLD,
    UNMEASURED,
    run_saturation,
    saturation_label,
    saturation_words,
)
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.input_scaling import measure as scaling


def test_the_rule_states_the_codes_thresholds():
    text = rule_text("input_scaling", "input_scaling_rule.md")
    assert SATURATION_THRESHOLD == 0.05 and "more than 0.05 of its steps (5%)" in text
    assert (scaling.SIZE_MATTERS_BELOW, scaling.SIZE_DOES_NOT_FROM) == (0.25, 0.5)
    assert "below 0.25 in every pair" in text and "at least 0.5 in any pair" in text
    assert "within 5 steps" in text and scaling.NEAR_STEPS == 5


@pytest.mark.parametrize(
    ("fraction", "label"),
    [(0.0, NOT_SATURATED), (0.0499, NOT_SATURATED), (0.05, NOT_SATURATED),
     (0.0501, SATURATED), (1.0, SATURATED), (math.nan, UNMEASURED), (None, UNMEASURED)],
)  # fmt: skip
def test_the_saturation_label_at_its_threshold(fraction, label):
    assert saturation_label(fraction) == label


def test_a_runs_fraction_is_weighted_by_its_tasks_steps():
    # 100 steps with 10% clipped and 300 with none: 10 of 400 steps = 0.025
    tasks = pd.DataFrame({"steps": [100, 300], "input_clipped_fraction": [0.1, 0.0],
                          "angle_clipped_fraction": [0.0, 0.2]})  # fmt: skip
    got = run_saturation(tasks)
    assert got["input_clipped_fraction"] == pytest.approx(0.025)
    assert got["angle_clipped_fraction"] == pytest.approx(60 / 400)
    assert got["label"] == NOT_SATURATED
    assert "input clipped on 2.5% of steps (angles 15.0%): not saturated" in saturation_words(got)


def test_a_table_without_the_columns_is_unmeasured():
    got = run_saturation(pd.DataFrame({"steps": [10]}))
    assert got == {"label": UNMEASURED} and saturation_words(got) == ""
    nan = pd.DataFrame({"steps": [10], "input_clipped_fraction": [np.nan],
                        "angle_clipped_fraction": [np.nan]})  # fmt: skip
    assert run_saturation(nan)["label"] == UNMEASURED


def _tasks(steps, reached):
    return pd.DataFrame({"steps": steps, "reached": reached})


def test_step_identity_leaves_out_the_tasks_both_timed_out():
    # tasks: both time out (left out), equal, 3 apart, 10 apart, one times out
    ours = _tasks([2000, 500, 400, 300, 2000], [False, True, True, True, False])
    theirs = _tasks([2000, 500, 403, 310, 900], [False, True, True, True, True])
    got = scaling.step_identity(ours, theirs, 2000)
    assert got["tasks"] == 4
    assert got["equal"] == pytest.approx(1 / 4)
    assert got["within"] == pytest.approx(2 / 4)


def test_step_identity_over_the_tasks_both_ran():
    got = scaling.step_identity(_tasks([5, 6, 7], [True] * 3), _tasks([5, 6], [True] * 2), 2000)
    assert got == {"tasks": 2, "equal": 1.0, "within": 1.0}


@pytest.mark.parametrize(
    ("fractions", "verdict"),
    [
        ([0.0, 0.1, 0.2499], scaling.SIZE_MATTERS),
        ([0.1, 0.25], scaling.SIZE_MIXED),  # at 0.25: not below it
        ([0.1, 0.4999], scaling.SIZE_MIXED),
        ([0.1, 0.5], scaling.SIZE_DOES_NOT),  # at 0.5: at least it
        ([0.8, 0.78, 0.61], scaling.SIZE_DOES_NOT),  # the calibrated records' seeds 1, 2, 9
        ([], scaling.SIZE_MIXED),
        ([math.nan], scaling.SIZE_MIXED),
    ],
)
def test_the_size_verdict_at_its_thresholds(fractions, verdict):
    assert scaling.size_verdict(fractions) == verdict


def test_the_paired_verdict_by_hand():
    # differences 0.10, 0.12, 0.14: mean 0.12, sd 0.02, t(0.975, 2) = 4.303: CI
    # 0.12 ± 4.303 * 0.02 / sqrt(3) = [0.0703, 0.1697]; excludes 0, |mean| >= 0.10
    frame = pd.DataFrame({f"{n}: diff": [0.10, 0.12, 0.14] for n in scaling.NUMBERS})
    frame["reading"], frame["condition"] = "best_fit", "default"
    got = scaling.judgements(frame)
    means = got[(got.scope == "all pairs") & (got.number == "test_mean")].iloc[0]
    assert means["low"] == pytest.approx(0.12 - 4.302653 * 0.02 / math.sqrt(3), abs=1e-6)
    assert means.verdict == scaling.MATTERS
    # reach rates in points: 0.12 points is below 5, so small but real
    reach = got[(got.scope == "all pairs") & (got.number == "test_reach")].iloc[0]
    assert reach.verdict == scaling.SMALL
    assert set(got.scope) == {"all pairs", "reading best_fit", "default"}


def test_a_single_pair_has_no_interval():
    frame = pd.DataFrame({f"{n}: diff": [0.5] for n in scaling.NUMBERS})
    frame["reading"], frame["condition"] = "spec", "lr 1e-3"
    got = scaling.judgements(frame)
    assert (got.verdict == scaling.NONE).all() and got["low"].isna().all()


def test_the_conditions_are_the_rules_five():
    cfg = {"n_neurons": 5000, "learning_rate": 5e-5, "n_targets": 3}
    assert scaling.condition_of(cfg, "fig2_ensemble_size") == "default"
    assert scaling.condition_of({**cfg, "n_neurons": 2500}, "fig2_ensemble_size") == "2500 neurons"
    assert scaling.condition_of({**cfg, "learning_rate": 1e-3}, "fig3_learning_rate") == "lr 1e-3"
    assert scaling.condition_of({**cfg, "n_targets": 9}, "fig4_target_count") == "9 targets"
    assert scaling.condition_of({**cfg, "n_targets": 6}, "fig4_target_count") is None
    assert scaling.condition_of({**cfg, "learning_rate": 1e-4}, "fig3_learning_rate") is None
    assert scaling.EXPECTED_RUNS == 30


def test_the_input_line_counts_each_scaling_and_saturation():
    from neuroarm.recording.saturation import input_line

    runs = [("calibrate", UNMEASURED)] * 3 + [("joint_range", NOT_SATURATED)] * 2
    runs += [("joint_range", SATURATED)]
    assert input_line(runs) == (
        "Input scaling of these runs: calibrate (fitted to a PD visit, then clipped), 3 runs "
        "(3 unmeasured); joint_range, 3 runs (1 input saturated, 2 not saturated).\n"
    )
    assert input_line([]) == ""


def test_the_block_reads_the_summary_make_figures_wrote(tmp_path):
    from neuroarm.studies.input_scaling import report

    assert report.block(tmp_path) == "The input-scaling comparison has no run yet.\n"
    (tmp_path / "paper_figures").mkdir()
    (tmp_path / "paper_figures" / report.SUMMARY).write_text("Over 30 complete pairs.\n")
    assert report.block(tmp_path) == "Over 30 complete pairs.\n"
