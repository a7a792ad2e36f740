"""The readings study: which reading of the paper's silent choices reproduces its claims.

A *reading* is one set of values for the choices the paper leaves open (load, target
geometry, controller gains, network details, reach threshold), read from each stored
run's config. Every reading is run at the fit set's six conditions (``conf/condition/``)
and judged claim by claim with the report's verdict rules on the seeds' tasks pooled.
Its score and the ranking follow the rule fixed before the study's data was read
(``readings_rule.md``): the number of fit-set claims reproduced, ties
broken by the mean |log(ours / published)| over the fit-set means.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.config.compose import compose
from neuroarm.recording.listing import find_runs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import read_metadata, readable
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.comparison import Comparison
from neuroarm.studies.common.experiments import ConditionRuns
from neuroarm.studies.common.reading_names import factor_levels, reading_name
from neuroarm.studies.common.transitions import consecutive_distance

STAGES = ("readings_screen", "readings_ofat", "readings_confirm")
# the hold-out's runs (src/neuroarm/studies/readings/readings_holdout_rule.md) join the stage 3
# reading with the same factor levels; they never enter its fit-set score
HOLDOUT_STAGE = "readings_holdout"
JOINS = {HOLDOUT_STAGE: "readings_confirm"}


@dataclass(frozen=True)
class Condition:
    """A condition of the study as its stored config shows it (read from its
    ``conf/condition/<name>.yaml``, :func:`from_conf`), and where the published claims
    look for it: (experiment of published.yaml, value)."""

    task: str
    rate: float | None  # None: any learning rate (lr 0 in both phases)
    places: tuple[tuple[str, Any], ...]
    n_neurons: int
    n_targets: int

    def matches(self, cfg: Any) -> bool:
        return (
            cfg.task.name == self.task
            and (self.rate is None or math.isclose(cfg.learning_rate, self.rate))
            and int(cfg.n_neurons) == self.n_neurons
            and int(cfg.n_targets) == self.n_targets
        )


def from_conf(name: str, places: tuple[tuple[str, Any], ...]) -> Condition:
    """The condition ``+condition=<name>`` composes (its task, learning rate, ensemble
    size and target count; no learning rate where both phases learn at 0)."""
    cfg = compose(f"+condition={name}")
    frozen = cfg.task.train_learning_rate == 0 and cfg.task.test_learning_rate == 0
    rate = None if frozen else float(cfg.learning_rate)
    return Condition(cfg.task.name, rate, places, int(cfg.n_neurons), int(cfg.n_targets))


FIG5 = "fig5_training_variants"
# each condition of conf/condition/ and where the published claims look for it
PLACES = {
    "fig5a_no_learning": ((FIG5, "no_learning"),),
    "fig5b_frozen_test": ((FIG5, "frozen_test"),),
    "fig5c_test_only": ((FIG5, "test_only"),),
    "fig3d_lr5e-5": (("fig3_learning_rate", 5e-5), (FIG5, "paper"), ("fig2_ensemble_size", 5000)),
    "fig3b_lr1e-5": (("fig3_learning_rate", 1e-5),),
    "fig3a_lr1e-3": (("fig3_learning_rate", 1e-3),),
    # the hold-out's conditions
    "fig2_n2500": (("fig2_ensemble_size", 2500),),
    "table1_t5": (("fig4_target_count", 5),),
    "table1_t9": (("fig4_target_count", 9),),
}  # fmt: skip


@cache
def conditions() -> dict[str, Condition]:
    """Every condition of the study, by its conf/condition/ name."""
    return {name: from_conf(name, places) for name, places in PLACES.items()}


FIT_MEANS = ("fig5c_test_mean", "fig5d_train_mean", "fig5d_test_mean", "lr_1e-3_steps")


def is_measured(verdict: str) -> bool:
    """A verdict on data (not ``not run yet`` nor ``partial: ...``)."""
    return verdict != v.NOT_RUN and not verdict.startswith("partial")


def condition_of(cfg: Any) -> str | None:
    """The fit-set condition a run's config is, or None."""
    for name, condition in conditions().items():
        if condition.matches(cfg):
            return name
    return None


@dataclass
class Reading:
    """The runs of one reading: condition -> its runs (one per seed), and its levels."""

    name: str
    levels: dict[str, Any]
    stage: str
    profile: str
    conditions: dict[str, ConditionRuns]
    distances: list[float]

    def study(self) -> dict[str, dict[Any, ConditionRuns]]:
        """The reading's runs where the published claims look for them."""
        found: dict[str, dict[Any, ConditionRuns]] = {}
        for name, condition in self.conditions.items():
            for exp, value in conditions()[name].places:
                found.setdefault(exp, {})[value] = condition
        return found


def collect_readings(results_root: Path) -> list[Reading]:
    """Every reading with runs under ``results_root`` (stages of :data:`STAGES`; the
    hold-out's runs join their stage 3 reading)."""
    runs = find_runs(results_root)
    readings: dict[tuple, Reading] = {}
    if runs.empty:
        return []
    for row in runs[runs.experiment.isin([*STAGES, *JOINS])].itertuples():
        cfg = read_config(Path(row.run_dir))
        condition = condition_of(cfg)
        if condition is None or not readable(row.run_dir):
            continue
        levels = factor_levels(cfg)
        stage = JOINS.get(row.experiment, row.experiment)
        key = (stage, cfg.profile, *levels.values())
        reading = readings.setdefault(
            key, Reading(reading_name(levels), levels, stage, cfg.profile, {}, [])
        )
        runs_of = reading.conditions.setdefault(condition, ConditionRuns(condition, cfg.profile))
        runs_of.runs[int(cfg.seed)] = Path(row.run_dir)
        runs_of.status[int(cfg.seed)] = str(row.status)
        if condition == "fig3d_lr5e-5":
            reading.distances.append(
                consecutive_distance(read_metadata(row.run_dir)["targets_xyz"])
            )
    return list(readings.values())


def fit_claims(published: dict, fit_ids: list[str]) -> list[dict]:
    by_id = {claim["id"]: claim for claim in published["claims"]}
    return [by_id[i] for i in fit_ids]


def judge(reading: Reading, claims: list[dict], comparison_args: dict) -> dict[str, Any]:
    """One row of the report: each fit claim's number and verdict, the score, the tie-break."""
    comparison = Comparison(reading.study(), **comparison_args, seeds_must_agree=False)
    row: dict[str, Any] = {
        "reading": reading.name,
        "stage": reading.stage,
        "profile": reading.profile,
        **reading.levels,
        "target distance [m]": float(np.mean(reading.distances)) if reading.distances else math.nan,
        "seeds": max((len(c.seeds) for c in reading.conditions.values()), default=0),
    }
    logged: list[tuple[float, float]] = []
    measured = 0
    for claim in claims:
        exp = claim["experiment"]
        (value,) = claim["conditions"].values()
        result = comparison.claim_row(claim, exp, value)
        row[f"{claim['id']}: ours"] = result.ours
        row[f"{claim['id']}: verdict"] = result.verdict
        row[f"{claim['id']}: seeds"] = result.seeds
        measured += is_measured(result.verdict)
        if claim["id"] in FIT_MEANS and result.verdict not in (v.NOT_RUN, v.DIVERGED):
            ours = _number(result.ours)
            if ours and ours > 0:
                logged.append((ours, claim["value"]))
    row["claims measured"] = measured
    row["score"] = score([row[f"{c['id']}: verdict"] for c in claims])
    row["tie-break"] = tie_break(logged)
    return row


def score(verdicts: list[str]) -> int:
    """The rule's score: how many of the fit-set verdicts are ``reproduced`` (``direction
    only``, ``seeds disagree`` and the rest count nothing)."""
    return sum(verdict == v.REPRODUCED for verdict in verdicts)


def tie_break(pairs: list[tuple[float, float]]) -> float:
    """The rule's tie-break: mean |log(ours / published)| over (ours, published) means
    (inf when there is none), lower is better."""
    return float(np.mean([abs(math.log(ours / pub)) for ours, pub in pairs])) if pairs else math.inf


def best_first(rows: pd.DataFrame) -> pd.DataFrame:
    """The ranking: score descending, then tie-break ascending (stable otherwise)."""
    return rows.sort_values(["score", "tie-break"], ascending=[False, True], kind="stable")


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def ranking(readings: list[Reading], published: dict, fit_ids: list[str], **args) -> pd.DataFrame:
    """One row per reading, best first: score descending, then tie-break ascending."""
    claims = fit_claims(published, fit_ids)
    rows = [judge(r, claims, {"published": published, **args}) for r in readings]
    if not rows:
        return pd.DataFrame()
    return best_first(pd.DataFrame(rows))
