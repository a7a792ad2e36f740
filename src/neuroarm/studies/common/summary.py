"""Per-run, per-phase summary of stored runs: the first look at whether learning happened.

Time to target counts a timeout as its full ``max_steps``, as the paper does; a diverged
task has none and is counted in its own column.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import load_tasks, readable

SUMMARY_KEYS = ("experiment", "run_name", "status", "n_neurons", "learning_rate", "n_targets")


def summarize_runs(results_root: Path, experiment: str | None = None) -> pd.DataFrame:
    """One row per (run, phase): tasks, reach rate, mean and median steps to target."""
    runs = find_runs(results_root, experiment)
    rows = []
    for run in runs.itertuples(index=False):
        if not readable(run.run_dir):  # named in one line (a warning), then left out
            continue
        tasks = load_tasks(run.run_dir)
        for phase, group in tasks.groupby("phase", sort=False):
            timed = group[~group.diverged]
            rows.append(
                {
                    **{key: getattr(run, key) for key in SUMMARY_KEYS},
                    "phase": phase,
                    "tasks": len(group),
                    "reached": group.reached.mean(),
                    "diverged": int(group.diverged.sum()),
                    "mean_steps": timed.steps.mean(),
                    "median_steps": timed.steps.median(),
                }
            )
    return pd.DataFrame(rows)
