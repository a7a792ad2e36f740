"""Figs 2-5 (and the load sensitivity, the controllers): time-to-target histograms, one
lettered panel per condition (the paper's order) on one shared y axis, training phase blue
and test phase orange as outlines (seaborn's colour-blind-safe palette) with each phase's
mean as a dashed line and in numbers, the seeds of a condition pooled; a missing run's
panel says so. :func:`histogram_grid` lays the same panels out by row and column.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.recording.records import diverged_mask
from neuroarm.task.schedule import TEST, TRAIN
from neuroarm.viz.figures import (
    HISTOGRAM_WIDTH,
    NOT_RUN,
    PHASE_COLORS,
    PHASE_NAMES,
    STEPS_LABEL,
    TASKS_LABEL,
    letter_panel,
    panel_grid,
    panel_title,
    phase_counts,
    title_chars,
    wrapped,
)

MEAN_STYLE = {"ls": "--", "lw": 1.3}  # a phase's mean steps, in its colour
# the training outline is drawn wider, under the test one, so where the two coincide
# (Fig 5 A: every task of both phases at the timeout) both colours show
OUTLINE_WIDTHS = {TRAIN: 3.0, TEST: 1.4}
HEADROOM = 1.3  # the shared y axis reaches this far above the tallest bar (room for the means)


def phase_means(tasks: pd.DataFrame) -> dict[str, float]:
    """Each phase's mean steps over its timed (not diverged) tasks, phases that ran only."""
    timed = tasks[~diverged_mask(tasks)]
    means = timed.groupby("phase").steps.mean()
    return {phase: float(means[phase]) for phase in (TRAIN, TEST) if phase in means}


def histograms(
    title: str,
    panels: Sequence[tuple[str, pd.DataFrame | None]],
    max_steps: int,
    bin_width: int = 100,
) -> plt.Figure:
    """One lettered histogram panel per (label, tasks), in the given order, on 0 to the
    runs' timeout ``max_steps`` (their configs' ``task.max_steps``); tasks None marks a
    condition not run. Each phase is a percentage of its own tasks (60 training
    against 1000 test), drawn as an outline so the phases never mix, with its mean
    as a dashed line and in numbers; the panels share one y axis; the counts are in
    each panel's title; one legend, below the panels."""
    figure, axes = panel_grid(len(panels), sharey=True)
    tallest = 0.0
    for index, (ax, (label, tasks)) in enumerate(zip(axes, panels, strict=True)):
        tallest = max(tallest, _histogram(ax, panel_title(label, HISTOGRAM_WIDTH), tasks,
                                          max_steps, bin_width))  # fmt: skip
        if len(panels) > 1:
            letter_panel(ax, index)
    _share_y(axes, tallest)
    figure.suptitle(title)
    figure.tight_layout()
    _phase_legend(figure)
    return figure


def histogram_grid(
    title: str,
    rows: Sequence[str],
    columns: Sequence[str],
    cells: dict[tuple[str, str], tuple[str, pd.DataFrame]],
    max_steps: int,
    bin_width: int = 100,
) -> plt.Figure:
    """Histograms as :func:`histograms` draws them, on a grid: one row per ``rows``
    label (named at its left), one column per ``columns`` label (named over the top
    row), the cell (row, column) drawing ``cells[(row, column)]`` = (its line of title,
    its tasks), and "not run" where there is none. One y axis for every cell."""
    figure, grid = plt.subplots(
        len(rows), len(columns), figsize=(HISTOGRAM_WIDTH * len(columns), 3.0 * len(rows)),
        squeeze=False, sharey=True, layout="constrained",
    )  # fmt: skip
    tallest = 0.0
    for i, row in enumerate(rows):
        for j, column in enumerate(columns):
            ax = grid[i, j]
            heading, tasks = cells.get((row, column), ("", None))
            heading = f"{column}\n{heading}" if i == 0 else heading
            tallest = max(tallest, _histogram(ax, heading, tasks, max_steps, bin_width))
            if j == 0:
                ax.set_ylabel(f"{wrapped(row, 28)}\n\n{TASKS_LABEL}")
            else:
                ax.set_ylabel("")
            if i < len(rows) - 1:
                ax.set_xlabel("")
    _share_y(grid.ravel(), tallest)
    figure.suptitle(title)
    _phase_legend(figure)
    return figure


def _histogram(
    ax: plt.Axes, heading: str, tasks: pd.DataFrame | None, max_steps: int, bin_width: int
) -> float:
    """One histogram panel (see :func:`histograms`); its tallest bar [% of a phase]."""
    bins = np.arange(0, max_steps + bin_width, bin_width)
    tallest = 0.0
    if tasks is None or tasks.empty:
        ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
    else:
        timed = tasks[~diverged_mask(tasks)]
        for phase in (TRAIN, TEST):
            steps = timed.loc[timed.phase == phase, "steps"]
            if len(steps):
                counts, _ = np.histogram(steps, bins=bins)
                percent = 100 * counts / len(steps)
                tallest = max(tallest, float(percent.max()))
                ax.stairs(percent, bins, fill=False, lw=OUTLINE_WIDTHS[phase],
                          color=PHASE_COLORS[phase], label=PHASE_NAMES[phase])  # fmt: skip
        means = phase_means(tasks)
        for phase, mean in means.items():
            ax.axvline(mean, color=PHASE_COLORS[phase], **MEAN_STYLE)
        ax.text(0.97, 0.96, "\n".join(f"{PHASE_NAMES[p]} mean {m:.0f}" for p, m in
                                       means.items()),
                transform=ax.transAxes, ha="right", va="top", fontsize="small")  # fmt: skip
        counts_line = phase_counts(tasks, title_chars(HISTOGRAM_WIDTH))
        heading = f"{heading}\n{counts_line}" if heading else counts_line
    ax.set_title(heading)
    ax.set_xlabel(STEPS_LABEL)
    ax.set_ylabel(TASKS_LABEL)
    ax.set_xlim(0, max_steps + bin_width)
    return tallest


def _share_y(axes: Iterable[plt.Axes], tallest: float) -> None:
    """One y axis from 0 to the tallest bar and room for the means, numbered per panel."""
    axes = list(axes)
    axes[0].set_ylim(0, max(tallest, 1.0) * HEADROOM)
    for ax in axes:
        ax.yaxis.set_tick_params(labelleft=True)


def _phase_legend(figure: plt.Figure) -> None:
    """One legend for the whole figure, below its panels, outside every panel's data."""
    handles = [
        plt.Line2D([], [], color=PHASE_COLORS[p], lw=OUTLINE_WIDTHS[p]) for p in (TRAIN, TEST)
    ]
    handles += [plt.Line2D([], [], color=PHASE_COLORS[p], **MEAN_STYLE) for p in (TRAIN, TEST)]
    names = [PHASE_NAMES[p] for p in (TRAIN, TEST)]
    names += [f"{name} mean" for name in names]
    figure.legend(handles, names, loc="upper center", ncol=4, frameon=False,
                  bbox_to_anchor=(0.5, 0.0))  # fmt: skip
