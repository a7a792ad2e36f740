"""Our side of every published number: one :class:`Row` per number, with its verdict.

Every published number or claim (src/neuroarm/data/published.yaml) gets one row: the
published value, ours with its 95% CI, whether the published value lies in our CI, and
a verdict by the rules of :mod:`neuroarm.studies.common.verdicts`. With several seeds the
headline is judged on the seeds' tasks pooled, and the row gives each seed's verdict and
the across-seed spread. A condition with an unfinished run gets no verdict: its row
says ``partial: n of N tasks``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.studies.common import prediction as predict
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.experiments import UNPAIRED, ConditionRuns
from neuroarm.studies.common.prediction import Target, prediction_cell
from neuroarm.studies.common.stats import PhaseComparison, compare_phases, mean_sd
from neuroarm.task.schedule import TEST, TRAIN

POOLED = -1  # the "seed" of the pooled tasks of all seeds


@dataclass
class Row:
    """One published number beside ours."""

    id: str
    where: str
    quantity: str
    published: str
    ours: str = ""
    ci: str = ""
    in_ci: str = ""
    verdict: str = v.NOT_RUN
    seeds: str = ""
    spread: str = ""
    prediction: str = ""  # prediction_rule.md: the published value in the method's 95% PI?
    prediction_unpaired: str = ""  # prediction_unpaired_rule.md: the same from unpaired draws
    profile: str = ""

    def as_dict(self) -> dict[str, str]:
        return dict(self.__dict__)


def claim_target(claim: dict) -> Target | None:
    """What the prediction column compares a single-condition claim with: its value in
    steps, 100% timeouts (of its phase's tasks) for "every task at 2000", a p value; None
    for a bound ("under N") or a shape ("peak at 2000")."""
    kind, value = claim["kind"], claim.get("value")
    if kind in ("approx_mean", "mean"):
        return Target(value, predict.STEPS)
    if kind == "all_timeouts":
        return Target(100.0, predict.PERCENT, phase=claim.get("phase"))
    if kind == "p_below":
        return Target(value, predict.P_VALUE)
    return None


class Comparison:
    """Computes our side of every published number from a collected study.

    ``study``: experiment name -> condition value -> its runs (``study.collect``).
    ``seeds_must_agree``: a pooled ``reproduced`` needs most seeds to reproduce too
    (``seeds disagree`` otherwise). The readings study's reports pass False: its rule,
    committed before it ran, scored the pooled verdict alone.
    """

    def __init__(
        self,
        study: dict[str, dict[Any, ConditionRuns]],
        published: dict,
        n_resamples: int,
        seed: int,
        margin: float = v.DEFAULT_MARGIN,
        seeds_must_agree: bool = True,
    ) -> None:
        self.study = study
        self.seeds_must_agree = seeds_must_agree
        self.published = published
        self.n_resamples = n_resamples
        self.seed = seed
        self.margin = margin
        self._cache: dict[tuple, v.Measured] = {}
        # row id -> the per-seed values its prediction cell came from (filled by rows())
        self.draws: dict[str, predict.Draws] = {}

    def measured(self, exp: str, value: Any, seed: int) -> v.Measured:
        """The tasks of one seed of a condition (or all pooled: ``seed=POOLED``)."""
        key = (exp, value, seed)
        if key not in self._cache:
            condition = self.study[exp][value]
            seeds = condition.seeds if seed == POOLED else [seed]
            tasks = pd.concat([condition.tasks(s) for s in seeds], ignore_index=True)
            comparison = compare_phases(tasks, self.n_resamples, self.seed)
            self._cache[key] = v.Measured(tasks, comparison, condition.max_steps)
        return self._cache[key]

    def stats(self, exp: str, value: Any, seed: int) -> PhaseComparison:
        return self.measured(exp, value, seed).comparison

    def evaluate(
        self,
        row: Row,
        exp: str,
        value: Any,
        rule: v.Evaluator,
        digits: int = 1,
        target: Target | None = None,
    ) -> Row:
        """Fill ``row`` with the pooled verdict of ``rule`` and each seed's."""
        condition = self.study.get(exp, {}).get(value)
        if condition is None or not condition.runs:
            return row
        row.profile = condition.profile or ""
        partial = condition.partial()
        if partial:
            row.verdict = f"partial: {partial}"
            return row

        def judge(seed: int) -> v.Evaluation:
            m = self.measured(exp, value, seed)
            return v.diverged(m.tasks) or rule(m)

        pooled = judge(POOLED)
        is_p = row.quantity == "t-test p"
        if pooled.verdict == v.DIVERGED:
            row.ours = pooled.ci  # where it diverged
        else:
            row.ours = v.fmt_p(pooled.value) if is_p else v.fmt(pooled.value, digits)
            row.ci = pooled.ci
            row.in_ci = "" if pooled.inside_ci is None else ("yes" if pooled.inside_ci else "no")
        row.verdict = pooled.verdict
        if len(condition.seeds) > 1:
            per_seed = {s: judge(s) for s in condition.seeds}
            values = np.array([e.value for e in per_seed.values() if e.verdict != v.DIVERGED])
            n_repro = sum(e.verdict == v.REPRODUCED for e in per_seed.values())
            shown = v.fmt_p if is_p else (lambda x: v.fmt(x, digits))
            row.seeds = f"{n_repro}/{len(per_seed)} reproduced; " + ", ".join(
                f"s{s}: {e.verdict}" + ("" if e.verdict == v.DIVERGED else f" ({shown(e.value)})")
                for s, e in per_seed.items()
            )
            if self._disagree(row.verdict, n_repro, len(per_seed)):
                row.verdict = v.SEEDS_DISAGREE
            if len(values) > 1:
                row.spread = mean_sd(values, digits)
            judged = [e.judged_value for e in per_seed.values() if e.verdict != v.DIVERGED]
            phase = getattr(target, "phase", None)  # the tasks a timeout rate counts
            counted = [len(v.all_steps(self.measured(exp, value, s).tasks, phase))
                       for s in condition.seeds]  # fmt: skip
            scale = target and predict.scale_of(target, condition.max_steps, counted)
            row.prediction = prediction_cell(judged, target, scale)
            if target is not None:
                self.draws[row.id] = predict.Draws(tuple(judged), target, scale)
        return row

    def _disagree(self, pooled: str, n_reproduced: int, n_seeds: int) -> bool:
        """A pooled ``reproduced`` that most seeds do not share (with the rule on)."""
        return self.seeds_must_agree and pooled == v.REPRODUCED and 2 * n_reproduced <= n_seeds

    def table1_rows(self) -> list[Row]:
        rows = []
        table = self.published["table1"]
        for entry in table["rows"]:
            n = entry["targets"]
            diff = entry["mean_test"] - entry["mean_train"]
            where = table["where"] + f", {n} targets"
            m = self.margin
            specs = [
                ("mean_test", "mean test [steps]", f"{entry['mean_test']}",
                 v.mean_rule(TEST, entry["mean_test"], diff, m), Target(entry["mean_test"])),
                ("mean_train", "mean training [steps]", f"{entry['mean_train']}",
                 v.mean_rule(TRAIN, entry["mean_train"], diff, m), Target(entry["mean_train"])),
                ("test_ci", "test 95% CI [steps]", "{}-{}".format(*entry["test_ci"]),
                 v.interval_rule(TEST, entry["test_ci"], m), Target(np.mean(entry["test_ci"]))),
                ("train_ci", "training 95% CI [steps]", "{}-{}".format(*entry["train_ci"]),
                 v.interval_rule(TRAIN, entry["train_ci"], m),
                 Target(np.mean(entry["train_ci"]))),
                ("p_value", "t-test p", entry["p_value"], v.p_class_rule(entry["p_value"]),
                 Target(p_class=entry["p_value"])),
            ]  # fmt: skip
            for key, quantity, published, rule, target in specs:
                row = Row(f"table1_{n}_{key}", where, quantity, published)
                if key == "train_ci" and "flag" in entry:
                    row.published += " (as printed; flagged)"
                rows.append(self.evaluate(row, "fig4_target_count", n, rule, target=target))
        return rows

    def claim_rows(self) -> list[Row]:
        rows = []
        for claim in self.published["claims"]:
            exp = claim["experiment"]
            (values,) = claim["conditions"].values()
            values = values if isinstance(values, list) else [values]
            kind = claim["kind"]
            if kind == "approx_speedup":
                rows += [self.speedup_row(claim, n) for n in values]
                continue
            if kind == "completion_deficit":
                rows.append(self.completion_deficit_row(claim))
                continue
            rows.append(self.claim_row(claim, exp, values[0]))
        return rows

    def claim_row(self, claim: dict, exp: str, value: Any) -> Row:
        """The row of a single-condition claim, judged on ``study[exp][value]``."""
        quantity, published, rule = self.claim_rule(claim)
        row = Row(claim["id"], claim["where"], quantity, published)
        return self.evaluate(row, exp, value, rule, target=claim_target(claim))

    def claim_rule(self, claim: dict) -> tuple[str, str, v.Evaluator]:
        """(quantity, published text, evaluator) of a single-condition claim."""
        kind, value, phase = claim["kind"], claim.get("value"), claim.get("phase")
        if kind == "approx_mean":
            return "mean steps per task", f"~{value}", v.approx_mean_rule(value, self.margin)
        if kind == "mostly_timeouts":
            return "timeouts [%]", "not completed, peak at 2000", v.timeouts_rule(phase, True)
        if kind == "mean_below":
            rule = v.mean_below_rule(value, self.n_resamples, self.seed)
            return "mean steps per task", f"< {value}", rule
        if kind == "all_timeouts":
            quantity = "timeouts [%]" + (f" ({phase})" if phase else "")
            return quantity, "every task at 2000", v.timeouts_rule(phase, False)
        if kind == "mean":
            return f"mean {phase} [steps]", f"{value}", v.mean_rule(phase, value, None, self.margin)
        if kind == "p_below":
            return "t-test p", f"{value}", v.p_below_rule()
        raise ValueError(f"published.yaml: unknown claim kind {kind!r}")

    def speedup_row(self, claim: dict, n_targets: int) -> Row:
        """The "~15% faster in test" claim at one target count."""
        row = Row(f"{claim['id']}_{n_targets}", claim["where"],
                  f"speed-up test vs training [%], {n_targets} targets", "~15")  # fmt: skip
        rule = v.speedup_rule(claim["value"])
        speedup = Target(claim["value"], predict.RELATIVE)
        return self.evaluate(row, claim["experiment"], n_targets, rule, target=speedup)

    def completion_deficit_row(self, claim: dict) -> Row:
        """Fig 2: how many fewer tasks the smaller ensembles complete [%]."""
        exp = claim["experiment"]
        (values,) = claim["conditions"].values()
        small, large = values
        row = Row(claim["id"], claim["where"],
                  f"fewer tasks completed, {small} vs {large} neurons [%]", "10-15")  # fmt: skip
        conditions = self.study.get(exp, {})
        if small not in conditions or large not in conditions:
            return row
        seeds = sorted(set(conditions[small].seeds) & set(conditions[large].seeds))
        partial = conditions[small].partial() or conditions[large].partial()
        if not seeds or partial:
            row.verdict = f"partial: {partial}" if partial else row.verdict
            return row

        def completion(value: Any, among: list[int]) -> float:
            tasks = [self.measured(exp, value, s).tasks for s in among]  # read once, cached
            return float(pd.concat(tasks).reached.mean())

        def deficit(among: list[int]) -> float:
            """Over the tasks of the seeds ``among``, pooled: both sizes on the same seeds."""
            c_small, c_large = completion(small, among), completion(large, among)
            return 100.0 * (c_large - c_small) / c_large if c_large else float("nan")

        low, high = claim["range"]

        def verdict(d: float) -> str:
            if low - v.DEFICIT_SLACK <= d <= high + v.DEFICIT_SLACK:
                return v.REPRODUCED
            return v.DIRECTION if d > 0 else v.NOT_REPRODUCED

        pooled = deficit(seeds)
        row.ours, row.verdict = v.fmt(pooled), verdict(pooled)
        row.profile = conditions[small].profile or ""
        if len(seeds) > 1:
            per_seed = np.array([deficit([s]) for s in seeds])
            n_repro = sum(verdict(d) == v.REPRODUCED for d in per_seed)
            row.seeds = f"{n_repro}/{len(seeds)} reproduced"
            if self._disagree(row.verdict, n_repro, len(seeds)):
                row.verdict = v.SEEDS_DISAGREE
            row.spread = mean_sd(per_seed, 1)
            centre = float(np.mean(claim["range"]))  # the published "10-15%"
            draws = predict.Draws(tuple(per_seed.tolist()), Target(centre, predict.RELATIVE),
                                  predict.Scale(predict.RELATIVE))  # fmt: skip
            row.prediction = prediction_cell(list(draws.values), draws.target, draws.scale)
            self.draws[row.id] = draws
            unpaired = self.study.get(UNPAIRED.name, {}).get(small)
            if unpaired is not None:
                unpaired_cell = predict.unpaired_deficit_cell(conditions[large], unpaired, centre)
                row.prediction_unpaired = unpaired_cell
        return row

    def rows(self) -> list[Row]:
        return self.table1_rows() + self.claim_rows()
