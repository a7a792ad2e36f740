"""The matched-transition logic and the regression's split, on small task tables whose
answers are worked out by hand."""

import math

import numpy as np
import pandas as pd
import pytest

from neuroarm.studies.common.transitions import (
    cycle_means,
    matched_pairs,
    matched_speedup,
    paper_speedup,
    transitions,
)
from neuroarm.studies.learning.measure import across_runs, design, phase_split

# three targets on a line: 0 at x = 0, 1 at x = 0.3, 2 at x = 0.7 (m)
TARGETS = [[0.0, 0.0, 0.5], [0.3, 0.0, 0.5], [0.7, 0.0, 0.5]]


def table(rows: list[tuple[str, int, int, int, bool]]) -> pd.DataFrame:
    """(phase, cycle, target, steps, reached) per task, in order."""
    frame = pd.DataFrame(rows, columns=["phase", "cycle", "target", "steps", "reached"])
    frame["task"] = frame.groupby("phase").cumcount()
    frame["diverged"] = False
    return frame


# two training cycles (0 -> 1 -> 2, twice), then four test tasks
TASKS = table(
    [
        ("train", 0, 0, 2000, False),  # from home: no origin
        ("train", 0, 1, 900, True),  # 0 -> 1, from an unreached start
        ("train", 0, 2, 800, True),  # 1 -> 2
        ("train", 1, 0, 700, True),  # 2 -> 0, late (last cycle)
        ("train", 1, 1, 600, True),  # 0 -> 1, late
        ("train", 1, 2, 500, True),  # 1 -> 2, late
        ("test", -1, 1, 400, True),  # 2 -> 1: never in training
        ("test", -1, 2, 450, True),  # 1 -> 2: matches late 500
        ("test", -1, 0, 650, False),  # 2 -> 0: matches late 700
        ("test", -1, 1, 300, True),  # 0 -> 1, but the start was not reached
    ]
)


def test_each_task_becomes_a_transition():
    frame = transitions(TASKS, TARGETS, late_cycles=1)
    assert list(frame.origin) == [-1, 0, 1, 2, 0, 1, 2, 1, 2, 0]
    expected = [math.nan, 0.3, 0.4, 0.7, 0.3, 0.4, 0.4, 0.4, 0.7, 0.3]
    np.testing.assert_allclose(frame.distance, expected, rtol=0, atol=1e-12)
    assert list(frame.start_reached) == [
        False,
        False,
        True,
        True,
        True,
        True,
        True,
        True,
        True,
        False,
    ]
    assert list(frame.late) == [False, False, False, True, True, True, False, False, False, False]


def test_the_matched_pairs_are_the_late_transitions_the_test_phase_repeats():
    pairs = matched_pairs(transitions(TASKS, TARGETS, late_cycles=1))
    got = {(o, t): (lm, tm, nl, nt) for o, t, lm, tm, nl, nt in pairs.itertuples(index=False)}
    # 2 -> 1 was never trained; 0 -> 1 in the test phase started unreached
    assert got == {(1, 2): (500.0, 450.0, 1, 1), (2, 0): (700.0, 650.0, 1, 1)}


def test_the_matched_speedup_by_hand():
    # (450 + 650) against (500 + 700), one test task each: 100 (1 - 1100 / 1200)
    got = matched_speedup(transitions(TASKS, TARGETS, late_cycles=1))
    assert got == pytest.approx(100 * (1 - 1100 / 1200))


def test_the_matched_speedup_weights_each_pair_by_its_test_tasks():
    extra = pd.concat([TASKS, table([("test", -1, 2, 350, True)])], ignore_index=True)
    extra["task"] = extra.groupby("phase").cumcount()
    # the added task repeats 0 -> 1 ... no: from target 1 (reached) to 2, a second 1 -> 2
    pairs = matched_pairs(transitions(extra, TARGETS, late_cycles=1))
    assert pairs.set_index(["origin", "target"]).loc[(1, 2)].n_test == 2
    # test means: 1 -> 2: (450 + 350) / 2 = 400 (weight 2), 2 -> 0: 650 (weight 1)
    expected = 100 * (1 - (2 * 400 + 650) / (2 * 500 + 700))
    assert matched_speedup(transitions(extra, TARGETS, late_cycles=1)) == pytest.approx(expected)


def test_no_matching_transition_gives_nan():
    only_new = table([("train", 0, 0, 900, True), ("train", 0, 1, 800, True),
                      ("test", -1, 0, 400, True)])  # fmt: skip
    assert math.isnan(matched_speedup(transitions(only_new, TARGETS[:2], late_cycles=1)))


def test_the_paper_speedup_and_the_learning_curve_by_hand():
    frame = transitions(TASKS, TARGETS, late_cycles=1)
    train, test = np.mean([2000, 900, 800, 700, 600, 500]), np.mean([400, 450, 650, 300])
    assert paper_speedup(frame) == pytest.approx(100 * (train - test) / train)
    assert cycle_means(frame).to_dict() == {0: pytest.approx(1233.3333333), 1: 600.0}


def synthetic_run(seed: int, n_targets: int = 4, cycles: int = 8, n_test: int = 60):
    """A run whose steps follow a known linear law exactly:
    steps = 300 + 1000 distance - 80 test + 50 (start not reached) + 400 (cycle 0)
    + 200 (cycle 1) + 30 seed (the run's own level)."""
    rng = np.random.default_rng(seed)
    targets = rng.uniform(-0.4, 0.4, size=(n_targets, 3))
    order = [("train", c, t) for c in range(cycles) for t in range(n_targets)]
    current = n_targets - 1
    for _ in range(n_test):
        current = int(rng.choice([t for t in range(n_targets) if t != current]))
        order.append(("test", -1, current))
    reached = rng.random(len(order)) > 0.2
    rows, previous, previous_reached = [], None, False
    for (phase, cycle, target), hit in zip(order, reached, strict=True):
        distance = 0.0 if previous is None else np.linalg.norm(targets[target] - targets[previous])
        steps = (300 + 1000 * distance - 80 * (phase == "test") + 50 * (not previous_reached)
                 + 400 * (phase == "train" and cycle == 0) + 200 * (phase == "train" and cycle == 1)
                 + 30 * seed)  # fmt: skip
        rows.append((phase, cycle, target, steps, bool(hit)))
        previous, previous_reached = target, bool(hit)
    return transitions(table(rows), targets.tolist(), late_cycles=5)


def test_the_regression_recovers_a_known_law_and_splits_the_difference_exactly():
    frames = {f"run{s}": synthetic_run(s) for s in range(4)}
    split = phase_split(frames, late_cycles=5)
    assert split.coefficients["test"].value == pytest.approx(-80.0, abs=1e-8)
    assert split.coefficients["distance"].value == pytest.approx(1000.0, rel=1e-10)
    assert split.coefficients["start_reached"].value == pytest.approx(-50.0, abs=1e-8)
    assert sum(p.value for p in split.parts.values()) == pytest.approx(split.total, abs=1e-9)
    # by hand from the regression's rows: each part is its law's term times the phase gap
    data = design(frames, late_cycles=5)
    train, test = data[data.phase == "train"], data[data.phase == "test"]
    m_train = train.steps.mean()
    pct = 100 / m_train
    assert split.parts["rest"].value == pytest.approx(80 * pct, rel=1e-8)
    geometry = 1000 * (train.distance.mean() - test.distance.mean())
    assert split.parts["geometry"].value == pytest.approx(geometry * pct, rel=1e-8)
    start = -50 * (train.start_reached.mean() - test.start_reached.mean())
    assert split.parts["start"].value == pytest.approx(start * pct, rel=1e-8)
    transient = 400 * (train.cycle == 0).mean() + 200 * (train.cycle == 1).mean()
    assert split.parts["transient"].value == pytest.approx(transient * pct, rel=1e-8)
    assert split.n_runs == 4 and split.n_tasks == len(data)


def test_the_regression_leaves_out_first_and_diverged_tasks():
    frame = transitions(TASKS, TARGETS, late_cycles=1)
    frame.loc[4, "diverged"] = True
    data = design({"a": frame}, late_cycles=1)
    assert len(data) == len(frame) - 2
    assert list(data.early) == [0, 0, -1, -1, -1, -1, -1, -1], "cycle 0 is early, the last late"


def test_across_runs_is_the_t_interval_of_the_runs_values():
    got = across_runs([10.0, 14.0, float("nan"), 12.0])
    half = 4.302652729911275 * 2.0 / math.sqrt(3)  # t(0.975, 2) * sd / sqrt(n)
    assert (got.value, got.low, got.high) == pytest.approx((12.0, 12 - half, 12 + half))
    assert math.isnan(across_runs([]).value)
    assert math.isnan(across_runs([5.0]).low)


def test_the_report_writes_one_row_per_experiment_and_reading(tmp_path):
    """Stored runs of Table 1's 5 targets under one reading, through learning_report."""
    from types import SimpleNamespace

    from test_readings import spread, write_reading

    from neuroarm.studies.learning import report as learning_report

    write_reading(tmp_path, "r", {"table1_t5": (spread(900, 16), spread(700, 50))},
                  stage="fig4_target_count", factor=4.0)  # fmt: skip
    settings = SimpleNamespace(results_root=tmp_path, paper_readings={"spec": "gravity x4 / spec"})
    out = tmp_path / "out"
    out.mkdir()
    written = learning_report.write(settings, out)
    assert {p.name for p in written} == {"learning.md", "learning.csv", "learning_runs.csv",
                                         "learning_curves.csv", "learning.png"}  # fmt: skip
    summary = pd.read_csv(out / "learning.csv")
    assert list(summary.experiment) == ["fig4_target_count"]
    assert summary.runs.iloc[0] == 2 and summary.seeds.iloc[0] == 2
    runs = pd.read_csv(out / "learning_runs.csv")
    assert runs.test_mean.tolist() == pytest.approx([700.0, 700.0])
    assert "gravity x4 / spec" in (out / "learning.md").read_text()


def test_late_training_is_the_last_five_cycles_by_default():
    rows = [("train", c, t, 500, True) for c in range(8) for t in range(3)]
    frame = transitions(table(rows), TARGETS)
    assert sorted(set(frame[frame.late].cycle)) == [3, 4, 5, 6, 7]
