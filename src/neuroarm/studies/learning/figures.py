"""learning.png: mean steps per training cycle under one reading, and each condition's
test-phase level beside its curve.

One panel per experiment that has runs under the reading (the default one), in the
paper's order; one line per condition, the mean over seeds of each cycle; the test
phase's mean is drawn as a marker at the cycle after the last, joined to the curve by a
dotted line, so the eye compares it with late training. Every reading's curves, with
each cycle's 95% t interval across seeds, are in ``learning_curves.csv``: with three
seeds that interval spans most of the axis, so drawn it would hide the curves.
"""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
import pandas as pd

from neuroarm.studies.common.experiments import EXPERIMENTS
from neuroarm.studies.common.labels import with_map
from neuroarm.viz.figures import PALETTE, STEPS_LABEL, wrapped

TITLE_WIDTH = 48  # characters per title line: a title stays above its own panel


def seed_counts(counts: pd.Series) -> str:
    """A panel's seeds per line, for its title: "3 seeds", "1 seed", "1-3 seeds per
    line" where its lines differ, "0 seeds" for none."""
    low, high = (int(counts.min()), int(counts.max())) if len(counts) else (0, 0)
    if low == high:
        return f"{low} seed" + ("" if low == 1 else "s")
    return f"{low}-{high} seeds per line"


def learning_figure(curves: pd.DataFrame | None, reading: str) -> plt.Figure:
    """The figure of ``reading``'s rows of :func:`neuroarm.studies.learning.report.curves`
    (with a ``reading`` column); a figure saying "not run yet" without any."""
    mine = pd.DataFrame() if curves is None else curves[curves.reading == reading]
    if mine.empty:
        figure, axis = plt.subplots(figsize=(6, 3))
        axis.text(0.5, 0.5, f"not run yet under {with_map(reading)}", ha="center", va="center")
        axis.set_axis_off()
        return figure
    present = set(mine.experiment)
    experiments = [e.name for e in EXPERIMENTS if e.name in present]  # the paper's order
    columns = min(len(experiments), 3)
    rows = -(-len(experiments) // columns)
    figure, axes = plt.subplots(
        rows, columns, figsize=(5.0 * columns, 4.2 * rows), sharey=True, squeeze=False,
        layout="constrained",
    )  # fmt: skip
    for axis in axes.ravel()[len(experiments) :]:
        axis.set_axis_off()
    for axis, experiment in zip(axes.ravel(), experiments, strict=False):
        lines = mine[mine.experiment == experiment]
        colors = dict(zip(dict.fromkeys(lines.condition), itertools.cycle(PALETTE)))
        _panel(axis, lines, colors)
        scale = f"{int(lines.cycle.max()) + 1} training cycles"
        axis.set_title(wrapped(f"{experiment} ({seed_counts(lines.seeds)}, {scale})",
                               TITLE_WIDTH), fontsize=9)  # fmt: skip
        axis.set_ylabel(f"mean {STEPS_LABEL}")
        axis.legend(fontsize=7, ncol=2, frameon=False, loc="best")
    figure.suptitle(
        f"Learning curves per training cycle under reading {with_map(reading)}: the mean "
        "over seeds,\nand the test phase's level (square); every reading's curves, with "
        "their 95% intervals across seeds, are in learning_curves.csv",
        fontsize=10,
    )
    return figure


def _panel(axis: plt.Axes, mine: pd.DataFrame, colors: dict[str, object]) -> None:
    """One experiment's curves (``mine``: its rows, at least one)."""
    axis.set_xlabel("training cycle (square: test phase)")
    axis.set_ylim(0, 1.05 * max(mine["mean"].max(), mine.test_mean.max()))
    for condition, lines in mine.groupby("condition", sort=False):
        color = colors[condition]
        axis.plot(lines.cycle, lines["mean"], color=color, label=condition)
        after = lines.cycle.max() + 1.5
        axis.plot([lines.cycle.max(), after], [lines["mean"].iloc[-1],
                  lines.test_mean.iloc[0]], ":", color=color)  # fmt: skip
        axis.plot([after], [lines.test_mean.iloc[0]], "s", color=color)
