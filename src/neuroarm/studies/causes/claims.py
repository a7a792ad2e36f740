"""The cause of each published number that does not reproduce (``causes_rule.md``, "The
cause of each number that does not reproduce").

The rule names, per claim, the causes that bear on it (:data:`CLAIM_CAUSES`). A cause
*explains* a number only if it is confirmed and its effect moves our value towards the
published one. Its effect is measured on the study's runs (seeds 200-202 pooled) as the
change of the same number from a baseline reading to the cause's reading
(:data:`CONTRASTS`; each changes one factor of the default reading, mid / joint_range /
first touch), by the comparison report's own computation, on the row the claim is about;
a claim whose row the study did not run takes the effect of the study's rows of its kind
(Table 1 at 6 and 9 targets for Table 1's other target counts, R4 for Fig 5 C). Our value
moved by that effect (x ratio for a number in steps, + difference for one in percent) is
*towards* the published value if it lands closer to it than ours does.

H4 and H5 predict that a factor does not matter: confirmed, they say why our value stays
where it is, and move nothing, so they never explain a number by this definition; their
effect sizes are shown. Fig 2's deficit also has the PES side test: it explains the
deficit if its verdict (on the same code) supports the hypothesis and its deficit lies
closer to the paper's than nengo's rule's.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.studies.causes import judge as j
from neuroarm.studies.causes import measure as m
from neuroarm.studies.causes.words import (
    NONE_EXPLAINS,
    NONE_TESTED,
    REFERENCE_REPRODUCES,
    WAITING,
)
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.comparison import Comparison, Row
from neuroarm.studies.common.experiments import ConditionRuns, published
from neuroarm.studies.distance import measure as distance
from neuroarm.studies.distance.measure import Law, implied_spacing
from neuroarm.studies.pes_scaling import measure as pes
from neuroarm.studies.readings.holdout import holdout_numbers

DEFAULT = ("mid", "joint_range", m.FIRST_TOUCH)
REFERENCE = ("reference", "joint_range", m.FIRST_TOUCH)
# cause -> (baseline reading, the cause's reading)
CONTRASTS = {
    "H1": (DEFAULT, REFERENCE),
    "H2": (DEFAULT, ("mid", "calibrate", m.FIRST_TOUCH)),
    "H3": (DEFAULT, ("mid", "joint_range", m.DWELL)),
}
# the comparison's experiment and condition each row answers (R4 answers three)
ROW_CONDITIONS = {
    "R1": (("fig4_target_count", 6),),
    "R2": (("fig4_target_count", 9),),
    "R3": (("fig2_ensemble_size", 2500),),
    "R4": (("fig2_ensemble_size", 5000), ("fig3_learning_rate", 5e-5),
           ("fig5_training_variants", "paper")),
    "R5": (("fig2_ensemble_size", 10000),),
    "R6": (("fig3_learning_rate", 1e-3),),
    "R7": (("fig3_learning_rate", 1e-5),),
}  # fmt: skip
DECISION_TARGETS = (6, 9)  # Table 1's target counts the study ran (R1, R2)
REPLACE_BY = 2  # a reading replaces best_fit only if its score exceeds best_fit's by this
TABLE1_MEANS = ("mean_test", "mean_train", "test_ci", "train_ci")


def claim_causes(row_id: str) -> tuple[str, ...]:
    """The causes the rule's table says bear on a comparison row ((): none tested)."""
    table1 = re.fullmatch(r"table1_(\d)_(\w+)", row_id)
    if table1:
        return ("H1", "H2", "H3") if table1.group(2) in TABLE1_MEANS else ()
    if row_id in ("fig5c_test_mean", "fig5d_test_mean", "fig5d_train_mean"):
        return ("H1", "H2", "H3")
    if row_id.startswith("speedup_5_6_9_"):
        return ("H1", "H3")
    return {"fewer_tasks_2500": ("H4", "side test"), "lr_1e-3_steps": ("H5", "H2"),
            "lr_1e-5_timeouts": ("H5", "H2")}.get(row_id, ())  # fmt: skip


def measured_on(row_id: str) -> tuple[str, ...]:
    """The comparison rows whose effect stands for ``row_id``'s: itself if the study ran
    it, else the study's rows of its kind."""
    table1 = re.fullmatch(r"table1_(\d)_(\w+)", row_id)
    if table1 and int(table1.group(1)) not in DECISION_TARGETS:
        return tuple(f"table1_{n}_{table1.group(2)}" for n in DECISION_TARGETS)
    speedup = re.fullmatch(r"speedup_5_6_9_(\d)", row_id)
    if speedup and int(speedup.group(1)) not in DECISION_TARGETS:
        return tuple(f"speedup_5_6_9_{n}" for n in DECISION_TARGETS)
    return ("fig5d_test_mean",) if row_id == "fig5c_test_mean" else (row_id,)


def number(text: str) -> float:
    """A comparison cell as a number: the value, an interval's centre, NaN otherwise."""
    # a minus after a digit joins an interval's ends ("743.93-770.68"); elsewhere a sign
    found = [float(x) for x in re.findall(r"(?<![\d.])-?\d+(?:\.\d+)?(?:e-?\d+)?", str(text))]
    return float(np.mean(found)) if found and len(found) <= 2 else float("nan")


def published_value(row: Any) -> float:
    """The published number a row is compared with (100 for "every task at 2000" and
    "not completed")."""
    if "every task" in str(row.published) or "not completed" in str(row.published):
        return 100.0
    return number(row.published)


def additive(row: Any) -> bool:
    """Whether a row's number is in percent (an effect adds) rather than steps (scales)."""
    return "%" in str(row.quantity)


def reading_study(runs: pd.DataFrame, reading: tuple[str, str, str]) -> dict[str, dict]:
    """The comparison's study of one reading's runs: experiment -> value -> its runs."""
    mine = runs[(runs.region == reading[0]) & (runs.scaling == reading[1])
                & (runs.reach == reading[2])]  # fmt: skip
    study: dict[str, dict[Any, ConditionRuns]] = {}
    for row, group in mine.groupby("row"):
        for experiment, value in ROW_CONDITIONS[row]:
            condition = ConditionRuns(value, "paper")
            for run in group.itertuples():
                condition.runs[int(run.seed)] = Path(run.run_dir)
                condition.status[int(run.seed)] = str(run.status)
            study.setdefault(experiment, {})[value] = condition
    return study


@dataclass
class Evidence:
    """What the study measured, for the claims: its runs, verdicts and laws."""

    runs: pd.DataFrame
    hypotheses: dict[str, j.Hypothesis]  # "H1" .. "H5"
    laws: dict[str, Law]
    side_test: tuple[str, float, float] | None  # (verdict, side deficit, nengo's deficit)
    settings: Any

    @property
    def finished(self) -> bool:
        return len(self.runs) >= m.EXPECTED_RUNS

    def comparison(self, reading: tuple[str, str, str]) -> Comparison:
        """The comparison report's computation on one reading's runs of the study."""
        s = self.settings
        study = reading_study(self.runs, reading)
        return Comparison(study, published(), s.n_resamples, s.seed, s.margin)

    @cached_property
    def _rows(self) -> dict[tuple[str, str, str], dict[str, Row]]:
        """Every comparison row of each reading the contrasts name."""
        readings = {reading for pair in CONTRASTS.values() for reading in pair}
        return {reading: {r.id: r for r in self.comparison(reading).rows()} for reading in readings}

    def value(self, reading: tuple[str, str, str], row_id: str) -> float:
        row = self._rows[reading].get(row_id)
        return float("nan") if row is None or row.verdict == v.NOT_RUN else number(row.ours)

    def verdict(self, reading: tuple[str, str, str], row_id: str) -> str:
        row = self._rows[reading].get(row_id)
        return v.NOT_RUN if row is None else row.verdict


def gather(settings: Any) -> Evidence:
    """The study's evidence from the records under ``settings.results_root`` (its runs
    alone until all of them have finished: no verdict is given before)."""
    runs = m.study_runs(settings.results_root)
    if len(runs) < m.EXPECTED_RUNS:
        return Evidence(runs, {}, {}, None, settings)
    laws = laws_of(settings.results_root)
    hypotheses = {h.name.split()[0]: h for h in j.all_hypotheses(runs, laws)}
    reading = next(iter(settings.paper_readings.values()))
    side = pes.side_test_runs(settings.results_root, reading)
    side_test = pes.side_test_verdict(side) if any(r.rule == pes.SIDE for r in side) else None
    return Evidence(runs, hypotheses, laws, side_test, settings)


def laws_of(results_root: Path) -> dict[str, Law]:
    """The distance law of each scaling, fitted as ``distance_law.md`` is."""
    tasks = distance.test_tasks(results_root)
    return {s: distance.fit_law(g) for s, g in tasks.groupby("scaling", sort=False)}


def moved(ours: float, effect: float, is_additive: bool) -> float:
    return ours + effect if is_additive else ours * effect


def contrast_text(cause: str, row: Any, evidence: Evidence) -> tuple[str, bool]:
    """One reading-contrast cause's clause for a row, and whether it explains it."""
    baseline, reading = CONTRASTS[cause]
    verdict = evidence.hypotheses[cause].verdict
    sources = measured_on(row.id)
    before = np.array([evidence.value(baseline, s) for s in sources])
    after = np.array([evidence.value(reading, s) for s in sources])
    is_additive = additive(row)
    effects = after - before if is_additive else after / before
    if not np.isfinite(effects).any():
        return f"{cause} {verdict}, effect not measured", False
    effect = float(np.nanmean(effects))
    ours, target = number(row.ours), published_value(row)
    towards = abs(moved(ours, effect, is_additive) - target) < abs(ours - target)
    shown = f"{effect:+.1f} points" if is_additive else f"x{effect:.2f}"
    where = "" if sources == (row.id,) else f" (measured on {', '.join(sources)})"
    label = "/".join(reading[k] for k in range(3) if reading[k] != baseline[k])
    direction = "towards" if towards else "away from"
    text = f"{cause} {verdict}: {label} {shown}{where}, {direction} the paper"
    law = evidence.laws.get("joint_range")
    if cause == "H1" and is_mean(row) and law is not None:
        text += f"; the paper's value implies a mean reach of {implied_spacing(law, target):.3f} m"
    return text, verdict == j.CONFIRMED and towards


def is_mean(row: Any) -> bool:
    """A row whose number is a mean in steps (H1 gives the reach it implies)."""
    return str(row.quantity).startswith("mean ") and "steps" in str(row.quantity)


def null_text(cause: str, evidence: Evidence) -> str:
    """A null hypothesis's clause: its verdict and its effect (H5 as a ratio)."""
    hypothesis = evidence.hypotheses[cause]
    shown = hypothesis.groups[0].interval.text(2, ratio=cause == "H5")
    return f"{cause} {hypothesis.verdict} ({shown}; a null effect moves nothing)"


def side_test_text(row: Any, evidence: Evidence) -> tuple[str, bool]:
    if evidence.side_test is None:
        return "side test not judged yet", False
    verdict, side, nengo = evidence.side_test
    target = published_value(row)
    towards = abs(side - target) < abs(nengo - target)
    direction = "towards" if towards else "away from"
    text = (f"PES side test: {verdict} (deficit {side:.1f}% against {nengo:.1f}% under "
            f"nengo's rule on the same code, {direction} the paper)")  # fmt: skip
    return text, verdict == pes.SUPPORTS and towards


def cause_cell(row: Any, evidence: Evidence | None) -> str:
    """The comparison's cause column for one row."""
    if row.verdict == v.REPRODUCED:
        return ""
    causes = claim_causes(row.id)
    if not causes:
        return NONE_TESTED
    if evidence is None or not evidence.finished:
        done = 0 if evidence is None else len(evidence.runs)
        return f"{WAITING} ({done} of {m.EXPECTED_RUNS} runs)"
    clauses, explained = [], []
    for cause in causes:
        if cause in CONTRASTS:
            text, explains = contrast_text(cause, row, evidence)
        elif cause == "side test":
            text, explains = side_test_text(row, evidence)
        else:
            text, explains = null_text(cause, evidence), False
        clauses.append(text)
        explained += [cause] if explains else []
    head = f"explained by {', '.join(explained)}" if explained else NONE_EXPLAINS
    reference = evidence.verdict(REFERENCE, row.id)
    if reference == v.REPRODUCED:
        head += f"; {REFERENCE_REPRODUCES}"
    return f"{head}. " + "; ".join(clauses)


def reading_scores(evidence: Evidence) -> pd.DataFrame:
    """Each of the 12 readings' score on the decision's 13 numbers (seeds 200-202
    pooled, the comparison's seeds rule), its finished runs and diverged runs."""
    rows = []
    readings = evidence.runs[j.READING].drop_duplicates().itertuples(index=False)
    for reading in sorted(tuple(r) for r in readings):
        numbers = holdout_numbers(evidence.comparison(reading), published(), DECISION_TARGETS)
        rows.append({**dict(zip(j.READING, reading, strict=True)),
                     "score": sum(r.verdict == v.REPRODUCED for r in numbers),
                     "numbers": len(numbers)})  # fmt: skip
    return pd.DataFrame(rows)


def decision(scores: pd.DataFrame, finished: bool) -> str:
    """The rule's decision: a reading replaces best_fit only if its score exceeds
    best_fit's by at least 2 (a tie at the top between such readings keeps best_fit)."""
    if not finished:
        return "not decided yet: the study's runs are not all finished"
    keyed = scores.set_index(j.READING).score
    best = int(keyed.loc[DEFAULT])
    top = keyed.drop(DEFAULT)
    winners = top[top == top.max()]
    if top.max() < best + REPLACE_BY:
        needed = best + REPLACE_BY
        return f"best_fit stays the default (its score {best}; no reading scores {needed} or more)"
    if len(winners) > 1:
        return f"best_fit stays the default: {len(winners)} readings tie at {int(top.max())}"
    name = " / ".join(winners.index[0])
    return f"{name} replaces best_fit as the default ({int(top.max())} against {best})"
