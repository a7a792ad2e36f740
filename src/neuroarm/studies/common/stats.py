"""The statistics of the paper's comparisons, all from scipy.stats.

Time to target is in steps; a timeout counts as its full ``max_steps`` (2000), as in the
paper. For one run:

- mean and 95% bootstrap CI of the mean per phase (``scipy.stats.bootstrap``, BCa,
  seeded, ``n_resamples`` a config value),
- Welch's t-test between the training and test phase (``scipy.stats.ttest_ind`` with
  ``equal_var=False``),
- the speed-up of test over training in percent, 100 (m_train - m_test) / m_train, with
  its own two-sample bootstrap CI,
- the completion rate (fraction of tasks that reached the target) per phase.

A diverged task (``diverged`` column) has no time to target: it is left out of the
means and counted on its own; it counts as not completed.

A bootstrap is most of a study's time (9999 resamples of a thousand tasks, for every
phase of every run, in several studies). Each CI is therefore kept across processes
(:mod:`neuroarm.studies.common.kept`), named by the values' content, the resamples, the
seed, this module's source and the numpy and scipy versions: the same values give the
same CI, computed once; anything else computes anew.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from neuroarm.recording.records import diverged_mask
from neuroarm.studies.common.kept import kept
from neuroarm.task.schedule import TEST, TRAIN

CONFIDENCE = 0.95


@dataclass(frozen=True)
class Estimate:
    """A value with its 95% CI (NaN where it cannot be computed)."""

    value: float
    low: float = float("nan")
    high: float = float("nan")

    def contains(self, x: float) -> bool:
        return bool(self.low <= x <= self.high)


def _kept_estimate(
    kind: str, samples: tuple[np.ndarray, ...], n_resamples: int, seed: int,
    compute: Callable[[], Estimate],
) -> Estimate:  # fmt: skip
    """``compute()``'s CI of ``samples``, kept by their content (see the module's text)."""
    return kept(kind, compute, (*samples, n_resamples, seed), __file__, ("numpy", "scipy"))


def bootstrap_mean(values: np.ndarray, n_resamples: int, seed: int) -> Estimate:
    """Mean and its 95% bootstrap (BCa) CI."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return Estimate(float("nan"))
    if len(values) < 2 or np.all(values == values[0]):
        return Estimate(float(values.mean()), float(values.mean()), float(values.mean()))

    def compute() -> Estimate:
        result = stats.bootstrap(
            (values,),
            np.mean,
            confidence_level=CONFIDENCE,
            n_resamples=n_resamples,
            rng=np.random.default_rng(seed),
        )
        ci = result.confidence_interval
        return Estimate(float(values.mean()), float(ci.low), float(ci.high))

    return _kept_estimate("bootstrap_mean", (values,), n_resamples, seed, compute)


def speedup_percent(train: np.ndarray, test: np.ndarray) -> float:
    return float(100.0 * (np.mean(train) - np.mean(test)) / np.mean(train))


def bootstrap_speedup(train: np.ndarray, test: np.ndarray, n_resamples: int, seed: int) -> Estimate:
    """100 (m_train - m_test) / m_train and its two-sample 95% bootstrap CI."""
    train, test = np.asarray(train, float), np.asarray(test, float)
    if len(train) < 2 or len(test) < 2:
        return Estimate(float("nan"))
    value = speedup_percent(train, test)
    if np.all(train == train[0]) and np.all(test == test[0]):
        return Estimate(value, value, value)

    def compute() -> Estimate:
        result = stats.bootstrap(
            (train, test),
            lambda a, b, axis=-1: (
                100.0 * (a.mean(axis=axis) - b.mean(axis=axis)) / a.mean(axis=axis)
            ),
            confidence_level=CONFIDENCE,
            n_resamples=n_resamples,
            method="percentile",
            rng=np.random.default_rng(seed),
        )
        ci = result.confidence_interval
        return Estimate(value, float(ci.low), float(ci.high))

    return _kept_estimate("bootstrap_speedup", (train, test), n_resamples, seed, compute)


def mean_sd(values: Sequence[float] | np.ndarray, digits: int) -> str:
    """The seeds' spread of one number as the reports print it: ``mean ± sd``, the sd
    with n - 1 (two values or more)."""
    return f"{np.mean(values):.{digits}f} ± {np.std(values, ddof=1):.{digits}f}"


@dataclass(frozen=True)
class TInterval:
    """The mean of ``n`` units and its 95% Student's t interval (n - 1 degrees of freedom);
    below 2 units there is no interval (NaN bounds)."""

    mean: float
    low: float
    high: float
    n: int

    @property
    def has_interval(self) -> bool:
        return self.n >= 2 and bool(np.isfinite(self.low) and np.isfinite(self.high))

    def inside(self, low: float, high: float) -> bool:
        """The interval lies inside [low, high] (closed)."""
        return self.has_interval and low <= self.low and self.high <= high

    def outside(self, low: float, high: float) -> bool:
        """The interval lies wholly outside [low, high]."""
        return self.has_interval and (self.high < low or self.low > high)

    def above(self, value: float) -> bool:
        return self.has_interval and self.low > value

    def below(self, value: float) -> bool:
        return self.has_interval and self.high < value

    def contains(self, value: float) -> bool:
        return self.has_interval and self.low <= value <= self.high

    def text(self, digits: int = 3, ratio: bool = False) -> str:
        """``mean [low, high] (n = N)``; ``ratio``: each value shown as exp(value)."""
        if self.n == 0:
            return "no units"
        shown = np.exp if ratio else (lambda x: x)
        text = f"{shown(self.mean):.{digits}f}"
        if self.has_interval:
            text += f" [{shown(self.low):.{digits}f}, {shown(self.high):.{digits}f}]"
        return f"{text} (n = {self.n})"


def t_interval(values: Sequence[float] | np.ndarray) -> TInterval:
    """Mean ± t(0.975, n - 1) sd / sqrt(n) of the finite ``values`` (sd with n - 1)."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return TInterval(float("nan"), float("nan"), float("nan"), 0)
    if n < 2:
        return TInterval(float(x[0]), float("nan"), float("nan"), 1)
    half = stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1) * x.std(ddof=1) / np.sqrt(n)
    return TInterval(float(x.mean()), float(x.mean() - half), float(x.mean() + half), n)


def welch_p(train: np.ndarray, test: np.ndarray) -> float:
    """Two-sided p of Welch's t-test; NaN if either phase has < 2 tasks or no spread."""
    train, test = np.asarray(train, float), np.asarray(test, float)
    if len(train) < 2 or len(test) < 2 or (np.ptp(train) == 0 and np.ptp(test) == 0):
        return float("nan")
    with warnings.catch_warnings():
        # one phase with no spread (e.g. every task a timeout) is a valid Welch test, but
        # scipy warns about the zero variance of that phase
        warnings.filterwarnings("ignore", "Precision loss occurred", RuntimeWarning)
        return float(stats.ttest_ind(train, test, equal_var=False).pvalue)


@dataclass(frozen=True)
class PhaseComparison:
    """Everything the paper reports about one run's two phases."""

    train: Estimate
    test: Estimate
    speedup: Estimate
    p_value: float
    completion_train: float
    completion_test: float
    n_train: int
    n_test: int
    n_diverged: int = 0


def compare_phases(tasks: pd.DataFrame, n_resamples: int, seed: int) -> PhaseComparison:
    """Phase statistics of one run's task table (columns phase, steps, reached, diverged)."""
    diverged = diverged_mask(tasks).to_numpy()
    timed = tasks[~diverged]
    train = timed.loc[timed.phase == TRAIN, "steps"].to_numpy(float)
    test = timed.loc[timed.phase == TEST, "steps"].to_numpy(float)

    def completion(phase: str) -> float:
        reached = tasks.loc[tasks.phase == phase, "reached"]
        return float(reached.mean()) if len(reached) else float("nan")

    return PhaseComparison(
        train=bootstrap_mean(train, n_resamples, seed),
        test=bootstrap_mean(test, n_resamples, seed + 1),
        speedup=bootstrap_speedup(train, test, n_resamples, seed + 2),
        p_value=welch_p(train, test),
        completion_train=completion(TRAIN),
        completion_test=completion(TEST),
        n_train=len(train),
        n_test=len(test),
        n_diverged=int(diverged.sum()),
    )
