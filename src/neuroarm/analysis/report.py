"""Our numbers beside the paper's: Table 1 and the comparison report, with verdicts.

Every published number or claim (src/neuroarm/data/published.yaml) gets one row: the
published value, ours with its 95% CI, and a verdict by the rule in :data:`RULES`.
With several seeds, the headline verdict is the lowest seed's (the paper ran each
condition once); the row also gives each seed's verdict and the across-seed spread.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from neuroarm.analysis.stats import Estimate, PhaseComparison, compare_phases
from neuroarm.analysis.study import ConditionRuns, experiment
from neuroarm.runs.records import diverged_mask

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
DIRECTION = "direction only"
NOT_RUN = "not run yet"
DIVERGED = "diverged"
MAX_STEPS = 2000

RULES = """\
Verdicts (a timeout counts as 2000 steps; CI = 95% bootstrap CI of our mean):

- **Means** (Table 1, Fig 5): `reproduced` if the published value lies in our CI;
  otherwise `direction only` if the published and our test - training differences
  have the same sign; otherwise `not reproduced`.
- **Intervals** (Table 1 CIs): `reproduced` if the published interval overlaps ours
  (the flagged 6-target training interval is used as printed, bounds sorted);
  otherwise `not reproduced`.
- **p values**: `reproduced` if our Welch t-test p lies on the same side of 0.05 as the
  published one; otherwise `not reproduced`.
- **"~15% faster in test"**: `reproduced` if our speed-up is within 5 percentage points
  of 15%; `direction only` if it is positive; otherwise `not reproduced`.
- **"10-15% fewer tasks"** (2500 vs 5000 neurons, relative completion rate):
  `reproduced` if our deficit is within 10-15% (±2.5); `direction only` if positive;
  otherwise `not reproduced`.
- **"about N steps"**: `reproduced` within ±20% of N; otherwise `not reproduced`.
- **"under N steps"**: `reproduced` if our CI lies below N; `direction only` if our
  mean does; otherwise `not reproduced`.
- **"every task at 2000"**: `reproduced` if >= 99% of the tasks time out; `direction
  only` if >= 50% do; otherwise `not reproduced`. **"not completed, peak at 2000"**:
  `reproduced` if the 2000-step bin is the histogram's mode and >= 50% time out;
  otherwise `not reproduced`.
- `diverged`: a task of the run diverged (a joint speed above
  `divergence.max_joint_speed` or a non-finite state); the number is not computed, the
  row says where it happened.
- `not run yet`: the runs the number needs are not stored.
"""


def run_stats(condition: ConditionRuns, seed: int, n_resamples: int, stats_seed: int):
    tasks = condition.tasks(seed)
    return tasks, compare_phases(tasks, n_resamples, stats_seed)


@dataclass
class Row:
    """One published number beside ours."""

    id: str
    where: str
    quantity: str
    published: str
    ours: str = ""
    ci: str = ""
    verdict: str = NOT_RUN
    seeds: str = ""
    spread: str = ""
    profile: str = ""

    def as_dict(self) -> dict[str, str]:
        return dict(self.__dict__)


def _fmt(value: float, digits: int = 1) -> str:
    return "nan" if value is None or math.isnan(value) else f"{value:.{digits}f}"


def _fmt_ci(estimate: Estimate, digits: int = 1) -> str:
    return f"{_fmt(estimate.low, digits)}-{_fmt(estimate.high, digits)}"


def _fmt_p(p: float) -> str:
    return "nan" if math.isnan(p) else f"{p:.3g}"


@dataclass
class Evaluation:
    """Our value, its CI text, and the verdict, for one seed."""

    value: float
    ci: str
    verdict: str


Evaluator = Callable[[pd.DataFrame, PhaseComparison], Evaluation]


def _mean_rule(phase: str, published: float, published_diff: float | None) -> Evaluator:
    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        estimate = comparison.test if phase == "test" else comparison.train
        if estimate.contains(published):
            verdict = REPRODUCED
        elif published_diff is not None and np.sign(
            comparison.test.value - comparison.train.value
        ) == np.sign(published_diff):
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(estimate.value, _fmt_ci(estimate), verdict)

    return evaluate


def _interval_rule(phase: str, interval: tuple[float, float]) -> Evaluator:
    low, high = sorted(interval)

    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        estimate = comparison.test if phase == "test" else comparison.train
        overlap = estimate.low <= high and low <= estimate.high
        return Evaluation(
            estimate.value, _fmt_ci(estimate), REPRODUCED if overlap else NOT_REPRODUCED
        )

    return evaluate


def _p_class_rule(published: str) -> Evaluator:
    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        p = comparison.p_value
        if math.isnan(p):
            return Evaluation(p, "", NOT_REPRODUCED)
        same = (p < 0.05) == published.startswith("<")
        return Evaluation(p, "", REPRODUCED if same else NOT_REPRODUCED)

    return evaluate


def _speedup_rule(value: float) -> Evaluator:
    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        s = comparison.speedup
        if abs(s.value - value) <= 5.0:
            verdict = REPRODUCED
        elif s.value > 0:
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(s.value, _fmt_ci(s), verdict)

    return evaluate


def _diverged(tasks: pd.DataFrame) -> Evaluation | None:
    """The verdict of a run with a diverged task, naming the first; None if it has none."""
    diverged = tasks[diverged_mask(tasks)]
    if diverged.empty:
        return None
    first = diverged.iloc[0]
    where = f"{first.phase} task {first.task}, step {first.steps} ({len(diverged)} diverged)"
    return Evaluation(float("nan"), where, DIVERGED)


def _all_steps(tasks: pd.DataFrame, phase: str | None) -> np.ndarray:
    chosen = tasks if phase is None else tasks[tasks.phase == phase]
    return chosen.steps.to_numpy(float)


def _approx_mean_rule(value: float) -> Evaluator:
    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        mean = float(_all_steps(tasks, None).mean())
        ok = abs(mean - value) <= 0.2 * value
        return Evaluation(mean, "", REPRODUCED if ok else NOT_REPRODUCED)

    return evaluate


def _mean_below_rule(value: float, n_resamples: int, seed: int) -> Evaluator:
    from neuroarm.analysis.stats import bootstrap_mean

    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        estimate = bootstrap_mean(_all_steps(tasks, None), n_resamples, seed)
        if estimate.high < value:
            verdict = REPRODUCED
        elif estimate.value < value:
            verdict = DIRECTION
        else:
            verdict = NOT_REPRODUCED
        return Evaluation(estimate.value, _fmt_ci(estimate), verdict)

    return evaluate


def _timeouts_rule(phase: str | None, mode_only: bool) -> Evaluator:
    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        steps = _all_steps(tasks, phase)
        fraction = float(np.mean(steps >= MAX_STEPS)) if len(steps) else float("nan")
        if mode_only:
            edges = np.arange(0, MAX_STEPS + 200, 100)
            counts = np.histogram(steps, bins=edges)[0]
            timeout_bin = int(np.searchsorted(edges, MAX_STEPS, side="right")) - 1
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


def _p_below_rule() -> Evaluator:
    def evaluate(tasks: pd.DataFrame, comparison: PhaseComparison) -> Evaluation:
        p = comparison.p_value
        ok = not math.isnan(p) and p < 0.05
        return Evaluation(p, "", REPRODUCED if ok else NOT_REPRODUCED)

    return evaluate


class Comparison:
    """Computes our side of every published number from a collected study."""

    def __init__(self, study: dict[str, dict[Any, ConditionRuns]], published: dict,
                 n_resamples: int, seed: int) -> None:  # fmt: skip
        self.study = study
        self.published = published
        self.n_resamples = n_resamples
        self.seed = seed
        self._cache: dict[tuple, tuple[pd.DataFrame, PhaseComparison]] = {}

    def stats(self, exp: str, value: Any, seed: int):
        key = (exp, value, seed)
        if key not in self._cache:
            self._cache[key] = run_stats(self.study[exp][value], seed, self.n_resamples, self.seed)
        return self._cache[key]

    def _evaluate(self, row: Row, exp: str, value: Any, rule: Evaluator, digits: int = 1):
        condition = self.study.get(exp, {}).get(value)
        if condition is None or not condition.runs:
            return row

        def evaluate(seed: int) -> Evaluation:
            tasks, comparison = self.stats(exp, value, seed)
            return _diverged(tasks) or rule(tasks, comparison)

        evaluations = {s: evaluate(s) for s in condition.seeds}
        first = evaluations[condition.seeds[0]]
        is_p = row.quantity == "t-test p"
        if first.verdict == DIVERGED:
            row.ours = first.ci  # where it diverged
        else:
            row.ours = _fmt_p(first.value) if is_p else _fmt(first.value, digits)
        row.ci = "" if first.verdict == DIVERGED else first.ci
        row.verdict = first.verdict
        row.profile = condition.profile or ""
        if not all(condition.complete.values()):
            row.profile += " (partial)"
        if len(evaluations) > 1:
            values = np.array([e.value for e in evaluations.values() if e.verdict != DIVERGED])
            n_repro = sum(e.verdict == REPRODUCED for e in evaluations.values())
            row.seeds = f"{n_repro}/{len(evaluations)} reproduced; " + ", ".join(
                f"s{s}: {e.verdict}" for s, e in evaluations.items()
            )
            row.spread = f"{np.mean(values):.{digits}f} ± {np.std(values, ddof=1):.{digits}f}"
        return row

    def table1_rows(self) -> list[Row]:
        rows = []
        table = self.published["table1"]
        for entry in table["rows"]:
            n = entry["targets"]
            diff = entry["mean_test"] - entry["mean_train"]
            where = table["where"] + f", {n} targets"
            specs = [
                ("mean_test", "mean test [steps]", f"{entry['mean_test']}",
                 _mean_rule("test", entry["mean_test"], diff)),
                ("mean_train", "mean training [steps]", f"{entry['mean_train']}",
                 _mean_rule("train", entry["mean_train"], diff)),
                ("test_ci", "test 95% CI [steps]", "{}-{}".format(*entry["test_ci"]),
                 _interval_rule("test", entry["test_ci"])),
                ("train_ci", "training 95% CI [steps]", "{}-{}".format(*entry["train_ci"]),
                 _interval_rule("train", entry["train_ci"])),
                ("p_value", "t-test p", entry["p_value"], _p_class_rule(entry["p_value"])),
            ]  # fmt: skip
            for key, quantity, published, rule in specs:
                row = Row(f"table1_{n}_{key}", where, quantity, published)
                if key == "train_ci" and "flag" in entry:
                    row.published += " (as printed; flagged)"
                rows.append(self._evaluate(row, "fig4_target_count", n, rule))
        return rows

    def claim_rows(self) -> list[Row]:
        rows = []
        for claim in self.published["claims"]:
            exp = claim["experiment"]
            (values,) = claim["conditions"].values()
            values = values if isinstance(values, list) else [values]
            kind = claim["kind"]
            phase = claim.get("phase")
            if kind == "approx_speedup":
                for n in values:
                    row = Row(f"{claim['id']}_{n}", claim["where"],
                              f"speed-up test vs training [%], {n} targets", "~15")  # fmt: skip
                    rows.append(self._evaluate(row, exp, n, _speedup_rule(claim["value"])))
                continue
            if kind == "completion_deficit":
                rows.append(self._completion_deficit(claim, exp, values))
                continue
            quantity, published, rule = self._claim_rule(kind, claim, phase)
            row = Row(claim["id"], claim["where"], quantity, published)
            rows.append(self._evaluate(row, exp, values[0], rule))
        return rows

    def _claim_rule(self, kind: str, claim: dict, phase: str | None):
        """(quantity, published text, evaluator) of a claim kind."""
        value = claim.get("value")
        if kind == "approx_mean":
            return "mean steps per task", f"~{value}", _approx_mean_rule(value)
        if kind == "mostly_timeouts":
            return "timeouts [%]", "not completed, peak at 2000", _timeouts_rule(phase, True)
        if kind == "mean_below":
            rule = _mean_below_rule(value, self.n_resamples, self.seed)
            return "mean steps per task", f"< {value}", rule
        if kind == "all_timeouts":
            quantity = "timeouts [%]" + (f" ({phase})" if phase else "")
            return quantity, "every task at 2000", _timeouts_rule(phase, False)
        if kind == "mean":
            return f"mean {phase} [steps]", f"{value}", _mean_rule(phase, value, None)
        if kind == "p_below":
            return "t-test p", f"{value}", _p_below_rule()
        raise ValueError(f"published.yaml: unknown claim kind {kind!r}")

    def _completion_deficit(self, claim: dict, exp: str, values: list) -> Row:
        small, large = values
        row = Row(claim["id"], claim["where"],
                  f"fewer tasks completed, {small} vs {large} neurons [%]", "10-15")  # fmt: skip
        conditions = self.study.get(exp, {})
        if small not in conditions or large not in conditions:
            return row
        seeds = sorted(set(conditions[small].seeds) & set(conditions[large].seeds))
        if not seeds:
            return row
        deficits = {}
        for s in seeds:
            c_small = self.stats(exp, small, s)[0].reached.mean()
            c_large = self.stats(exp, large, s)[0].reached.mean()
            deficits[s] = 100.0 * (c_large - c_small) / c_large if c_large else float("nan")

        def verdict(d: float) -> str:
            if 7.5 <= d <= 17.5:
                return REPRODUCED
            return DIRECTION if d > 0 else NOT_REPRODUCED

        first = deficits[seeds[0]]
        row.ours, row.verdict = _fmt(first), verdict(first)
        row.profile = conditions[small].profile or ""
        if len(seeds) > 1:
            values_ = np.array(list(deficits.values()))
            n_repro = sum(verdict(d) == REPRODUCED for d in values_)
            row.seeds = f"{n_repro}/{len(seeds)} reproduced"
            row.spread = f"{values_.mean():.1f} ± {values_.std(ddof=1):.1f}"
        return row

    def rows(self) -> list[Row]:
        return self.table1_rows() + self.claim_rows()

    def table1(self) -> pd.DataFrame:
        """Table 1 with the paper's columns, our values (lowest seed), NaN where not run."""
        records = []
        for n in experiment("fig4_target_count").values:
            condition = self.study["fig4_target_count"].get(n)
            if condition is None:
                records.append({"targets": n})
                continue
            _, c = self.stats("fig4_target_count", n, condition.seeds[0])
            records.append(
                {
                    "targets": n,
                    "mean_test": c.test.value,
                    "mean_train": c.train.value,
                    "test_ci_low": c.test.low,
                    "test_ci_high": c.test.high,
                    "train_ci_low": c.train.low,
                    "train_ci_high": c.train.high,
                    "p_value": c.p_value,
                    "completion_test": c.completion_test,
                    "completion_train": c.completion_train,
                    "speedup_percent": c.speedup.value,
                }
            )
        return pd.DataFrame(records)


def run_choices(condition: ConditionRuns) -> dict[str, Any]:
    """The spec's choices a run depended on, read from its stored config."""
    cfg = OmegaConf.load(condition.runs[condition.seeds[0]] / "config.yaml")
    load = cfg.load
    load_text = load.name + "".join(f", {k}={v}" for k, v in load.items() if k != "name")
    scaling = cfg.arm.input_scaling
    return {
        "load": load_text,
        "threshold [m]": cfg.task.threshold,
        "max steps": cfg.task.max_steps,
        "input scaling": f"{scaling.mode}"
        + (
            f" ({scaling.calibration_load} load, {scaling.n_std} std)"
            if scaling.mode == "calibrate"
            else ""
        ),
        "radius": cfg.adaptation.radius if cfg.adaptation.radius is not None else "sqrt(d)",
        "ensembles": cfg.adaptation.n_ensembles,
        "controller kv": cfg.controller.kv if cfg.controller.kv is not None else "sqrt(2 kp)",
        "null-space kd": cfg.controller.null_kd,
        "backend": cfg.adaptation.backend,
        "adapted joints": list(cfg.arm.adapted_joints),
    }
