"""The PES-scaling side test: its deficit, budget count, checks and verdict thresholds,
each against a hand-worked value."""

import numpy as np
import pandas as pd
import pytest

from neuroarm.studies.common.stats import TInterval, t_interval
from neuroarm.studies.pes_scaling import measure as m
from tests.synthetic import stored_config, task_table


def test_the_deficit_is_the_share_of_the_larger_sizes_completions():
    # 0.90 against 0.96: 100 * 0.06 / 0.96 = 6.25
    assert m.deficit(0.90, 0.96) == pytest.approx(6.25)
    assert m.deficit(0.96, 0.96) == 0.0
    assert np.isnan(m.deficit(0.5, 0.0))


def test_the_budget_counts_reached_tasks_that_ended_within_it():
    tasks = pd.DataFrame({"steps": [100, 2000, 50, 30], "reached": [True, False, True, True]})
    # cumulative ends 100, 2100, 2150, 2180
    assert m.budget_reached(tasks, budget=2150) == 2
    assert m.budget_reached(tasks, budget=2149) == 1
    assert m.budget_reached(tasks, budget=99) == 0


def interval(low, high, n=10):
    return TInterval((low + high) / 2, low, high, n)


@pytest.mark.parametrize(
    "low, high, expected",
    [
        (0.01, 9.99, m.DIRECTION_ONLY),  # above 0, just short of 10
        (0.01, 10.0, m.SUPPORTS),  # touches 10
        (15.0, 20.0, m.SUPPORTS),  # touches 15
        (15.01, 20.0, m.DIRECTION_ONLY),  # just past 15
        (0.0, 12.0, m.DOES_NOT_SUPPORT),  # contains 0 at its bound
        (-0.01, 12.0, m.DOES_NOT_SUPPORT),
        (-5.0, -1.0, m.DOES_NOT_SUPPORT),  # below 0
    ],
)
def test_the_verdict_at_each_threshold(low, high, expected):
    assert m.verdict(interval(low, high)) == expected


def test_one_seed_has_no_interval():
    assert m.verdict(t_interval([3.0])) == m.TOO_FEW


def test_the_t_interval_by_hand():
    # values 1, 2, 3: mean 2, sd 1, t(0.975, 2) = 4.302653, half 4.302653 / sqrt(3)
    found = t_interval([1.0, 2.0, 3.0])
    assert found.mean == 2.0 and found.n == 3
    assert found.high - 2.0 == pytest.approx(4.302653 / np.sqrt(3), rel=1e-6)


def completions(rule, size, values):
    return [{"rule": rule, "n_neurons": size, "seed": s, "status": "complete",
             "completion": c} for s, c in enumerate(values)]  # fmt: skip


def test_the_judgement_waits_for_all_ten_seeds_and_then_applies_the_rule():
    rows = completions(m.SIDE, 5000, [1.0] * 10) + completions(m.SIDE, 2500, [0.88] * 9)
    judged = {j.rule: j for j in m.judge(pd.DataFrame(rows))}
    assert judged[m.SIDE].verdict == "not judged yet: 9 of 10 seeds"
    # ten deficits 12 +- 1 (alternating): the interval lies inside 10-15 and above 0
    small = [0.89, 0.87] * 5
    rows = completions(m.SIDE, 5000, [1.0] * 10) + completions(m.SIDE, 2500, small)
    judged = {j.rule: j for j in m.judge(pd.DataFrame(rows))}
    assert judged[m.SIDE].interval.mean == pytest.approx(12.0)
    assert judged[m.SIDE].verdict == m.SUPPORTS


def test_a_diverged_run_leaves_the_deficits():
    rows = completions(m.SIDE, 5000, [1.0, 1.0]) + completions(m.SIDE, 2500, [0.9, 0.5])
    rows[-1]["status"] = "diverged"
    found = m.deficits(pd.DataFrame(rows), 2500, 5000)
    assert found.seed.tolist() == [0] and found.deficit.iloc[0] == pytest.approx(10.0)


def test_the_check_compares_steps_reached_and_final_error_exactly():
    ours = task_table([100, 200], [300])
    assert m.table_differences(ours, ours.copy()) == []
    other = ours.copy()
    other.loc[1, "final_error"] += 1e-16
    assert m.table_differences(ours, other) == ["final_error: 1 tasks differ, the first task 1"]
    other = ours.copy()
    other.loc[2, "wall_s"] = 9.0  # the wall time is not compared
    assert m.table_differences(ours, other) == []
    assert m.table_differences(ours, ours.iloc[:2]) == ["3 tasks against 2"]


@pytest.mark.parametrize(
    "problems, expected",
    [
        ({s: [] for s in range(10)}, m.EQUAL),
        ({**{s: [] for s in range(9)}, 9: ["steps: 1 tasks differ"]}, m.VOID),
        ({0: [], 1: None}, "not complete: 1 of 10 seeds compared, all equal"),
        ({1: None}, "not complete: 0 of 10 seeds compared"),
        ({0: ["x"], 1: None}, m.VOID),
    ],
)
def test_a_check_is_void_at_the_first_difference_and_equal_only_when_all_seeds_are(
    problems, expected
):
    assert m.check_outcome(problems) == expected


def config(**changes):
    base = {
        "profile": "paper", "seed": 3, "learning_rate": 5e-5, "n_targets": 3, "n_neurons": 2500,
        "task": {"name": "paper", "threshold": 0.02, "dwell_steps": 0, "target_seed": None},
        "adaptation": {"name": "network", "precision": 64, "input_map": "sct", "n_ensembles": 5,
                       "radius": None, "pes_reference_neurons": 5000},
        "load": {"name": "extra_gravity", "factor": 4.0},
        "controller": {"kv": None, "vmax": 0.5},
        "arm": {"model": "jaco2", "targets": {"perturbation": 0.4, "min_separation": 0.1},
                "input_scaling": {"mode": "joint_range"}},
    }  # fmt: skip
    return stored_config(base, **changes)


@pytest.mark.parametrize(
    "changes, reference, expected",
    [
        ({}, 5000, True),
        ({}, None, False),
        ({"adaptation.pes_reference_neurons": None}, None, True),
        ({"seed": 10}, 5000, False),
        ({"task.target_seed": 4}, 5000, False),
        ({"n_neurons": 7500}, 5000, False),
        ({"arm.targets.perturbation": 0.6}, 5000, False),  # another reading
        ({"learning_rate": 1e-4}, 5000, False),
        ({"profile": "quick"}, 5000, False),
    ],
)
def test_the_rules_runs(changes, reference, expected):
    assert m.in_side_test(config(**changes), "gravity x4 / mid", reference) is expected


def test_the_answer_waits_for_the_same_code_check():
    from neuroarm.studies.pes_scaling import report

    judged = [m.Judged(m.SIDE, TInterval(1.95, 0.47, 3.43, 10), m.DIRECTION_ONLY)]
    checks = {"pes_scaling_rule.md": m.VOID, "pes_scaling_same_code_rule.md": m.EQUAL}
    text = report.answer(judged, checks)
    assert "1.95% fewer tasks" in text and "0.47 to 3.43" in text and "**direction only**" in text
    checks["pes_scaling_same_code_rule.md"] = m.VOID
    assert report.answer(judged, checks) == "Not answered yet: the same-code check is void."


@pytest.mark.parametrize("experiment", [m.EXPERIMENT, m.SAME_CODE_EXPERIMENT])
def test_the_rules_sizes_and_seeds_are_what_its_experiments_run(compose_config, experiment):
    """The sizes and seeds the study judges (its rules' literals) are the sizes the side
    test sweeps (the same-code comparison runs 2500 and 5000 of them, by its rule) and
    the seeds ``make pes-scaling`` passes: a drift in conf/ or the Makefile fails here,
    never silently in the report."""
    import re

    from conftest import ROOT

    cfg = compose_config(f"+experiment={experiment}", return_hydra_config=True)
    swept = tuple(int(n) for n in str(cfg.hydra.sweeper.params.n_neurons).split(","))
    assert swept == (m.SIZES if experiment == m.EXPERIMENT else m.SIZES[:2])
    line = re.search(rf"\+experiment={experiment} seed=([\d,]+)", (ROOT / "Makefile").read_text())
    assert tuple(int(s) for s in line[1].split(",")) == m.SEEDS


def test_the_side_tests_reference_size_is_its_experiments():
    from conftest import CONF_DIR
    from omegaconf import OmegaConf

    side = OmegaConf.load(CONF_DIR / "experiment" / f"{m.EXPERIMENT}.yaml")
    assert side.adaptation.pes_reference_neurons == m.REFERENCE_NEURONS
