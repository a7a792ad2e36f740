"""The readings study: which reading of the paper's silent choices reproduces its claims.

A *reading* is one set of values for the choices the paper leaves open (load, target
geometry, controller gains, network details, reach threshold), read from each stored
run's config. Every reading is run at the fit set's six conditions (``conf/condition/``)
and judged claim by claim with the report's verdict rules on the seeds' tasks pooled.
Its score and the ranking follow the rule fixed before the study's data was read
(``src/neuroarm/data/readings_rule.md``): the number of fit-set claims reproduced, ties
broken by the mean |log(ours / published)| over the fit-set means.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from neuroarm.runs.records import CONFIG_FILE, find_runs, read_metadata, readable
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.experiments import EXPERIMENTS, ConditionRuns
from neuroarm.studies.paper.comparison import Comparison

STAGES = ("readings_screen", "readings_ofat", "readings_confirm")
# the hold-out's runs (src/neuroarm/data/readings_holdout_rule.md) join the stage 3
# reading with the same factor levels; they never enter its fit-set score
HOLDOUT_STAGE = "readings_holdout"
JOINS = {HOLDOUT_STAGE: "readings_confirm"}


@dataclass(frozen=True)
class Condition:
    """A condition of the study (``conf/condition/``) as its stored config shows it, and
    where the published claims look for it: (experiment of published.yaml, value)."""

    task: str
    rate: float | None  # None: any learning rate (lr 0 throughout)
    places: tuple[tuple[str, Any], ...]
    n_neurons: int = 5000
    n_targets: int = 3

    def matches(self, cfg: Any) -> bool:
        return (
            cfg.task.name == self.task
            and (self.rate is None or math.isclose(cfg.learning_rate, self.rate))
            and int(cfg.n_neurons) == self.n_neurons
            and int(cfg.n_targets) == self.n_targets
        )


FIG5 = "fig5_training_variants"
CONDITIONS = {
    "fig5a_no_learning": Condition("no_learning", None, ((FIG5, "no_learning"),)),
    "fig5b_frozen_test": Condition("frozen_test", 5e-5, ((FIG5, "frozen_test"),)),
    "fig5c_test_only": Condition("test_only", 5e-5, ((FIG5, "test_only"),)),
    "fig3d_lr5e-5": Condition(
        "paper", 5e-5,
        (("fig3_learning_rate", 5e-5), (FIG5, "paper"),
         ("fig2_ensemble_size", 5000)),
    ),
    "fig3b_lr1e-5": Condition("paper", 1e-5, (("fig3_learning_rate", 1e-5),)),
    "fig3a_lr1e-3": Condition("paper", 1e-3, (("fig3_learning_rate", 1e-3),)),
    # the hold-out's conditions
    "fig2_n2500": Condition("paper", 5e-5, (("fig2_ensemble_size", 2500),), n_neurons=2500),
    "table1_t5": Condition("paper", 5e-5, (("fig4_target_count", 5),), n_targets=5),
    "table1_t9": Condition("paper", 5e-5, (("fig4_target_count", 9),), n_targets=9),
}  # fmt: skip
FIT_MEANS = ("fig5c_test_mean", "fig5d_train_mean", "fig5d_test_mean", "lr_1e-3_steps")
GEOMETRIES = {(0.6, 0.15): "spec", (0.4, 0.1): "mid", (0.25, 0.05): "tight"}
# the spec's value of each factor beyond load and geometry (conf/ defaults): a reading's
# name lists the factors where it differs, so "/ scaling calibrate" marks the records of
# the calibrated, clipped input that every study used before joint_range became the default
SPEC_LEVELS = {
    "kv": "sqrt(2 kp)",
    "vmax": 0.5,
    "ensembles": 5,
    "radius": "sqrt(d)",
    "scaling": "joint_range",
    "threshold": 0.02,
    "dwell": 0,
    "map": "sct",
}
# the input map of the records made before adaptation.input_map existed
EARLIER_MAP = "tfww"


def rule_text(name: str = "readings_rule.md") -> str:
    """The selection rule (or the hold-out's: ``readings_holdout_rule.md``), as committed
    before the runs it judges."""
    return resources.files("neuroarm.data").joinpath(name).read_text()


def is_measured(verdict: str) -> bool:
    """A verdict on data (not ``not run yet`` nor ``partial: ...``)."""
    return verdict != v.NOT_RUN and not verdict.startswith("partial")


def load_level(cfg: Any) -> str:
    if cfg.load.name == "extra_gravity":
        return f"gravity x{cfg.load.factor:g}"
    if cfg.load.name == "point_mass":
        return f"point mass {cfg.load.mass_kg:g} kg"
    return cfg.load.name


def factor_levels(cfg: Any) -> dict[str, Any]:
    """The reading a run's config is under: one value per factor of the study."""
    region = (float(cfg.arm.targets.perturbation), float(cfg.arm.targets.min_separation))
    c, a = cfg.controller, cfg.adaptation
    return {
        "load": load_level(cfg),
        "geometry": GEOMETRIES.get(region, f"±{region[0]:g} rad, >= {region[1]:g} m"),
        "kv": "sqrt(2 kp)" if c.kv is None else float(c.kv),
        "vmax": float(c.vmax),
        "ensembles": int(a.n_ensembles),
        "radius": "sqrt(d)" if a.radius is None else float(a.radius),
        "scaling": scaling_of(cfg),
        "threshold": float(cfg.task.threshold),
        "dwell": int(cfg.task.get("dwell_steps", 0)),  # the records before the key: 0
        "map": input_map_of(cfg),
    }


def input_map_of(cfg: Any) -> str:
    """The network's input map of a stored config (``tfww`` for the records made before
    the key existed); the spec's level for the other adaptive terms, which have none."""
    if cfg.adaptation.get("name", "network") != "network":
        return SPEC_LEVELS["map"]
    return str(cfg.adaptation.get("input_map", EARLIER_MAP))


def scaling_of(cfg: Any) -> str:
    """The network's input scaling mode of a stored config; the spec's level for the
    other adaptive terms, which scale no input (their records' mode is not theirs)."""
    if cfg.adaptation.get("name", "network") != "network":
        return SPEC_LEVELS["scaling"]
    return str(cfg.arm.input_scaling.mode)


def factors_of_reading(name: str) -> str:
    """A reading's name without its input parts (``map ...``, ``scaling ...``), for a
    label that names the input apart: "gravity x4 / mid / scaling calibrate" ->
    "gravity x4 / mid"."""
    return " / ".join(p for p in name.split(" / ") if not p.startswith(("map ", "scaling ")))


def scaling_of_reading(name: str) -> str:
    """The input scaling a reading's name says (``... / scaling calibrate``), else the
    spec's."""
    for part in name.split(" / "):
        if part.startswith("scaling "):
            return part.removeprefix("scaling ")
    return SPEC_LEVELS["scaling"]


def map_of_reading(name: str) -> str:
    """The input map a reading's name says (``... / map tfww``), else the spec's."""
    for part in name.split(" / "):
        if part.startswith("map "):
            return part.removeprefix("map ")
    return SPEC_LEVELS["map"]


def spec_reading(input_map: str = SPEC_LEVELS["map"], scaling: str = SPEC_LEVELS["scaling"]) -> str:
    """The spec reading's name with the input map ``input_map`` and input ``scaling``."""
    levels = {**SPEC_LEVELS, "load": "gravity x4", "geometry": "spec"}
    return reading_name({**levels, "map": input_map, "scaling": scaling})


def reading_name(levels: dict[str, Any]) -> str:
    """``load / geometry`` plus every other factor that differs from the spec."""
    changed = [f"{k} {levels[k]}" for k, spec in SPEC_LEVELS.items() if levels[k] != spec]
    return " / ".join([levels["load"], levels["geometry"], *changed])


def reading_of(cfg: Any, load: str | None = None) -> str:
    """The reading name of a stored config, or "not recorded" if it lacks a factor's key;
    with ``load``, the name it would have with that load level in place of its own."""
    try:
        levels = factor_levels(cfg)
    except OmegaConfBaseException:
        return "not recorded"
    return reading_name(levels if load is None else {**levels, "load": load})


def under_reading(name: str) -> Callable[[Any], bool]:
    """Whether a stored config counts for the reading ``name``: it is under that reading,
    or it belongs to an experiment whose own factor is the load (the load sensitivity,
    point_mass beside the reading's load) and is under the reading in everything else."""
    reading_load = name.split(" / ")[0]  # reading_name puts the load first
    varies_load = {e.name for e in EXPERIMENTS if "load" in e.keys}

    def counts(cfg: Any) -> bool:
        own_factor = cfg.get("experiment_name") in varies_load
        return reading_of(cfg, reading_load if own_factor else None) == name

    return counts


def condition_of(cfg: Any) -> str | None:
    """The fit-set condition a run's config is, or None."""
    for name, condition in CONDITIONS.items():
        if condition.matches(cfg):
            return name
    return None


def consecutive_distance(targets_xyz: list[list[float]]) -> float:
    """Mean distance [m] between consecutive targets of the training cycle 1..N, 1."""
    t = np.asarray(targets_xyz, dtype=float)
    return float(np.mean(np.linalg.norm(t - np.roll(t, -1, axis=0), axis=1)))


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
            for exp, value in CONDITIONS[name].places:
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
        cfg = OmegaConf.load(Path(row.run_dir) / CONFIG_FILE)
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
