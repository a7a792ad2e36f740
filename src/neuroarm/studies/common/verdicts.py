"""The verdict rules: when does one of our numbers reproduce a published one?

Each rule takes what was measured for one condition (:class:`Measured`: its tasks, the
phase comparison of :mod:`neuroarm.studies.common.stats` and the run's timeout) and returns an
:class:`Evaluation`: our value, its CI text, the verdict, and whether the published
value lies inside our 95% CI (shown, never deciding). Means and intervals are judged by
an equivalence margin (``margin``, a fraction of the published value), so a wider CI
can never turn a verdict into ``reproduced``. :func:`rules_text` states every rule for
the top of a report.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from neuroarm.recording.records import diverged_mask
from neuroarm.studies.common.stats import Estimate, PhaseComparison, bootstrap_mean
from neuroarm.task.schedule import TEST, TRAIN

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
DIRECTION = "direction only"
NOT_RUN = "not run yet"
NOT_JUDGED = "not judged yet"  # a study's verdict before all its rule's runs are in
DIVERGED = "diverged"
SEEDS_DISAGREE = "seeds disagree"  # pooled reproduced, but not in most seeds
DEFAULT_MARGIN = 0.15
DEFICIT_SLACK = 2.5  # percentage points either side of a published deficit range
SPEEDUP_SLACK = 5.0  # percentage points either side of a published "~15% faster"
# each verdict's colour and marker in every figure: the Okabe-Ito colour-blind-safe
# palette, one hue family per verdict (green, blues, vermillion, purple, grey), and a
# marker shape of its own, so no two verdicts are told apart by colour alone
COLOURS = {
    REPRODUCED: "#009E73",
    SEEDS_DISAGREE: "#56B4E9",
    DIRECTION: "#0072B2",
    NOT_REPRODUCED: "#D55E00",
    DIVERGED: "#CC79A7",
    NOT_RUN: "#999999",
}
MARKERS = {
    REPRODUCED: "o",
    SEEDS_DISAGREE: "D",
    DIRECTION: "s",
    NOT_REPRODUCED: "X",
    DIVERGED: "v",
    NOT_RUN: ".",
}


@dataclass(frozen=True)
class Measured:
    """One condition's data: its tasks, their phase comparison, the run's timeout."""

    tasks: pd.DataFrame
    comparison: PhaseComparison
    max_steps: int


@dataclass(frozen=True)
class Evaluation:
    """Our value, its CI text, the verdict, and "published value inside our CI"."""

    value: float
    ci: str
    verdict: str
    inside_ci: bool | None = None
    judged: float | None = None  # the number the rule judges, where it is not ``value``

    @property
    def judged_value(self) -> float:
        """What the rule compares with the published number (an interval: its centre)."""
        return self.value if self.judged is None else self.judged


Evaluator = Callable[[Measured], Evaluation]


def rules_text(margin: float = DEFAULT_MARGIN) -> str:
    """Every verdict rule, in words, for the top of a report."""
    pct = f"{100 * margin:g}%"
    return f"""\
Verdicts (a timeout counts as the run's `task.max_steps`, 2000 in the paper's protocol;
CI = 95% bootstrap CI of our mean; equivalence margin = ±{pct}):

- **Means** (Table 1, Fig 5) and **"about N steps"**: `reproduced` if our mean lies
  within ±{pct} of the published value; otherwise `direction only` if the published and
  our test - training differences have the same sign (Table 1 only); otherwise `not
  reproduced`. Whether the published value lies inside our CI is its own column
  (`in CI`) and decides nothing: a wider CI never makes a number `reproduced`.
- **Intervals** (Table 1 CIs): `reproduced` if our CI's centre lies within ±{pct} of the
  published interval's centre (the flagged 6-target training interval as printed,
  bounds sorted); otherwise `not reproduced`. `in CI`: the two intervals overlap.
- **p values**: `reproduced` if our Welch t-test p lies on the same side of 0.05 as the
  published one; otherwise `not reproduced`.
- **"~15% faster in test"**: `reproduced` if our speed-up is within 5 percentage points
  of 15%; `direction only` if it is positive; otherwise `not reproduced`.
- **"10-15% fewer tasks"** (2500 vs 5000 neurons, relative completion rate):
  `reproduced` if our deficit is within the published range widened by
  {DEFICIT_SLACK:g} percentage points each side; `direction only` if positive;
  otherwise `not reproduced`.
- **"under N steps"**: `reproduced` if our CI lies below N; `direction only` if our
  mean does; otherwise `not reproduced`.
- **"every task at 2000"**: `reproduced` if >= 99% of the tasks time out; `direction
  only` if >= 50% do; otherwise `not reproduced`. **"not completed, peak at 2000"**:
  `reproduced` if the timeout bin is the histogram's mode and >= 50% time out;
  otherwise `not reproduced`.
- `diverged`: a task of the run diverged (a joint speed above
  `divergence.max_joint_speed` or a non-finite state); the number is not computed, the
  row says where it happened.
- `not run yet`: the runs the number needs are not stored; `partial: n of N tasks`: a
  run is unfinished, and no verdict is given on it.
- **Several seeds**: each rule above is applied to the seeds' tasks pooled and to each
  seed alone. The pooled verdict stands as `reproduced` only if more than half of the
  seeds are `reproduced` too (2 of 3); otherwise it is `seeds disagree` (not in the
  readings study's report, whose rule, committed before it ran, scored the pooled
  verdict alone). The `seeds` column gives each seed's value and verdict and `spread`
  the seeds' mean ± standard deviation.
"""


def fmt(value: float | None, digits: int = 1) -> str:
    return "nan" if value is None or math.isnan(value) else f"{value:.{digits}f}"


def fmt_ci(estimate: Estimate, digits: int = 1) -> str:
    return f"{fmt(estimate.low, digits)}-{fmt(estimate.high, digits)}"


def fmt_p(p: float) -> str:
    return "nan" if math.isnan(p) else f"{p:.3g}"


def within(value: float, published: float, margin: float) -> bool:
    """|value - published| <= margin * |published| (False for NaN)."""
    return bool(abs(value - published) <= margin * abs(published))


def _phase_estimate(comparison: PhaseComparison, phase: str) -> Estimate:
    if phase not in (TRAIN, TEST):
        raise ValueError(f"phase={phase!r}: a phase mean is of {TRAIN!r} or {TEST!r}")
    return comparison.test if phase == TEST else comparison.train


def mean_rule(
    phase: str, published: float, published_diff: float | None, margin: float
) -> Evaluator:
    """A published phase mean [steps]."""

    def evaluate(m: Measured) -> Evaluation:
        estimate = _phase_estimate(m.comparison, phase)
        c = m.comparison
        if within(estimate.value, published, margin):
            verdict = REPRODUCED
        elif published_diff is not None and np.sign(c.test.value - c.train.value) == np.sign(
            published_diff
        ):
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(estimate.value, fmt_ci(estimate), verdict, estimate.contains(published))

    return evaluate


def interval_rule(phase: str, interval: tuple[float, float], margin: float) -> Evaluator:
    """A published 95% CI of a phase mean [steps]."""
    low, high = sorted(interval)
    centre = 0.5 * (low + high)

    def evaluate(m: Measured) -> Evaluation:
        estimate = _phase_estimate(m.comparison, phase)
        ours = 0.5 * (estimate.low + estimate.high)
        overlap = bool(estimate.low <= high and low <= estimate.high)
        verdict = REPRODUCED if within(ours, centre, margin) else NOT_REPRODUCED
        return Evaluation(estimate.value, fmt_ci(estimate), verdict, overlap, judged=ours)

    return evaluate


def p_class_rule(published: str) -> Evaluator:
    """A published "<0.05" or ">0.05"."""

    def evaluate(m: Measured) -> Evaluation:
        p = m.comparison.p_value
        if math.isnan(p):
            return Evaluation(p, "", NOT_REPRODUCED)
        same = (p < 0.05) == published.startswith("<")
        return Evaluation(p, "", REPRODUCED if same else NOT_REPRODUCED)

    return evaluate


def p_below_rule() -> Evaluator:
    """A published p value below 0.05 (Fig 5 D's 0.011)."""

    def evaluate(m: Measured) -> Evaluation:
        p = m.comparison.p_value
        ok = not math.isnan(p) and p < 0.05
        return Evaluation(p, "", REPRODUCED if ok else NOT_REPRODUCED)

    return evaluate


def speedup_rule(value: float) -> Evaluator:
    """A published "~value % faster in test than in training"."""

    def evaluate(m: Measured) -> Evaluation:
        s = m.comparison.speedup
        if abs(s.value - value) <= SPEEDUP_SLACK:
            verdict = REPRODUCED
        elif s.value > 0:
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(s.value, fmt_ci(s), verdict, s.contains(value))

    return evaluate


def all_steps(tasks: pd.DataFrame, phase: str | None) -> np.ndarray:
    chosen = tasks if phase is None else tasks[tasks.phase == phase]
    return chosen.steps.to_numpy(float)


def approx_mean_rule(value: float, margin: float) -> Evaluator:
    """A published "about value steps per task" (both phases)."""

    def evaluate(m: Measured) -> Evaluation:
        mean = float(all_steps(m.tasks, None).mean())
        verdict = REPRODUCED if within(mean, value, margin) else NOT_REPRODUCED
        return Evaluation(mean, "", verdict)

    return evaluate


def mean_below_rule(value: float, n_resamples: int, seed: int) -> Evaluator:
    """A published "under value steps per task" (both phases)."""

    def evaluate(m: Measured) -> Evaluation:
        estimate = bootstrap_mean(all_steps(m.tasks, None), n_resamples, seed)
        if estimate.high < value:
            verdict = REPRODUCED
        elif estimate.value < value:
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(estimate.value, fmt_ci(estimate), verdict)

    return evaluate


def timeouts_rule(phase: str | None, mode_only: bool) -> Evaluator:
    """ "Every task at 2000" (``mode_only`` False) or "peak at 2000" (True)."""

    def evaluate(m: Measured) -> Evaluation:
        steps = all_steps(m.tasks, phase)
        fraction = float(np.mean(steps >= m.max_steps)) if len(steps) else float("nan")
        if mode_only:
            edges = np.arange(0, m.max_steps + 200, 100)
            counts = np.histogram(steps, bins=edges)[0]
            timeout_bin = int(np.searchsorted(edges, m.max_steps, side="right")) - 1
            ok = fraction >= 0.5 and int(np.argmax(counts)) == timeout_bin
            verdict = REPRODUCED if ok else NOT_REPRODUCED
        elif fraction >= 0.99:
            verdict = REPRODUCED
        elif fraction >= 0.5:
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(100.0 * fraction, "% timeouts", verdict)

    return evaluate


def diverged(tasks: pd.DataFrame) -> Evaluation | None:
    """The verdict of a run with a diverged task, naming the first; None if it has none."""
    bad = tasks[diverged_mask(tasks)]
    if bad.empty:
        return None
    first = bad.iloc[0]
    where = f"{first.phase} task {first.task}, step {first.steps} ({len(bad)} diverged)"
    return Evaluation(float("nan"), where, DIVERGED)
