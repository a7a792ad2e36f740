"""The paper against us in one figure: every published number beside ours, from the
comparison's rows (``comparison.csv``).

Each number is a row: the published value as a black mark (a bar for an interval, a
triangle for a bound: pointing right, at least; left, at most), ours as a marker with
the seeds' standard deviation cut at what the quantity can be (steps at 1 and the
timeout, a percentage of tasks at 0 and 100, a relative difference at 100%), and the
method's 95% prediction interval as a grey band, hatched where it is uninformative
(it counts neither way). Each verdict has its colour (Okabe-Ito, colour-blind safe) and
its marker shape. Steps, percentages and p values have a panel each. Where the rows
carry the causes study's cause column, each row's measured cause stands on the right, in
a few words (:func:`~neuroarm.studies.causes.words.short_cause`).
"""

from __future__ import annotations

import re

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import Patch

from neuroarm.studies.causes.words import short_cause
from neuroarm.studies.common import prediction as predict
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.prediction import UNINFORMATIVE

NUMBER = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"
PAIR = re.compile(rf"^({NUMBER})-({NUMBER})")
SPREAD = re.compile(rf"^({NUMBER}) ± ({NUMBER})$")
PREDICTION = re.compile(rf"\(({NUMBER})-({NUMBER}), n=")
# the published claims in words that set a level of the timeout rate [%]
WORDS = {"every task at 2000": (99.0, ">"), "not completed, peak at 2000": (50.0, ">")}
PANELS = ("steps", "%", "p")
BAND, HATCHED = "0.82", "0.93"  # an informative prediction interval; an uninformative one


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


def scale_of(quantity: str) -> str:
    """The scale (:data:`~neuroarm.studies.common.prediction.SCALES`) of a comparison
    row's quantity: steps, a p, a percentage of tasks, or else a relative difference of
    two phases or sizes."""
    panel = panel_of(quantity)
    if panel == "steps":
        return predict.STEPS
    if panel == "p":
        return predict.P_VALUE
    return predict.PERCENT if "timeouts" in quantity or "reached" in quantity else predict.RELATIVE


def points(rows: pd.DataFrame, max_steps: float) -> pd.DataFrame:
    """One row per published number: label, panel, the published mark, ours (the seeds'
    mean and sd, or the pooled value) with the sd's ends cut at what the quantity can be
    (:func:`~neuroarm.studies.common.prediction.possible_range` of :func:`scale_of`)
    (the runs' timeout ``max_steps``), the prediction interval, whether it is
    uninformative, the verdict, and its cause in a few words ("" without a cause column)."""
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
        bottom, top = predict.possible_range(scale_of(row.quantity), max_steps)
        prediction = PREDICTION.search(str(row.prediction))
        cause = getattr(row, "cause", "")  # the default reading's rows alone carry one
        where = str(row.where).removeprefix("text on ")
        quantity = re.sub(r" \[[^\]]*\]", "", row.quantity)
        if str(row.id).startswith("lr_"):  # Fig 3's numbers differ by their learning rate
            quantity = f"lr {row.id.split('_')[1]}: {quantity}"
        out.append({
            "label": f"{where}: {quantity}",
            "panel": panel_of(row.quantity),
            "published_low": low, "published_high": high, "published_kind": kind,
            "ours": ours,
            "ours_low": max(ours - sd, bottom), "ours_high": min(ours + sd, top),
            "prediction_low": float(prediction[1]) if prediction else np.nan,
            "prediction_high": float(prediction[2]) if prediction else np.nan,
            "uninformative": str(row.prediction).startswith(UNINFORMATIVE),
            "verdict": row.verdict,
            "cause": short_cause(cause if isinstance(cause, str) else ""),
        })  # fmt: skip
    return pd.DataFrame(out)


MARKS = {"point": "|", "above": ">", "below": "<"}
MARK_NAMES = {
    "point": "the paper", "interval": "the paper's interval",
    "above": "the paper: at least", "below": "the paper: at most",
}  # fmt: skip


def figure(frame: pd.DataFrame, title: str) -> plt.Figure:
    """The figure of :func:`points`' rows, one panel per unit, rows top to bottom."""
    panels = [p for p in PANELS if (frame.panel == p).any()]
    heights = [max(int((frame.panel == p).sum()), 2) for p in panels]
    with_causes = bool(frame.cause.astype(bool).any())
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(12 if with_causes else 9, 0.26 * sum(heights) + 1.6 * len(panels)),
        gridspec_kw={"height_ratios": heights}, squeeze=False, layout="constrained",
    )  # fmt: skip
    for ax, panel in zip(axes[:, 0], panels, strict=True):
        mine = frame[frame.panel == panel].reset_index(drop=True)
        y = np.arange(len(mine))[::-1]
        for yi, row in zip(y, mine.itertuples(), strict=True):
            if np.isfinite(row.prediction_low):
                ax.fill_between([row.prediction_low, row.prediction_high], yi - 0.22, yi + 0.22,
                                facecolor=HATCHED if row.uninformative else BAND, lw=0,
                                hatch="////" if row.uninformative else None,
                                edgecolor="0.7", zorder=1)  # fmt: skip
            if row.published_kind == "interval":
                ax.plot([row.published_low, row.published_high], [yi, yi], color="k", lw=2.5,
                        zorder=2)  # fmt: skip
            elif row.published_kind != "none":
                ax.plot(row.published_low, yi, marker=MARKS[row.published_kind], color="k",
                        ms=10 if row.published_kind == "point" else 8, mew=2, ls="",
                        zorder=2)  # fmt: skip
            colour = v.COLOURS.get(row.verdict, v.COLOURS[v.NOT_RUN])
            if np.isfinite(row.ours):
                ax.plot([row.ours_low, row.ours_high], [yi, yi], color=colour, lw=1.2, zorder=3)
                ax.plot(row.ours, yi, marker=v.MARKERS.get(row.verdict, "o"), color=colour,
                        ms=6, ls="", zorder=4)  # fmt: skip
            else:
                ax.text(0.99, yi, row.verdict, color=colour, ha="right", va="center",
                        transform=ax.get_yaxis_transform(), fontsize=8)  # fmt: skip
        ax.set_yticks(y, mine.label, fontsize=7)
        ax.set_ylim(-0.7, len(mine) - 0.3)
        if with_causes:
            causes = ax.twinx()
            causes.set_ylim(ax.get_ylim())
            causes.set_yticks(y, mine.cause, fontsize=6, color="0.3")
            causes.tick_params(length=0)
        if panel == "steps":
            ax.set_xlim(left=0)
        if panel == "p":
            ax.set_xscale("log")
            ax.axvline(0.05, color="k", ls=":", lw=1)
        ax.set_xlabel({"steps": "time to target [steps of 1 ms]", "%": "[%]",
                       "p": "t-test p (log; dotted: 0.05)"}[panel])  # fmt: skip
    fig.legend(handles=_legend(frame), loc="outside lower center", ncol=3, fontsize=8,
               frameon=False)  # fmt: skip
    fig.suptitle(f"The paper against us: every published number\n{title}", fontsize=10)
    return fig


def _legend(frame: pd.DataFrame) -> list[plt.Artist]:
    """An entry for every verdict, published mark and band the figure shows."""
    handles = [
        plt.Line2D([], [], color=v.COLOURS[k], marker=v.MARKERS[k], ls="-", lw=1.2,
                   label=f"ours, {k} (bar: the seeds' sd)")
        for k in v.COLOURS if (frame.verdict == k).any()
    ]  # fmt: skip
    for kind, name in MARK_NAMES.items():
        if (frame.published_kind == kind).any():
            style = {"ls": "-", "lw": 2.5} if kind == "interval" else {
                "marker": MARKS[kind], "ls": "", "ms": 8, "mew": 2}  # fmt: skip
            handles.append(plt.Line2D([], [], color="k", label=name, **style))
    banded = frame[np.isfinite(frame.prediction_low)]
    if (~banded.uninformative).any():
        handles.append(Patch(color=BAND, label="95% prediction interval"))
    if banded.uninformative.any():
        handles.append(Patch(facecolor=HATCHED, edgecolor="0.7", hatch="////",
                             label="uninformative interval (counts neither way)"))  # fmt: skip
    return handles
