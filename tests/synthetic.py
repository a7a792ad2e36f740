"""Synthetic run records for the analysis tests: a task table with given steps."""

from collections.abc import Sequence

import pandas as pd
from omegaconf import DictConfig, OmegaConf


def task_table(
    train: Sequence[float], test: Sequence[float], max_steps: int = 2000
) -> pd.DataFrame:
    """One row per task, training then test, with the given steps (``max_steps``: a
    timeout), the columns a run's ``tasks.parquet`` has; no task diverged."""
    rows = [
        {
            "phase": phase,
            "task": i,
            "cycle": 0 if phase == "train" else -1,
            "target": i % 3,
            "target_xyz": [0.0, 0.0, 0.5],
            "steps": float(s),
            "reached": bool(s < max_steps),
            "diverged": False,
            "final_error": 0.01,
            "wall_s": 0.1,
        }
        for phase, steps in (("train", train), ("test", test))
        for i, s in enumerate(steps)
    ]
    return pd.DataFrame(rows)


def stored_config(base: dict, **changes) -> DictConfig:
    """A stored run's config: ``base`` with each dotted key of ``changes`` set
    (``**{"task.dwell_steps": 50}``)."""
    cfg = OmegaConf.create(base)
    for key, value in changes.items():
        OmegaConf.update(cfg, key, value)
    return cfg
