"""How much of the time to target is the targets' geometry.

Each run's targets are drawn from its seed, and the farther apart consecutive targets
are, the longer every reach takes, learning or not. :func:`distance_frame` gives, per
finished run of the paper's experiments, the mean distance between consecutive targets
of the training cycle (1 -> 2 -> ... -> N -> 1, [m]) beside its mean steps per phase, so
a reader can see how much of the variation between runs (and between the paper's Table 1
rows) the geometry explains.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from neuroarm.recording.records import diverged_mask, load_tasks, read_metadata
from neuroarm.studies.common.experiments import EXPERIMENTS, finished_runs
from neuroarm.studies.common.reading_names import reading_of
from neuroarm.studies.common.transitions import consecutive_distance
from neuroarm.task.schedule import TEST, TRAIN

COLUMNS = ["experiment", "run_name", "reading", "profile", "seed", "n_targets",
           "learning_rate", "distance_m", "train_mean", "test_mean"]  # fmt: skip


def distance_frame(results_root: Path) -> pd.DataFrame:
    """One row per finished run of the paper's experiments (COLUMNS)."""
    names = {exp.name for exp in EXPERIMENTS}
    rows = []
    for row, cfg in finished_runs(results_root):
        targets = read_metadata(row.run_dir).get("targets_xyz")
        if row.experiment not in names or targets is None:
            continue
        reading = reading_of(cfg)
        tasks = load_tasks(row.run_dir)
        timed = tasks[~diverged_mask(tasks)]
        rows.append(
            {
                "experiment": row.experiment,
                "run_name": row.run_name,
                "reading": reading,
                "profile": cfg.profile,
                "seed": int(cfg.seed),
                "n_targets": int(cfg.n_targets),
                "learning_rate": float(cfg.learning_rate),
                "distance_m": consecutive_distance(targets),
                "train_mean": float(timed[timed.phase == TRAIN].steps.mean()),
                "test_mean": float(timed[timed.phase == TEST].steps.mean()),
            }
        )
    return pd.DataFrame(rows, columns=COLUMNS)


def explained(frame: pd.DataFrame, phase_column: str = "test_mean") -> float:
    """R^2 of a straight line of mean steps on distance over the runs (NaN if < 3)."""
    data = frame[["distance_m", phase_column]].dropna()
    if len(data) < 3 or np.ptp(data.distance_m) == 0:
        return float("nan")
    r = np.corrcoef(data.distance_m, data[phase_column])[0, 1]
    return float(r * r)
