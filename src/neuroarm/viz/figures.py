"""The paper's figures, drawn from run records with seaborn and matplotlib.

- Fig 1: the block diagram (A: canonical PID; B: OSC + spiking adaptive controller).
- Figs 2-5 (and the load sensitivity): time-to-target histograms, one panel per
  condition, training phase blue and test phase red; a missing run's panel says so.
- Learning curves: time to target against task number with a rolling mean, the
  training phase shaded, one panel per condition: the paper's claim is about learning
  over time, which histograms hide.

Every figure is written as PNG and PDF; the functions return the matplotlib Figure so
tests can check its panels and axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from neuroarm.runs.records import diverged_mask

PHASE_COLORS = {"train": "tab:blue", "test": "tab:red"}
PHASE_NAMES = {"train": "training", "test": "test"}
NOT_RUN = "not run yet"
STEPS_LABEL = "time to target [steps of 1 ms]"
DIVERGED_COLOR = "tab:purple"  # apart from both phase colours
TASKS_LABEL = "tasks [% of the phase]"


def set_style() -> None:
    sns.set_theme(style="whitegrid", context="paper", font_scale=1.1)


def save(figure: plt.Figure, out_dir: Path, name: str) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / f"{name}.png", out_dir / f"{name}.pdf"]
    for path in paths:
        figure.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(figure)
    return paths


def _panel_grid(n: int, width: float = 3.6, height: float = 2.8):
    columns = min(n, 3)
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
            for phase in ("train", "test"):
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
        ax.set_xlabel("task (training, then test)")
        ax.set_ylabel(STEPS_LABEL)
        ax.set_ylim(0, max_steps * 1.05)
        if tasks is None or tasks.empty:
            ax.text(0.5, 0.5, NOT_RUN, ha="center", va="center", transform=ax.transAxes)
            continue
        order = np.arange(len(tasks))
        n_train = int((tasks.phase == "train").sum())
        if n_train:
            ax.axvspan(-0.5, n_train - 0.5, color=PHASE_COLORS["train"], alpha=0.08)
        diverged = diverged_mask(tasks).to_numpy()
        for phase in ("train", "test"):
            mask = (tasks.phase == phase).to_numpy() & ~diverged
            ax.scatter(order[mask], tasks.steps[mask], s=4, color=PHASE_COLORS[phase],
                       alpha=0.3, label=PHASE_NAMES[phase])  # fmt: skip
        if diverged.any():
            ax.scatter(order[diverged], tasks.steps[diverged], s=30, marker="x",
                       color=DIVERGED_COLOR, label="diverged (at its step)")  # fmt: skip
        rolling = tasks.steps.where(~diverged).rolling(window, min_periods=1).mean()
        ax.plot(order, rolling, color="black", linewidth=1.2, label=f"mean of last {window}")
        ax.legend(loc="lower right", fontsize="small", framealpha=0.9)
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def _box(ax, xy, text, width=0.17, height=0.14, color="#dde8f5"):
    x, y = xy
    ax.add_patch(
        FancyBboxPatch((x - width / 2, y - height / 2), width, height,
                       boxstyle="round,pad=0.01", facecolor=color, edgecolor="black")
    )  # fmt: skip
    ax.text(x, y, text, ha="center", va="center", fontsize=9)


def _arrow(ax, start, end, text=""):
    ax.add_patch(
        FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12, lw=1.2, color="black")
    )
    if text:
        ax.text((start[0] + end[0]) / 2, (start[1] + end[1]) / 2 + 0.03, text,
                ha="center", fontsize=8)  # fmt: skip


def _feedback(ax, x_from, y_from, x_to, y_to, y_low, text):
    """An elbow line from below one box back up into another, arrow at the end."""
    ax.plot([x_from, x_from, x_to, x_to], [y_from, y_low, y_low, y_low], color="black", lw=1.2)
    _arrow(ax, (x_to, y_low), (x_to, y_to))
    ax.text((x_from + x_to) / 2, y_low + 0.03, text, ha="center", fontsize=8)


def block_diagram() -> plt.Figure:
    """Fig 1. A: canonical PID on the arm. B: OSC (PD) + spiking network (integral)."""
    figure, (ax_a, ax_b) = plt.subplots(2, 1, figsize=(9, 6.5))
    for ax, title in (
        (ax_a, "A: canonical PID controller"),
        (ax_b, "B: OSC + spiking neural network adaptive controller"),
    ):
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.axis("off")
        ax.set_title(title, loc="left")  # fmt: skip
    # A
    _box(ax_a, (0.08, 0.55), "target\nx*")
    _box(ax_a, (0.42, 0.82), "P: Kp e")
    _box(ax_a, (0.42, 0.55), "I: Ki ∫e dt")
    _box(ax_a, (0.42, 0.28), "D: Kd ė")
    _box(ax_a, (0.68, 0.55), "Σ", width=0.07)
    _box(ax_a, (0.9, 0.55), "arm\n+ load", color="#f5e3dd")
    for y in (0.82, 0.55, 0.28):
        _arrow(ax_a, (0.165, 0.55), (0.335, y), "e" if y == 0.82 else "")
        _arrow(ax_a, (0.505, y), (0.645, 0.55))
    _arrow(ax_a, (0.715, 0.55), (0.815, 0.55), "u")
    _feedback(ax_a, 0.9, 0.48, 0.08, 0.48, 0.1, "feedback x, ẋ")
    # B
    _box(ax_b, (0.08, 0.7), "target\nx*")
    _box(ax_b, (0.36, 0.7), "OSC (PD)\nKp=200, null-space Kd=10", width=0.26)
    _box(ax_b, (0.36, 0.3), "SNN: LIF ensembles\nPES-learned decoders", width=0.26,
         color="#e5f5dd")  # fmt: skip
    _box(ax_b, (0.68, 0.55), "Σ", width=0.07)
    _box(ax_b, (0.9, 0.55), "Jaco2 (MuJoCo)\n+ unmodelled load", width=0.19, color="#f5e3dd")
    _arrow(ax_b, (0.165, 0.7), (0.23, 0.7))
    _arrow(ax_b, (0.49, 0.7), (0.645, 0.57), "u_osc")
    _arrow(ax_b, (0.49, 0.3), (0.645, 0.53), "u_adapt")
    _arrow(ax_b, (0.36, 0.63), (0.36, 0.37), "training signal")
    _arrow(ax_b, (0.715, 0.55), (0.805, 0.55), "u")
    _feedback(
        ax_b, 0.9, 0.48, 0.08, 0.63, 0.08, "feedback x, ẋ to the OSC; q, q̇ (scaled) to the SNN"
    )
    _arrow(ax_b, (0.36, 0.08), (0.36, 0.23))
    figure.tight_layout()
    return figure
