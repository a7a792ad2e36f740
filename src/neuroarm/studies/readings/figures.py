"""Pictures of the readings study: verdict heatmap and factor sensitivity."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch
from scipy import stats

from neuroarm.studies.common import verdicts as v
from neuroarm.viz.figures import seeds_label

# each verdict's code in the heatmap and its colour (the verdicts' colour-blind-safe one)
VERDICT_CODES = {
    verdict: (code, v.COLOURS[verdict])
    for code, verdict in enumerate((v.REPRODUCED, v.DIRECTION, v.NOT_REPRODUCED, v.DIVERGED,
                                    v.NOT_RUN))
}  # fmt: skip


def verdict_heatmap(ranking: pd.DataFrame, claim_ids: list[str]) -> plt.Figure:
    """Reading x fit-set claim, coloured by the pooled verdict; best reading on top."""
    codes = np.array(
        [
            [VERDICT_CODES.get(verdict, VERDICT_CODES[v.NOT_RUN])[0] for verdict in verdicts]
            for verdicts in ranking[[f"{c}: verdict" for c in claim_ids]].to_numpy()
        ]
    ).reshape(len(ranking), len(claim_ids))
    colours = ListedColormap([colour for _, colour in VERDICT_CODES.values()])
    height = max(3.0, 1.2 + 0.22 * len(ranking))
    fig, ax = plt.subplots(figsize=(9, height), layout="constrained")
    ax.imshow(codes, cmap=colours, vmin=-0.5, vmax=len(VERDICT_CODES) - 0.5, aspect="auto")
    ax.grid(False)
    ax.set_xticks(range(len(claim_ids)), claim_ids, rotation=40, ha="right", fontsize=8)
    labels = [  # a reading runs in several stages: the stage and scale tell its rows apart
        f"{r.reading} ({r.stage.removeprefix('readings_')}, {r.profile}, "
        f"{r.seeds} seed{'' if r.seeds == 1 else 's'}) [{r.score}]"
        for r in ranking.itertuples()
    ]
    ax.set_yticks(range(len(ranking)), labels, fontsize=7)
    ax.set_title("Fit-set verdicts per reading (each row: its seeds pooled) [score]")
    handles = [Patch(color=c, label=name) for name, (_, c) in VERDICT_CODES.items()]
    fig.legend(handles=handles, loc="outside lower center", ncols=5, fontsize=8)
    return fig


LEVEL_ORDER = ("gravity x1", "gravity x2", "gravity x3", "gravity x4", "point mass 1 kg",
               "spec", "mid", "tight")  # fmt: skip


def level_order(level: str) -> tuple[int, str]:
    """Known levels in the design's order (weakest load first, widest region first)."""
    return (LEVEL_ORDER.index(level), "") if level in LEVEL_ORDER else (len(LEVEL_ORDER), level)


def mean_and_halfwidth(values: np.ndarray) -> tuple[float, float]:
    """Mean over seeds and the half-width of its 95% t interval (0 for one seed)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if len(values) < 2:
        return (float(values.mean()) if len(values) else float("nan")), 0.0
    sem = values.std(ddof=1) / np.sqrt(len(values))
    return float(values.mean()), float(stats.t.ppf(0.975, len(values) - 1) * sem)


GROUP_SPREAD = 0.5  # the groups of one level sit side by side over this width [levels]


def bounded_bar(mean: float, half: float, low: float, high: float) -> tuple[float, float]:
    """(below, above): the lengths of a mean's error bar, its ends cut at what the
    quantity can be, [low, high]."""
    return mean - max(mean - half, low), min(mean + half, high) - mean


def sensitivity(per_seed: pd.DataFrame, published_test_mean: float) -> plt.Figure:
    """Each factor's effect on the lr-0 timeout rate and the lr-5e-5 test mean, one pair
    of rows per study (the network's input).

    ``per_seed``: one row per reading and seed with columns ``study``, ``factor``,
    ``level``, ``group`` (the points a marker belongs to), ``stage`` and ``profile``
    (named in the title), ``seed``, ``timeouts_lr0`` [%], ``test_mean_lr5e-5`` [steps]
    and ``max_steps`` (the runs' timeout [steps]). Each factor's levels are categories:
    each group's points are markers, side by side, never joined by a line. A point is
    the mean over seeds with its 95% t interval, cut at what the quantity can be (0-100%
    of tasks; 1 step to the timeout); the dotted line is the paper's Fig 5 D test mean,
    ``published_test_mean`` [steps].
    """
    studies = list(dict.fromkeys(per_seed.study))
    width = max(per_seed.groupby("study").factor.nunique().max(), 1)
    timeout = float(per_seed.max_steps.max())
    metrics = [("timeouts_lr0", "lr 0: timeouts [%]", (0.0, 100.0)),
               ("test_mean_lr5e-5", "lr 5e-5: test mean [steps]", (1.0, timeout))]  # fmt: skip
    rows = len(metrics) * len(studies)
    fig, axes = plt.subplots(
        rows, width, figsize=(4.5 * width, 3.3 * rows), squeeze=False, layout="constrained"
    )
    for block, study in enumerate(studies):
        of_study = per_seed[per_seed.study == study]
        factors = list(dict.fromkeys(of_study.factor))
        for col in range(len(factors), width):
            for row in range(len(metrics)):
                axes[block * len(metrics) + row, col].set_visible(False)
        for col, factor in enumerate(factors):
            mine = of_study[of_study.factor == factor]
            levels = sorted(dict.fromkeys(mine.level), key=level_order)
            groups = sorted(dict.fromkeys(mine.group), key=level_order)
            offsets = np.linspace(-GROUP_SPREAD / 2, GROUP_SPREAD / 2, len(groups) + 2)[1:-1]
            for row, (metric, label, (low, high)) in enumerate(metrics):
                ax = axes[block * len(metrics) + row, col]
                for group, offset in zip(groups, offsets, strict=True):
                    points = mine[mine.group == group]
                    xs, ys, below, above = [], [], [], []
                    for i, level in enumerate(levels):
                        values = points[points.level == level][metric].to_numpy()
                        if len(values):
                            mean, half = mean_and_halfwidth(values)
                            down, up = bounded_bar(mean, half, low, high)
                            xs.append(i + offset)
                            ys.append(mean)
                            below.append(down)
                            above.append(up)
                    ax.errorbar(xs, ys, yerr=[below, above], marker="o", ls="", capsize=3,
                                label=str(group))  # fmt: skip
                ax.set_xticks(range(len(levels)), levels, rotation=30, ha="right", fontsize=8)
                ax.set_xlim(-0.6, len(levels) - 0.4)
                ax.set_ylim(low - 0.05 * (high - low), high + 0.05 * (high - low))
                ax.set_ylabel(label)
                if row == 0:
                    ax.set_title(f"{study}\n{factor}", fontsize=9)
                if metric == "test_mean_lr5e-5":
                    ax.axhline(published_test_mean, color="k", ls=":", lw=1)
                ax.legend(fontsize=7)
    stages = " and ".join(dict.fromkeys(per_seed.stage))
    scales = ", ".join(sorted(set(per_seed.profile)))
    fig.suptitle(
        f"Sensitivity of the readings ({stages}; {scales} scale; mean over "
        f"{seeds_label(per_seed.seed)}, 95% t interval cut at what is possible; dotted: "
        "the paper's Fig 5 D test mean)"
    )
    return fig
