"""The method's 95% prediction interval for a new draw (``prediction_rule.md``).

Another question than the verdict's: not "does our number land near theirs?" but
"could the published number have come from this method with another draw of the targets
and the network?". From the per-seed values x_1 ... x_n of one number (each seed judged
alone), the interval for one new draw is

    mean(x) ± t(0.975, n - 1) sd(x) sqrt(1 + 1/n)         (sd with n - 1)

on log10 for a p value. A published p given as a class (``<0.05``) is instead answered by
how many seeds fall on its side. Fig 2's deficit has a second interval, from draws whose
2500- and 5000-neuron runs do not share their targets (:func:`unpaired_deficit_cell`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from neuroarm.runs.records import STATUS_DIVERGED
from neuroarm.studies.common.experiments import ConditionRuns
from neuroarm.studies.common.stats import CONFIDENCE, Estimate

MIN_SEEDS = 3


@dataclass(frozen=True)
class Target:
    """What a published number is, for the prediction column: a value (``log``: compared
    on log10, a p value), a p class (``"<0.05"``), or nothing to predict (a bound)."""

    value: float | None = None
    log: bool = False
    p_class: str | None = None


def prediction_interval(values: list[float]) -> Estimate | None:
    """The 95% prediction interval for one new value (None below MIN_SEEDS values)."""
    x = np.asarray([v for v in values if np.isfinite(v)], dtype=float)
    n = len(x)
    if n < MIN_SEEDS:
        return None
    mean = float(x.mean())
    half = stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1) * x.std(ddof=1) * math.sqrt(1 + 1 / n)
    return Estimate(mean, mean - half, mean + half)


def prediction_cell(values: list[float], target: Target | None) -> str:
    """The comparison's ``prediction`` cell for one number's per-seed values."""
    if target is None or (target.value is None and target.p_class is None):
        return ""
    finite = [v for v in values if np.isfinite(v)]
    n = len(finite)
    if target.p_class is not None:
        below = target.p_class.startswith("<")
        k = sum((p < 0.05) == below for p in finite)
        return f"{k} of {n} on the published side"
    if n < MIN_SEEDS:
        return f"n < {MIN_SEEDS}"
    if target.log:
        finite = [math.log10(v) for v in finite if v > 0]
        published = math.log10(target.value)
    else:
        published = target.value
    interval = prediction_interval(finite)
    if interval is None:
        return f"n < {MIN_SEEDS}"
    where = "inside" if interval.contains(published) else "outside"
    shown = (
        f"10^{interval.low:.2f}-10^{interval.high:.2f}"
        if target.log
        else f"{interval.low:.1f}-{interval.high:.1f}"
    )
    return f"{where} ({shown}, n={len(finite)})"


def completion_rate(tasks: pd.DataFrame) -> float:
    """The fraction of tasks that reached their target, both phases."""
    return float(tasks.reached.mean())


def unpaired_deficit_cell(large: ConditionRuns, unpaired: ConditionRuns, centre: float) -> str:
    """Fig 2's deficit from unpaired draws (``prediction_unpaired_rule.md``): the cell
    beside the paired prediction.

    Draw s: the 5000-neuron run of seed s (its own targets) against the 2500-neuron run
    of seed s with ``task.target_seed = 1000 + s``, ``100 (c_large - c_small) / c_large``
    of their completion rates; from the draws, :func:`prediction_interval`, and whether it
    holds the published range's ``centre``. A seed with an unfinished run is not a draw
    yet; one with a diverged run is left out and named."""
    draws, left_out = [], []
    for seed in sorted(set(large.seeds) & set(unpaired.seeds)):
        if not (large.complete[seed] and unpaired.complete[seed]):
            continue
        if STATUS_DIVERGED in (large.status[seed], unpaired.status[seed]):
            left_out.append(seed)
            continue
        c_large = completion_rate(large.tasks(seed))
        c_small = completion_rate(unpaired.tasks(seed))
        draws.append(100.0 * (c_large - c_small) / c_large if c_large else float("nan"))
    cell = prediction_cell(draws, Target(centre))
    if left_out:
        cell += "; diverged, left out: seed " + ", ".join(str(s) for s in left_out)
    return cell
