"""The paper's figures, drawn from run records with seaborn and matplotlib.

- Figs 2-5 (and the load sensitivity): time-to-target histograms, one lettered panel per
  condition (the paper's order) on one shared y axis, training phase blue and test
  phase orange as outlines (seaborn's colour-blind-safe palette) with each phase's mean,
  the seeds of a condition pooled; a missing run's panel says so.
- Steps against the targets' geometry (one point per run).

The learning curves are :mod:`neuroarm.viz.curves`; both share the helpers here.

Every figure is written as PNG and PDF; the functions return the matplotlib Figure so
tests can check its panels and axes.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from neuroarm.runs.records import diverged_mask
from neuroarm.task.schedule import TEST, TRAIN

# seaborn's colour-blind-safe palette: blue and orange for the two phases
PALETTE = sns.color_palette("colorblind")
PHASE_COLORS = {TRAIN: PALETTE[0], TEST: PALETTE[1]}
PHASE_NAMES = {TRAIN: "training", TEST: "test"}
STEPS_LABEL = "time to target [steps of 1 ms]"
DISTANCE_LABEL = "mean distance between consecutive targets [m]"
DIVERGED_COLOR = PALETTE[4]  # apart from both phase colours
TASKS_LABEL = "tasks [% of the phase]"
NOT_RUN = "not run yet"  # an empty panel (the studies' verdict for a condition not run)


def seeds_label(seeds: Sequence[int] | pd.Series) -> str:
    """The seeds a figure pools, for its title: "seed 0", "seeds 0-2" (a run of
    consecutive seeds) or "seeds 0, 2, 5"; "no seeds" for none."""
    unique = sorted({int(s) for s in seeds})
    if not unique:
        return "no seeds"
    if len(unique) == 1:
        return f"seed {unique[0]}"
    if unique == list(range(unique[0], unique[-1] + 1)):
        return f"seeds {unique[0]}-{unique[-1]}"
    return "seeds " + ", ".join(map(str, unique))


def shown_of(seeds: Sequence[int]) -> str:
    """Which seeds a panel pools: "seed 0 only", or "seeds 0-2 pooled"
    (:func:`seeds_label` names them)."""
    if len(set(seeds)) == 1:
        return f"seed {min(seeds)} only"
    return f"{seeds_label(seeds)} pooled"


def panel_letter(index: int) -> str:
    """The letter of the ``index``-th panel (0: "A"), as the paper letters its panels."""
    if not 0 <= index < 26:
        raise ValueError(f"panel letters run A-Z: no letter for panel {index}")
    return chr(ord("A") + index)


def letter_panel(ax: plt.Axes, index: int) -> None:
    """The panel's letter, bold, as its left-hand title (clear of the axis labels)."""
    ax.set_title(panel_letter(index), loc="left", fontweight="bold", fontsize="large")


def phase_counts(tasks: pd.DataFrame, width: int = 100) -> str:
    """A panel's task counts, for its title: "training n=60, test n=1000" (the timed
    tasks of each phase), with the diverged ones named where there are any. A phase's
    count is never split: a line longer than ``width`` characters breaks after its comma."""
    diverged = diverged_mask(tasks)
    lines: list[str] = []
    for phase in (TRAIN, TEST):
        in_phase = tasks.phase == phase
        n, n_diverged = int((in_phase & ~diverged).sum()), int((in_phase & diverged).sum())
        if n or n_diverged:
            part = f"{PHASE_NAMES[phase]} n={n}" + (
                f" ({n_diverged} diverged)" if n_diverged else ""
            )
            if lines and len(lines[-1]) + len(", ") + len(part) <= width:
                lines[-1] += f", {part}"
            else:
                lines.append(part)
    return ",\n".join(lines)


def values_label(name: str, values: Iterable[Any]) -> str:
    """What a figure's runs used of one setting, for its title: ``"<name> <value>"`` when
    they agree, ``"<name> <a> | <b>"`` (sorted) when they do not, ``"<name> none"`` for no
    runs, so a title read from the records names every value in them."""
    unique = sorted({str(value) for value in values})
    return f"{name} {' | '.join(unique) if unique else 'none'}"


def wrapped(text: str, width: int = 100) -> str:
    """``text`` broken into lines of at most ``width`` characters at spaces, keeping its
    own line breaks: a long title stays inside its figure."""
    return "\n".join(textwrap.fill(line, width) for line in text.split("\n"))


# characters of a panel title's line per inch of panel width: the axes are about 0.8 in
# narrower than their panel (the y label) and the panel's letter sits at the left of the
# title's last line, so a line this long stays over its own axes and clear of the letter
PANEL_TITLE_CHARS_PER_INCH = 9
HISTOGRAM_WIDTH = 3.6  # [in] per panel


def title_chars(panel_width: float) -> int:
    """The longest title line [characters] of a panel ``panel_width`` inches wide."""
    return int(panel_width * PANEL_TITLE_CHARS_PER_INCH)


def panel_title(label: str, panel_width: float) -> str:
    """``label`` wrapped to a panel ``panel_width`` inches wide (lines of at most
    :func:`title_chars`): a long condition label runs neither into the next panel nor
    over its own letter."""
    return wrapped(label, title_chars(panel_width))


def set_style() -> None:
    sns.set_theme(style="whitegrid", context="paper", font_scale=1.1)


def save(
    figure: plt.Figure, out_dir: Path, name: str, formats: tuple[str, ...] = ("png", "pdf")
) -> list[Path]:
    """Write ``figure`` as ``name.<format>`` for each format (atomically); close it.

    A PDF gets no creation date, so the same runs give the same bytes (no git churn).
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / f"{name}.{fmt}" for fmt in formats]
    for path in paths:
        partial = path.with_name(f".{path.stem}.tmp{path.suffix}")
        metadata = {"CreationDate": None} if path.suffix == ".pdf" else None
        figure.savefig(partial, dpi=150, bbox_inches="tight", metadata=metadata)
        partial.replace(path)
    plt.close(figure)
    return paths


def panel_grid(n: int, width: float = HISTOGRAM_WIDTH, height: float = 3.8, sharey: bool = False):
    columns = 2 if n == 4 else min(n, 3)  # four panels (Fig 5) as 2 x 2, none left empty
    rows = -(-n // columns)
    figure, axes = plt.subplots(
        rows, columns, figsize=(width * columns, height * rows), squeeze=False, sharey=sharey
    )
    for ax in axes.ravel()[n:]:
        ax.remove()
    return figure, axes.ravel()[:n]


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
                tallest = max(tallest, 100 * counts.max() / len(steps))
                sns.histplot(x=steps, bins=bins, stat="percent", ax=ax, element="step",
                             fill=False, lw=OUTLINE_WIDTHS[phase], color=PHASE_COLORS[phase],
                             label=PHASE_NAMES[phase])  # fmt: skip
        means = phase_means(tasks)
        for phase, mean in means.items():
            ax.axvline(mean, color=PHASE_COLORS[phase], **MEAN_STYLE)
        ax.text(0.97, 0.96, "\n".join(f"{PHASE_NAMES[p]} mean {m:.0f}" for p, m in
                                       means.items()),
                transform=ax.transAxes, ha="right", va="top", fontsize="small")  # fmt: skip
        counts_line = phase_counts(tasks, title_chars(HISTOGRAM_WIDTH))
        heading = f"{heading}\n{counts_line}" if heading else counts_line
    # after seaborn, which sets its own labels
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


def steps_against_distance(frame: pd.DataFrame, r2: dict[str, float]) -> plt.Figure:
    """Mean steps of each run against the mean distance between its consecutive targets:
    one panel per phase, one colour per reading, one marker per experiment; ``r2``: per
    phase column, the R² of a line through Table 1's runs."""
    figure, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True, layout="constrained")
    for ax, (phase, column) in zip(axes, ((TRAIN, "train_mean"), (TEST, "test_mean")), strict=True):
        if frame.empty:
            ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
        else:
            sns.scatterplot(data=frame, x="distance_m", y=column, hue="reading",
                            style="experiment", ax=ax, s=40, legend=ax is axes[-1])  # fmt: skip
        fit = r2.get(column, float("nan"))
        ax.set_title(f"{PHASE_NAMES[phase]} phase (R² over Table 1's runs: {fit:.2f})")
        ax.set_xlabel("")
        ax.set_ylabel("mean time to target [steps]")
    figure.supxlabel(DISTANCE_LABEL)  # one label for both panels: two would run together
    if not frame.empty:  # one legend, beside the data rather than on it
        axes[-1].legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    scales = ", ".join(sorted(set(frame.profile))) or "no"
    figure.suptitle(
        "How much of the time to target is the targets' geometry\n"
        f"one point per run: {scales} scale, {seeds_label(frame.seed)}, no seeds pooled"
    )
    return figure
