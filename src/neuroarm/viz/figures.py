"""The paper's figures, drawn from run records with seaborn and matplotlib.

- Steps against the targets' geometry (one point per run);
- the helpers every figure shares: labels, panel letters and titles, the phases'
  colours, the panel grid, and :func:`save`.

The histograms of Figs 2-5 are :mod:`neuroarm.viz.histograms`, the learning curves
:mod:`neuroarm.viz.curves`.

Every figure is written as PNG and PDF; the functions return the matplotlib Figure so
tests can check its panels and axes.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns

from neuroarm.recording.records import diverged_mask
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
