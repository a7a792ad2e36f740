"""Running the project from Python, without the Hydra command line.

:func:`compose` gives the config ``reproduce/run.py`` would run for the same overrides;
:func:`run` composes and runs it (checked first, resumed or skipped as on the command
line) and returns the run directory, whose record :func:`neuroarm.runs.records.load_tasks`
reads::

    from neuroarm.api import run
    run_dir = run("n_neurons=200", "task.train_cycles=2", "task.n_test_tasks=20",
                  results_root="results")
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from neuroarm.config.compose import CONF, compose
from neuroarm.runs import runner

__all__ = ["CONF", "compose", "run", "write_plots"]


def write_plots(run_dir: Path, tasks: pd.DataFrame, targets: np.ndarray) -> None:
    """The run plots (learning_curve.png, paths.png) of a run that has just finished: the
    hook the entry points give the runner."""
    from neuroarm.viz.run_plots import plot_finished_run  # matplotlib: only once a run ends

    plot_finished_run(run_dir, tasks, targets)


def run(*overrides: str, results_root: str | Path = "results") -> Path:
    """Compose and run one config; return its run directory (a finished record of the
    same config is returned as it is, an unfinished one continued)."""
    return runner.run(compose(*overrides, results_root=results_root), after_run=write_plots)
