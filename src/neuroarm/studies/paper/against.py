"""The paper against us in one figure: every published number beside ours, from the
comparison's rows (``comparison.csv``).

Each number is a row: the published value as a black mark (a bar for an interval, a
caret for a bound), ours as a dot with the seeds' standard deviation, the method's 95%
prediction interval as a grey band, the dot coloured by its verdict (the Okabe-Ito
colour-blind-safe palette). Steps, percentages and p values have a panel each.
"""

from __future__ import annotations

import re

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from neuroarm.studies.common import verdicts as v

NUMBER = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"
PAIR = re.compile(rf"^({NUMBER})-({NUMBER})")
SPREAD = re.compile(rf"^({NUMBER}) ± ({NUMBER})$")
PREDICTION = re.compile(rf"\(({NUMBER})-({NUMBER}), n=")
# the published claims in words that set a level of the timeout rate [%]
WORDS = {"every task at 2000": (99.0, ">"), "not completed, peak at 2000": (50.0, ">")}
PANELS = ("steps", "%", "p")


def published_mark(text: str) -> tuple[float, float, str]:
    """(low, high, kind) of a published value: kind ``point``, ``interval``, ``above``
    (at least) or ``below`` (at most); NaN where it is no number."""
    text = str(text).strip()
    if text in WORDS:
        level, _ = WORDS[text]
        return level, level, "above"
    bound = re.match(rf"^([<>])\s*({NUMBER})$", text)
    if bound:
        value = float(bound[2])
        return value, value, "below" if bound[1] == "<" else "above"
    pair = PAIR.match(text)
    if pair:
        low, high = sorted((float(pair[1]), float(pair[2])))
        return low, high, "interval"
    about = re.match(rf"^~?\s*({NUMBER})$", text)
    if about:
        value = float(about[1])
        return value, value, "point"
    return np.nan, np.nan, "none"


def panel_of(quantity: str) -> str:
    """Which panel a number goes in, by its unit."""
    if quantity.endswith(" p") or quantity == "t-test p":
        return "p"
    return "%" if "[%]" in quantity else "steps"


def points(rows: pd.DataFrame) -> pd.DataFrame:
    """One row per published number: label, panel, the published mark, ours (the seeds'
    mean and sd, or the pooled value), the prediction interval and the verdict."""
    out = []
    for row in rows.itertuples():
        low, high, kind = published_mark(row.published)
        spread = SPREAD.match(str(row.spread)) if isinstance(row.spread, str) else None
        try:
            pooled = float(row.ours)
        except ValueError:
            pooled = np.nan  # a diverged run: no number
        ours, sd = (float(spread[1]), float(spread[2])) if spread else (pooled, 0.0)
        if panel_of(row.quantity) == "p":
            ours, sd = pooled, 0.0  # the pooled test's p; the seeds' mean of p says little
        prediction = PREDICTION.search(str(row.prediction))
        where = str(row.where).removeprefix("text on ")
        quantity = re.sub(r" \[[^\]]*\]", "", row.quantity)
        if str(row.id).startswith("lr_"):  # Fig 3's numbers differ by their learning rate
            quantity = f"lr {row.id.split('_')[1]}: {quantity}"
        out.append({
            "label": f"{where}: {quantity}",
            "panel": panel_of(row.quantity),
            "published_low": low, "published_high": high, "published_kind": kind,
            "ours": ours, "ours_sd": sd,
            "prediction_low": float(prediction[1]) if prediction else np.nan,
            "prediction_high": float(prediction[2]) if prediction else np.nan,
            "verdict": row.verdict,
        })  # fmt: skip
    return pd.DataFrame(out)


def figure(frame: pd.DataFrame, title: str) -> plt.Figure:
    """The figure of :func:`points`' rows, one panel per unit, rows top to bottom."""
    panels = [p for p in PANELS if (frame.panel == p).any()]
    heights = [max(int((frame.panel == p).sum()), 2) for p in panels]
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(9, 0.26 * sum(heights) + 1.6 * len(panels)),
        gridspec_kw={"height_ratios": heights}, squeeze=False, layout="constrained",
    )  # fmt: skip
    for ax, panel in zip(axes[:, 0], panels, strict=True):
        mine = frame[frame.panel == panel].reset_index(drop=True)
        y = np.arange(len(mine))[::-1]
        for yi, row in zip(y, mine.itertuples(), strict=True):
            if np.isfinite(row.prediction_low):
                ax.plot([row.prediction_low, row.prediction_high], [yi, yi], color="0.85",
                        lw=7, solid_capstyle="butt", zorder=1)  # fmt: skip
            if row.published_kind == "interval":
                ax.plot([row.published_low, row.published_high], [yi, yi], color="k", lw=2.5,
                        zorder=2)  # fmt: skip
            elif row.published_kind != "none":
                marker = {"point": "|", "above": ">", "below": "<"}[row.published_kind]
                ax.plot(row.published_low, yi, marker=marker, color="k", ms=10, mew=2, zorder=2)
            colour = v.COLOURS.get(row.verdict, "#999999")
            if np.isfinite(row.ours):
                ax.errorbar(row.ours, yi, xerr=row.ours_sd, fmt="o", color=colour, ms=6,
                            capsize=2, zorder=3)  # fmt: skip
            else:
                ax.text(0.99, yi, row.verdict, color=colour, ha="right", va="center",
                        transform=ax.get_yaxis_transform(), fontsize=8)  # fmt: skip
        ax.set_yticks(y, mine.label, fontsize=7)
        ax.set_ylim(-0.7, len(mine) - 0.3)
        if panel == "steps":
            ax.set_xlim(left=0)  # a prediction interval of few seeds can reach below 0
        if panel == "p":
            ax.set_xscale("log")
            ax.axvline(0.05, color="k", ls=":", lw=1)
        ax.set_xlabel({"steps": "time to target [steps of 1 ms]", "%": "[%]",
                       "p": "t-test p (log; dotted: 0.05)"}[panel])  # fmt: skip
    shown = [k for k in v.COLOURS if (frame.verdict == k).any()]
    handles = [plt.Line2D([], [], color=v.COLOURS[k], marker="o", ls="", label=k) for k in shown]
    paper = plt.Line2D([], [], color="k", marker="|", ls="", ms=10, mew=2, label="the paper")
    band = plt.Line2D([], [], color="0.85", lw=7, label="95% prediction interval")
    handles += [paper, band]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(f"The paper against us: every published number\n{title}", fontsize=10)
    return fig
