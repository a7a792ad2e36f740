"""Each task as a transition: from which target, to which, how far, from a reached start.

The paper compares the test phase with the whole training phase, which mixes three
things: the learning transient (the first training cycles, before the network
has learned the load), the geometry (training goes round the cycle 1 -> 2 -> ... -> N ->
1, the test phase draws random pairs, whose distances differ), and what is left (faster
reaches on the same transitions). This module puts every task of a run in the terms
that separate them; :mod:`neuroarm.studies.learning.measure` compares and regresses on them.

For task k of a run (in the order the arm did them, training then test):

- ``origin``: the target of task k - 1 (-1 for the first task, which starts at the home
  pose), ``target``: its own;
- ``distance`` [m]: |x_target - x_origin| between the two targets (NaN for the first);
- ``start_reached``: whether task k - 1 reached its target, so that the arm started
  within the reach threshold of ``origin`` (False for the first task);
- ``late``: a training task of the last ``late_cycles`` cycles (False in the test phase);
- ``steps``, ``reached``, ``diverged``, ``phase``, ``cycle``, as recorded.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from neuroarm.recording.records import diverged_mask
from neuroarm.task.schedule import TEST, TRAIN

LATE_CYCLES = 5  # the "late training" the test phase is matched against
COLUMNS = ["phase", "task", "cycle", "origin", "target", "distance", "start_reached",
           "late", "steps", "reached", "diverged"]  # fmt: skip


def transitions(
    tasks: pd.DataFrame, targets_xyz: list[list[float]], late_cycles: int = LATE_CYCLES
) -> pd.DataFrame:
    """One row per task of ``tasks`` (a run's task table, in order) with the columns of
    :data:`COLUMNS`; ``targets_xyz`` [m] are the run's targets by id."""
    xyz = np.asarray(targets_xyz, dtype=float)
    target = tasks.target.to_numpy(int)
    origin = np.concatenate([[-1], target[:-1]])
    distance = np.full(len(tasks), np.nan)
    has_origin = origin >= 0
    distance[has_origin] = np.linalg.norm(xyz[target[has_origin]] - xyz[origin[has_origin]], axis=1)
    reached = tasks.reached.to_numpy(bool)
    start_reached = np.concatenate([[False], reached[:-1]])
    phase = tasks.phase.to_numpy()
    cycle = tasks.cycle.to_numpy(int)
    train_cycles = int(cycle[phase == TRAIN].max()) + 1 if (phase == TRAIN).any() else 0
    late = (phase == TRAIN) & (cycle >= train_cycles - late_cycles)
    return pd.DataFrame(
        {
            "phase": phase,
            "task": tasks.task.to_numpy(int),
            "cycle": cycle,
            "origin": origin,
            "target": target,
            "distance": distance,
            "start_reached": start_reached,
            "late": late,
            "steps": tasks.steps.to_numpy(float),
            "reached": reached,
            "diverged": diverged_mask(tasks).to_numpy(bool),
        },
        columns=COLUMNS,
    )


def consecutive_distance(targets_xyz: list[list[float]]) -> float:
    """Mean distance [m] between consecutive targets of the training cycle 1..N, 1."""
    t = np.asarray(targets_xyz, dtype=float)
    return float(np.mean(np.linalg.norm(t - np.roll(t, -1, axis=0), axis=1)))


def comparable(frame: pd.DataFrame) -> pd.DataFrame:
    """The tasks a matched comparison may use: a known origin, a reached start, not
    diverged."""
    keep = (frame.origin >= 0) & frame.start_reached & ~frame.diverged
    return frame[keep]


def matched_pairs(frame: pd.DataFrame) -> pd.DataFrame:
    """Per transition (origin, target) found both in late training and in the test phase
    (:func:`comparable` tasks only): its mean steps in each and its number of test tasks.
    Columns: origin, target, late_mean, test_mean, n_late, n_test."""
    usable = comparable(frame)
    keys = ["origin", "target"]
    late = usable[usable.late].groupby(keys).steps.agg(late_mean="mean", n_late="size")
    test = usable[usable.phase == TEST].groupby(keys).steps.agg(test_mean="mean", n_test="size")
    both = late.join(test, how="inner").reset_index()
    return both[[*keys, "late_mean", "test_mean", "n_late", "n_test"]]


def matched_speedup(frame: pd.DataFrame) -> float:
    """100 (1 - sum_p w_p test_p / sum_p w_p late_p) over the matched transitions p, each
    weighted by its number of test tasks w_p: how much faster the test phase reaches the
    same targets from the same (reached) starts than late training did [%]; NaN when no
    transition matches."""
    pairs = matched_pairs(frame)
    if pairs.empty:
        return float("nan")
    w = pairs.n_test.to_numpy(float)
    return float(100.0 * (1.0 - (w * pairs.test_mean).sum() / (w * pairs.late_mean).sum()))


def paper_speedup(frame: pd.DataFrame) -> float:
    """The paper's comparison: 100 (m_train - m_test) / m_train over every task that did
    not diverge [%]."""
    timed = frame[~frame.diverged]
    train = timed[timed.phase == TRAIN].steps.mean()
    test = timed[timed.phase == TEST].steps.mean()
    return float(100.0 * (train - test) / train)


def cycle_means(frame: pd.DataFrame) -> pd.Series:
    """Mean steps per training cycle (the learning curve), diverged tasks left out."""
    train = frame[(frame.phase == TRAIN) & ~frame.diverged]
    return train.groupby("cycle").steps.mean()
