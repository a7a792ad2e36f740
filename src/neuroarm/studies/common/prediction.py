"""The method's 95% prediction interval for a new draw, on a bounded scale
(``studies/prediction/prediction_rule.md``, its interval replaced by
``bounded_prediction_rule.md``, a published value at a bound held by
``bounded_prediction_bounds_rule.md``, both beside it).

Another question than the verdict's: not "does our number land near theirs?" but
"could the published number have come from this method with another draw of the targets
and the network?". From the per-seed values x_1 ... x_n of one number (each seed judged
alone), each moved to an unbounded scale y = f(x) (:class:`Scale`), the interval for one
new draw is

    f⁻¹( mean(y) ± t(0.975, n - 1) sd(y) sqrt(1 + 1/n) )        (sd with n - 1)

so no end leaves what the quantity can be: steps in [1, M], a percentage of tasks in
[0, 100], a relative difference below 100%, a p value in [0, 1]. An interval that covers
most of that range is ``uninformative (n seeds)`` and counts neither way; otherwise the
published value x_p is a ``plausible draw`` when f(x_p), held as the seeds' values are,
lies in the interval on y, or ``not a plausible draw``. A
published p given as a class (``<0.05``) is instead answered by how many seeds fall on
its side. Fig 2's deficit has a second interval, from draws whose 2500- and 5000-neuron
runs do not share their targets (:func:`unpaired_deficit_cell`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from neuroarm.recording.records import STATUS_DIVERGED
from neuroarm.studies.common.experiments import ConditionRuns
from neuroarm.studies.common.stats import CONFIDENCE, Estimate

MIN_SEEDS = 3
PLAUSIBLE = "plausible draw"
NOT_PLAUSIBLE = "not a plausible draw"
UNINFORMATIVE = "uninformative"
STEPS, PERCENT, RELATIVE, P_VALUE = "steps", "percent", "relative", "p"
SCALES = (STEPS, PERCENT, RELATIVE, P_VALUE)
MIN_RATIO = 1e-6  # a relative difference's ratio is held at >= this
P_RANGE = (1e-300, 1 - 1e-12)  # a p value is held in this range
# uninformative: an interval at least this wide (steps: this fraction of [1, M]; a
# percentage or a relative difference: these percentage points), or for p, one holding both
UNINFORMATIVE_STEPS_FRACTION = 0.5
UNINFORMATIVE_PERCENT_POINTS = 50.0
UNINFORMATIVE_RELATIVE_POINTS = 100.0
UNINFORMATIVE_P = (0.001, 0.5)


@dataclass(frozen=True)
class Target:
    """What a published number is, for the prediction column: a value on its ``scale``
    (one of :data:`SCALES`; a percentage's ``phase`` names the tasks it counts, None for
    both phases), a p class (``"<0.05"``), or nothing to predict (a bound)."""

    value: float | None = None
    scale: str = STEPS
    p_class: str | None = None
    phase: str | None = None

    def __post_init__(self) -> None:
        if self.scale not in SCALES:
            raise ValueError(f"scale {self.scale!r} is none of {SCALES}")


def possible_range(kind: str, max_steps: int | None = None) -> tuple[float, float]:
    """What a quantity of scale ``kind`` (one of :data:`SCALES`) can be: steps in
    [1, ``max_steps``], a percentage of tasks in [0, 100], a relative difference
    x = 100 (1 - ratio) [%] below 100, a p in [0, 1]."""
    if kind == STEPS:
        if max_steps is None:
            raise ValueError("steps need max_steps")
        return 1.0, float(max_steps)
    if kind == PERCENT:
        return 0.0, 100.0
    if kind == RELATIVE:
        return -math.inf, 100.0
    if kind == P_VALUE:
        return 0.0, 1.0
    raise ValueError(f"scale {kind!r} is none of {SCALES}")


@dataclass(frozen=True)
class Scale:
    """The unbounded scale y = f(x) of one quantity (``bounded_prediction_rule.md``):

    - steps in [1, M]: y = logit((x - 1)/(M - 1)), the fraction held in [h, 1 - h] with
      h = 0.5/(M - 1), half a step (``max_steps`` = M);
    - a percentage of N tasks: y = logit(x/100), held in [h, 1 - h], h = 0.5/N;
    - a relative difference x [%] = 100 (1 - ratio): y = log(1 - x/100), the ratio held
      at >= :data:`MIN_RATIO`;
    - a p value: y = log10(p/(1 - p)), p held in :data:`P_RANGE`.
    """

    kind: str
    max_steps: int | None = None
    n_tasks: int | None = None

    def __post_init__(self) -> None:
        if self.kind == STEPS and (self.max_steps is None or self.max_steps < 2):
            raise ValueError(f"steps need max_steps >= 2, not {self.max_steps}")
        if self.kind == PERCENT and (self.n_tasks is None or self.n_tasks < 1):
            raise ValueError(f"a percentage needs the tasks it counts, not {self.n_tasks}")

    def to(self, x: float) -> float:
        if self.kind == STEPS:
            h = 0.5 / (self.max_steps - 1)
            return _logit(min(max((x - 1) / (self.max_steps - 1), h), 1 - h))
        if self.kind == PERCENT:
            h = 0.5 / self.n_tasks
            return _logit(min(max(x / 100, h), 1 - h))
        if self.kind == RELATIVE:
            return math.log(max(1 - x / 100, MIN_RATIO))
        p = min(max(x, P_RANGE[0]), P_RANGE[1])
        return math.log10(p / (1 - p))

    def back(self, y: float) -> float:
        if self.kind == STEPS:
            return 1 + (self.max_steps - 1) * _expit(y)
        if self.kind == PERCENT:
            return 100 * _expit(y)
        if self.kind == RELATIVE:
            return 100 * (1 - math.exp(y))
        return _expit(y * math.log(10))  # 1 / (1 + 10^-y), without overflow

    def uninformative(self, low: float, high: float) -> bool:
        """Whether the interval [low, high] covers most of what the quantity can be."""
        if self.kind == STEPS:
            return high - low >= UNINFORMATIVE_STEPS_FRACTION * (self.max_steps - 1)
        if self.kind == PERCENT:
            return high - low >= UNINFORMATIVE_PERCENT_POINTS
        if self.kind == RELATIVE:
            return high - low >= UNINFORMATIVE_RELATIVE_POINTS
        return all(low <= p <= high for p in UNINFORMATIVE_P)

    def shown(self, x: float) -> str:
        return f"{x:.3g}" if self.kind == P_VALUE else f"{x:.1f}"


@dataclass(frozen=True)
class Draws:
    """One published number's per-seed values (each seed judged alone), what they are
    compared with and on which scale: what a prediction cell is computed from."""

    values: tuple[float, ...]
    target: Target
    scale: Scale


def scale_of(target: Target, max_steps: int, counted: list[int]) -> Scale:
    """The bounded scale of ``target``'s quantity in one condition: steps in [1, the runs'
    ``max_steps``], a percentage of the fewest tasks any seed's counts (``counted``, one
    count per seed), or the target's own kind."""
    if target.scale == STEPS:
        return Scale(STEPS, max_steps=max_steps)
    if target.scale == PERCENT:
        return Scale(PERCENT, n_tasks=max(min(counted, default=1), 1))
    return Scale(target.scale)


def _logit(f: float) -> float:
    return math.log(f / (1 - f))


def _expit(y: float) -> float:
    return 1 / (1 + math.exp(-y)) if y >= 0 else math.exp(y) / (1 + math.exp(y))


def _interval_on_scale(
    x: np.ndarray, scale: Scale | None, confidence: float = CONFIDENCE
) -> tuple[float, float, float]:
    """(mean, low, high) of the ``confidence`` interval for one new value on ``scale``'s y
    (the values themselves without a scale). The mean and sd are taken of y - y_1 and
    shifted back, so that values which agree give exactly their own y and a zero width."""
    y = x if scale is None else np.array([scale.to(float(v)) for v in x])
    shifted = y - y[0]
    mean = float(y[0] + shifted.mean())
    half = stats.t.ppf(0.5 + confidence / 2, len(y) - 1) * shifted.std(ddof=1)
    half *= math.sqrt(1 + 1 / len(y))
    return mean, mean - half, mean + half


def _finite(values: list[float]) -> np.ndarray:
    return np.asarray([v for v in values if np.isfinite(v)], dtype=float)


def prediction_interval(
    values: list[float], scale: Scale | None = None, confidence: float = CONFIDENCE
) -> Estimate | None:
    """The prediction interval (95% unless ``confidence`` says) for one new value,
    computed on ``scale`` and moved back (None below MIN_SEEDS values; no scale: on the
    values as they are)."""
    x = _finite(values)
    if len(x) < MIN_SEEDS:
        return None
    return _moved_back(*_interval_on_scale(x, scale, confidence), scale)


def _moved_back(mean: float, low: float, high: float, scale: Scale | None) -> Estimate:
    """An interval on ``scale``'s y as values of the quantity (as it is without a scale)."""
    if scale is None:
        return Estimate(mean, low, high)
    low, high = sorted((scale.back(low), scale.back(high)))  # f may fall
    return Estimate(scale.back(mean), low, high)


def plausible(
    values: list[float], published: float, scale: Scale, confidence: float = CONFIDENCE
) -> bool:
    """Whether ``published`` lies in the interval, judged on the unbounded scale with the
    published value held as the seeds' values are (``bounded_prediction_bounds_rule.md``):
    a published 100% beside seeds that all timed out is a plausible draw, though the
    interval moved back ends at 100 (1 - h)."""
    _, low, high = _interval_on_scale(_finite(values), scale, confidence)
    return _holds(low, high, published, scale)


def _holds(low: float, high: float, published: float, scale: Scale) -> bool:
    """Whether the published value, held as the seeds' are, lies in [low, high] on y."""
    return min(low, high) <= scale.to(published) <= max(low, high)


def prediction_cell(values: list[float], target: Target | None, scale: Scale | None) -> str:
    """The comparison's ``prediction`` cell for one number's per-seed values:
    ``plausible draw (low-high, n=3)``, ``not a plausible draw (...)``,
    ``uninformative (3 seeds) (...)``, ``k of n on the published side`` (a p class),
    ``n < 3``, or empty (nothing to predict)."""
    if target is None or (target.value is None and target.p_class is None):
        return ""
    finite = _finite(values)
    n = len(finite)
    if target.p_class is not None:
        below = target.p_class.startswith("<")
        k = int(np.sum((finite < 0.05) == below))
        return f"{k} of {n} on the published side"
    if n < MIN_SEEDS:
        return f"n < {MIN_SEEDS}"
    on_y = _interval_on_scale(finite, scale)
    interval = _moved_back(*on_y, scale)
    shown = f"({scale.shown(interval.low)}-{scale.shown(interval.high)}, n={n})"
    if scale.uninformative(interval.low, interval.high):
        return f"{UNINFORMATIVE} ({n} seeds) {shown}"
    where = PLAUSIBLE if _holds(on_y[1], on_y[2], target.value, scale) else NOT_PLAUSIBLE
    return f"{where} {shown}"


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
    cell = prediction_cell(draws, Target(centre, RELATIVE), Scale(RELATIVE))
    if left_out:
        cell += "; diverged, left out: seed " + ", ".join(str(s) for s in left_out)
    return cell
