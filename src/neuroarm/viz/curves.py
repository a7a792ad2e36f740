"""Learning curves, drawn from run records with matplotlib: time to target against task
number (1 for the first, on a log axis, so the training phase's few tens of tasks take as
much room as the test's thousand) with a rolling mean, the training phase shaded, one
lettered panel per condition: the paper's claim is about learning over time, which
histograms hide. With several
seeds, every seed's tasks are drawn and the line is the rolling mean of the seeds' mean
at each task. A run's own plot adds its network's spikes per step below.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.recording.records import diverged_mask
from neuroarm.task.schedule import TEST, TRAIN
from neuroarm.viz.figures import (
    DIVERGED_COLOR,
    NOT_RUN,
    PHASE_COLORS,
    PHASE_NAMES,
    STEPS_LABEL,
    letter_panel,
    panel_grid,
    panel_title,
)


def learning_curves(
    title: str,
    panels: Sequence[tuple[str, pd.DataFrame | None]],
    max_steps: int,
    window: int = 20,
    width: float = 4.2,
) -> plt.Figure:
    """Time to target against task number up to the runs' timeout ``max_steps`` (their
    configs' ``task.max_steps``), with a rolling mean; training shaded; one lettered
    panel per (label, tasks). Tasks with a ``seed`` column are several runs of
    one schedule: each is drawn at its own task number, the line is the seeds' mean."""
    figure, axes = panel_grid(len(panels), width=width, height=3.2)
    for index, (ax, (label, tasks)) in enumerate(zip(axes, panels, strict=True)):
        ax.set_title(panel_title(label, width))
        _learning_curve(ax, tasks, window, max_steps)
        if len(panels) > 1:
            letter_panel(ax, index)
    figure.suptitle(title)
    figure.tight_layout()
    _figure_legend(figure, axes)
    return figure


def learning_curve_with_activity(
    title: str, tasks: pd.DataFrame, max_steps: int, window: int = 20, width: float = 9.0
) -> plt.Figure:
    """A run's learning curve (up to its timeout ``max_steps``) and, below it when the run
    counted them, the network's spikes per step of each task
    (``neuroarm.adaptation.activity``)."""
    has_activity = "spikes_per_step" in tasks and tasks.spikes_per_step.notna().any()
    if not has_activity:
        return learning_curves(
            title, [("learning curve", tasks)], max_steps, window=window, width=width
        )
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(width, 6.0), sharex=True)
    top.set_title("learning curve")
    _learning_curve(top, tasks, window, max_steps)
    top.set_xlabel("")
    _shade_training(bottom, tasks)
    order = np.arange(1, len(tasks) + 1)
    for phase in (TRAIN, TEST):
        mask = (tasks.phase == phase).to_numpy()
        bottom.scatter(order[mask], tasks.spikes_per_step[mask], s=4,
                       color=PHASE_COLORS[phase], alpha=0.5, label=PHASE_NAMES[phase])  # fmt: skip
    bottom.set_ylabel("spikes per step (task mean)")
    bottom.set_xlabel(task_axis_label(tasks))
    bottom.set_ylim(bottom=0)
    figure.suptitle(title)
    figure.tight_layout()
    _figure_legend(figure, [top])
    return figure


def task_numbers(tasks: pd.DataFrame) -> np.ndarray:
    """Each task's place in its run (0, 1, ...; drawn one higher): its row within its
    seed's rows when ``tasks`` holds several seeds (a ``seed`` column), else its row."""
    if "seed" in tasks:
        return tasks.groupby("seed", sort=False).cumcount().to_numpy()
    return np.arange(len(tasks))


def task_axis_label(tasks: pd.DataFrame | None) -> str:
    """The task axis's label: it names the training phase only where the runs had one."""
    trained = tasks is not None and (tasks.phase == TRAIN).any()
    return f"task ({'training, then test; ' if trained else 'test only; '}log scale)"


def _shade_training(ax: plt.Axes, tasks: pd.DataFrame) -> None:
    """The training phase's tasks (1 ... n_train on the task axis) shaded."""
    train = tasks.phase == TRAIN
    n_train = int(train.sum() if "seed" not in tasks else train.groupby(tasks.seed).sum().max())
    if n_train:
        ax.axvspan(0.5, n_train + 0.5, color=PHASE_COLORS[TRAIN], alpha=0.08)
    ax.set_xscale("log")


def _learning_curve(ax: plt.Axes, tasks: pd.DataFrame | None, window: int, max_steps: int) -> None:
    ax.set_xlabel(task_axis_label(tasks))
    ax.set_ylabel(STEPS_LABEL)
    ax.set_ylim(0, max_steps * 1.05)
    if tasks is None or tasks.empty:
        ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
        return
    order = task_numbers(tasks) + 1
    n_seeds = tasks.seed.nunique() if "seed" in tasks else 1
    _shade_training(ax, tasks)
    diverged = diverged_mask(tasks).to_numpy()
    for phase in (TRAIN, TEST):
        mask = (tasks.phase == phase).to_numpy() & ~diverged
        ax.scatter(order[mask], tasks.steps[mask], s=4, color=PHASE_COLORS[phase],
                   alpha=0.3 / n_seeds ** 0.5, label=PHASE_NAMES[phase])  # fmt: skip
    if diverged.any():
        ax.scatter(order[diverged], tasks.steps[diverged], s=30, marker="x",
                   color=DIVERGED_COLOR, label="diverged (at its step)")  # fmt: skip
    # the seeds' mean at each task number, then its rolling mean over the last tasks
    mean = tasks.steps.where(~diverged).groupby(order).mean()
    rolling = mean.rolling(window, min_periods=1).mean()
    what = f"mean of the last {window} tasks (of the seeds' mean)"
    ax.plot(rolling.index, rolling.to_numpy(), color="black", linewidth=1.2, label=what)


def _figure_legend(figure: plt.Figure, axes: Iterable[plt.Axes]) -> None:
    """One legend below the panels with every label any panel draws (each once)."""
    found: dict[str, Any] = {}
    for ax in axes:
        for handle, name in zip(*ax.get_legend_handles_labels(), strict=True):
            found.setdefault(name, handle)
    if found:
        figure.legend(
            list(found.values()), list(found), loc="upper center", markerscale=3,
            frameon=False, ncol=min(len(found), 4), bbox_to_anchor=(0.5, 0.0),
        )  # fmt: skip
