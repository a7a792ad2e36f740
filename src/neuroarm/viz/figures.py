"""The paper's figures, drawn from run records with seaborn and matplotlib.

- Figs 2-5 (and the load sensitivity): time-to-target histograms, one panel per
  condition, training phase blue and test phase red; a missing run's panel says so.
- Learning curves: time to target against task number with a rolling mean, the
  training phase shaded, one panel per condition: the paper's claim is about learning
  over time, which histograms hide.

Every figure is written as PNG and PDF; the functions return the matplotlib Figure so
tests can check its panels and axes.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns

from neuroarm.runs.records import diverged_mask
from neuroarm.task.schedule import TEST, TRAIN

PHASE_COLORS = {TRAIN: "tab:blue", TEST: "tab:red"}
PHASE_NAMES = {TRAIN: "training", TEST: "test"}
STEPS_LABEL = "time to target [steps of 1 ms]"
DIVERGED_COLOR = "tab:purple"  # apart from both phase colours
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
    """Which seed a one-run panel shows, of the seeds its condition has: "seed 0 only",
    or "seed 0 of seeds 0-2" (the lowest; :func:`seeds_label` names them)."""
    lowest = min(seeds)
    if len(set(seeds)) == 1:
        return f"seed {lowest} only"
    return f"seed {lowest} of {seeds_label(seeds)}"


def values_label(name: str, values: Iterable[Any]) -> str:
    """What a figure's runs used of one setting, for its title: ``"<name> <value>"`` when
    they agree, ``"<name> <a> | <b>"`` (sorted) when they do not, ``"<name> none"`` for no
    runs, so a title read from the records names every value in them."""
    unique = sorted({str(value) for value in values})
    return f"{name} {' | '.join(unique) if unique else 'none'}"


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


def _panel_grid(n: int, width: float = 3.6, height: float = 2.8):
    columns = 2 if n == 4 else min(n, 3)  # four panels (Fig 5) as 2 x 2, none left empty
    rows = -(-n // columns)
    figure, axes = plt.subplots(
        rows, columns, figsize=(width * columns, height * rows), squeeze=False
    )
    for ax in axes.ravel()[n:]:
        ax.remove()
    return figure, axes.ravel()[:n]


def histograms(
    title: str,
    panels: Sequence[tuple[str, pd.DataFrame | None]],
    max_steps: int = 2000,
    bin_width: int = 100,
) -> plt.Figure:
    """One histogram panel per (label, tasks); tasks None marks a condition not run."""
    figure, axes = _panel_grid(len(panels))
    bins = np.arange(0, max_steps + bin_width, bin_width)
    for ax, (label, tasks) in zip(axes, panels, strict=True):
        if tasks is None or tasks.empty:
            ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
        else:
            diverged = diverged_mask(tasks)
            timed = tasks[~diverged]
            for phase in (TRAIN, TEST):
                steps = timed.loc[timed.phase == phase, "steps"]
                n_diverged = int((diverged & (tasks.phase == phase)).sum())
                if len(steps):
                    sns.histplot(
                        x=steps,
                        bins=bins,
                        stat="percent",  # of the phase's tasks: 60 training vs 1000 test
                        ax=ax,
                        color=PHASE_COLORS[phase],
                        alpha=0.5,
                        label=f"{PHASE_NAMES[phase]} (n={len(steps)})"
                        + (f", {n_diverged} diverged" if n_diverged else ""),
                    )
            ax.legend(loc="upper center", fontsize="small")
        # after seaborn, which sets its own labels
        ax.set_title(label)
        ax.set_xlabel(STEPS_LABEL)
        ax.set_ylabel(TASKS_LABEL)
        ax.set_xlim(0, max_steps + bin_width)
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def learning_curves(
    title: str,
    panels: Sequence[tuple[str, pd.DataFrame | None]],
    window: int = 20,
    max_steps: int = 2000,
    width: float = 4.2,
) -> plt.Figure:
    """Time to target against task number, with a rolling mean; training shaded."""
    figure, axes = _panel_grid(len(panels), width=width, height=3.2)
    for ax, (label, tasks) in zip(axes, panels, strict=True):
        ax.set_title(label)
        _learning_curve(ax, tasks, window, max_steps)
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def learning_curve_with_activity(
    title: str, tasks: pd.DataFrame, window: int = 20, width: float = 9.0
) -> plt.Figure:
    """A run's learning curve and, below it when the run counted them, the network's
    spikes per step of each task (``neuroarm.adaptation.activity``)."""
    has_activity = "spikes_per_step" in tasks and tasks.spikes_per_step.notna().any()
    if not has_activity:
        return learning_curves(title, [("learning curve", tasks)], window=window, width=width)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(width, 6.0), sharex=True)
    top.set_title("learning curve")
    _learning_curve(top, tasks, window)
    top.set_xlabel("")
    _shade_training(bottom, tasks)
    order = np.arange(len(tasks))
    for phase in (TRAIN, TEST):
        mask = (tasks.phase == phase).to_numpy()
        bottom.scatter(order[mask], tasks.spikes_per_step[mask], s=4,
                       color=PHASE_COLORS[phase], alpha=0.5, label=PHASE_NAMES[phase])  # fmt: skip
    bottom.set_ylabel("spikes per step (task mean)")
    bottom.set_xlabel("task (training, then test)")
    bottom.set_ylim(bottom=0)
    bottom.legend(loc="lower right", fontsize="small", framealpha=0.9)
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def _shade_training(ax: plt.Axes, tasks: pd.DataFrame) -> None:
    n_train = int((tasks.phase == TRAIN).sum())
    if n_train:
        ax.axvspan(-0.5, n_train - 0.5, color=PHASE_COLORS[TRAIN], alpha=0.08)


def _learning_curve(
    ax: plt.Axes, tasks: pd.DataFrame | None, window: int, max_steps: int = 2000
) -> None:
    ax.set_xlabel("task (training, then test)")
    ax.set_ylabel(STEPS_LABEL)
    ax.set_ylim(0, max_steps * 1.05)
    if tasks is None or tasks.empty:
        ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
        return
    order = np.arange(len(tasks))
    _shade_training(ax, tasks)
    diverged = diverged_mask(tasks).to_numpy()
    for phase in (TRAIN, TEST):
        mask = (tasks.phase == phase).to_numpy() & ~diverged
        ax.scatter(order[mask], tasks.steps[mask], s=4, color=PHASE_COLORS[phase],
                   alpha=0.3, label=PHASE_NAMES[phase])  # fmt: skip
    if diverged.any():
        ax.scatter(order[diverged], tasks.steps[diverged], s=30, marker="x",
                   color=DIVERGED_COLOR, label="diverged (at its step)")  # fmt: skip
    rolling = tasks.steps.where(~diverged).rolling(window, min_periods=1).mean()
    ax.plot(order, rolling, color="black", linewidth=1.2, label=f"mean of last {window}")
    ax.legend(loc="lower right", fontsize="small", framealpha=0.9)


def steps_against_distance(frame: pd.DataFrame, r2: dict[str, float]) -> plt.Figure:
    """Mean steps of each run against the mean distance between its consecutive targets:
    one panel per phase, one colour per reading, one marker per experiment; ``r2``: per
    phase column, the R² of a line through Table 1's runs."""
    figure, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, (phase, column) in zip(axes, ((TRAIN, "train_mean"), (TEST, "test_mean")), strict=True):
        if frame.empty:
            ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
        else:
            sns.scatterplot(data=frame, x="distance_m", y=column, hue="reading",
                            style="experiment", ax=ax, s=40, legend=ax is axes[-1])  # fmt: skip
        fit = r2.get(column, float("nan"))
        ax.set_title(f"{PHASE_NAMES[phase]} phase (R² over Table 1's runs: {fit:.2f})")
        ax.set_xlabel("mean distance between consecutive targets [m]")
        ax.set_ylabel("mean time to target [steps]")
    if not frame.empty:  # one legend, beside the data rather than on it
        axes[-1].legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    scales = ", ".join(sorted(set(frame.profile))) or "no"
    figure.suptitle(
        "How much of the time to target is the targets' geometry\n"
        f"one point per run: {scales} scale, {seeds_label(frame.seed)}, no seeds pooled"
    )
    figure.tight_layout()
    return figure
