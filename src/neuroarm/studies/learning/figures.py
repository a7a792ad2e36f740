"""learning.png: mean steps per training cycle, with the seeds' 95% interval, and each
condition's test-phase level beside its curve.

One panel per experiment and reading that has runs (rows: readings, columns:
experiments; a reading without runs of an experiment leaves its place blank); one line
per condition; the test phase's mean is drawn as a marker at the cycle after the last,
joined to the curve by a dotted line, so the eye compares it with late training.
"""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
import pandas as pd

from neuroarm.studies.common.experiments import EXPERIMENTS
from neuroarm.studies.readings.labels import with_map
from neuroarm.viz.figures import PALETTE, STEPS_LABEL, wrapped

Y_LIMITS = (0, 2100)  # a timeout counts 2000 steps: no mean lies outside
TITLE_WIDTH = 48  # characters per title line: a title stays above its own panel


def seed_counts(counts: pd.Series) -> str:
    """A panel's seeds per line, for its title: "3 seeds", "1 seed", "1-3 seeds per
    line" where its lines differ, "0 seeds" for none."""
    low, high = (int(counts.min()), int(counts.max())) if len(counts) else (0, 0)
    if low == high:
        return f"{low} seed" + ("" if low == 1 else "s")
    return f"{low}-{high} seeds per line"


def learning_figure(curves: pd.DataFrame | None) -> plt.Figure:
    """The figure from :func:`neuroarm.studies.learning.report.curves` rows (with a
    ``reading`` column); a figure saying "not run yet" without any."""
    if curves is None or curves.empty:
        figure, axis = plt.subplots(figsize=(6, 3))
        axis.text(0.5, 0.5, "not run yet", ha="center", va="center")
        axis.set_axis_off()
        return figure
    readings = list(dict.fromkeys(curves.reading))
    present = set(curves.experiment)
    experiments = [e.name for e in EXPERIMENTS if e.name in present]  # the paper's order
    figure, axes = plt.subplots(
        len(readings), len(experiments), figsize=(4.2 * len(experiments), 3.6 * len(readings)),
        sharey=True, squeeze=False, layout="constrained",
    )  # fmt: skip
    for column, experiment in enumerate(experiments):
        # one colour per condition in every reading's panel, so one legend serves the column
        conditions = list(dict.fromkeys(curves.condition[curves.experiment == experiment]))
        colors = dict(zip(conditions, itertools.cycle(PALETTE)))
        for row, reading in enumerate(readings):
            axis = axes[row][column]
            mine = curves[(curves.reading == reading) & (curves.experiment == experiment)]
            if mine.empty:
                axis.set_axis_off()
                continue
            _panel(axis, mine, colors)
            scale = f", {int(mine.cycle.max()) + 1} training cycles"
            label = f"{with_map(reading)} ({seed_counts(mine.seeds)}{scale})"
            axis.set_title(f"{experiment}\n{wrapped(label, TITLE_WIDTH)}", fontsize=8)
            if column == 0:
                axis.set_ylabel(f"mean {STEPS_LABEL}")
        handles = [plt.Line2D([], [], color=colors[c]) for c in conditions]
        axes[-1][column].legend(handles, conditions, fontsize=7, ncol=2, frameon=False,
                                loc="upper center", bbox_to_anchor=(0.5, -0.22))  # fmt: skip
    figure.suptitle(
        "Learning curves per training cycle: mean over seeds, 95% t interval across seeds "
        "(cut at the axes), and the test phase's level (square); a blank place: no runs of "
        "that experiment under that reading",
        fontsize=10,
    )
    return figure


def _panel(axis: plt.Axes, mine: pd.DataFrame, colors: dict[str, object]) -> None:
    """One experiment's curves under one reading (``mine``: its rows, at least one)."""
    axis.set_xlabel("training cycle (square: test phase)")
    axis.set_ylim(*Y_LIMITS)
    for condition, lines in mine.groupby("condition", sort=False):
        color = colors[condition]
        axis.plot(lines.cycle, lines["mean"], color=color)
        axis.fill_between(lines.cycle, lines.low, lines.high, alpha=0.2, color=color, linewidth=0)
        after = lines.cycle.max() + 1.5
        axis.plot([lines.cycle.max(), after], [lines["mean"].iloc[-1],
                  lines.test_mean.iloc[0]], ":", color=color)  # fmt: skip
        axis.plot([after], [lines.test_mean.iloc[0]], "s", color=color)
