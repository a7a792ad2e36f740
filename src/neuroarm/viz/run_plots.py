"""Two plots written next to every run's results.

- ``learning_curve.png``: steps per task with a rolling mean, the training phase shaded;
  below it, for a network, its spikes per step in each task.
- ``paths.png``: the targets and the end-effector paths of the tasks whose trajectories
  were stored, in 3-D [m], green where the task reached its target, red where not.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.recording import schema
from neuroarm.recording.records import CONFIG_FILE, RUN_PLOTS
from neuroarm.recording.trajectories import load as load_trajectories
from neuroarm.viz import curves, figures


def plot_finished_run(run_dir: Path, tasks: pd.DataFrame, targets: np.ndarray) -> list[Path]:
    """The run plots of a finished run, its trajectories read from its record."""
    return write_run_plots(run_dir, tasks, load_trajectories(run_dir), targets)


def write_run_plots(
    run_dir: Path,
    tasks: pd.DataFrame,
    trajectories: dict[tuple[str, int], pd.DataFrame],
    targets: np.ndarray,
) -> list[Path]:
    """Write :data:`~neuroarm.recording.records.RUN_PLOTS` into ``run_dir``, each whole or not
    at all (a full disk or a kill mid-write leaves the file missing, so the next rerun
    writes it); return their paths."""
    figures.set_style()
    max_steps = schema.max_steps_in(Path(run_dir) / CONFIG_FILE)
    drawn = (
        curves.learning_curve_with_activity(Path(run_dir).name, tasks, max_steps),
        end_effector_paths(trajectories, targets),
    )
    written = []
    for name, figure in zip(RUN_PLOTS, drawn, strict=True):
        path = Path(run_dir) / name
        partial = path.with_name(path.name + ".tmp")
        figure.savefig(partial, format="png", dpi=120, bbox_inches="tight")
        plt.close(figure)
        partial.replace(path)
        written.append(path)
    return written


def end_effector_paths(
    trajectories: dict[tuple[str, int], pd.DataFrame], targets: np.ndarray
) -> plt.Figure:
    figure = plt.figure(figsize=(6, 5.5))
    ax = figure.add_subplot(projection="3d")
    targets = np.asarray(targets)
    ax.scatter(*targets.T, s=80, color="black", marker="*", label="targets")
    for index, xyz in enumerate(targets):
        ax.text(*xyz, f" {index}", fontsize=9)
    for _, frame in sorted(trajectories.items()):
        reached = bool(frame.reached.iloc[-1]) if "reached" in frame else False
        ax.plot(frame.ee_x, frame.ee_y, frame.ee_z, lw=1,
                color="tab:green" if reached else "tab:red", alpha=0.7)  # fmt: skip
    ax.plot([], [], color="tab:green", label="reached")
    ax.plot([], [], color="tab:red", label="timed out")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"end-effector paths of {len(trajectories)} stored tasks")
    ax.legend(loc="upper left", fontsize="small")
    return figure
