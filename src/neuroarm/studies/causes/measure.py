"""The causes study's runs (``causes_rule.md``): which reading and row each record is, and
the numbers the rule takes from it.

A reading is one of 12: target region (``mid``, ``spec``, ``reference``) x input scaling
(``joint_range``, ``calibrate``) x reach (first touch, ``task.dwell_steps=0``; or a 50-step
dwell), every one under gravity x4, the ``sct`` map, 64 bits, 5 ensembles and every other
choice at its default. A row is one of the paper's conditions (:data:`ROWS`). Per run:
the test and training means [steps, timeouts at 2000], the test and training reach rates,
c (the fraction of all tasks reached), the share of test tasks not reached, the status, the input
saturation and the mean reach d [m] of its test tasks (from the previous target).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.config.arm_checks import targets_seed_of
from neuroarm.recording.records import STATUS_COMPLETE, load_tasks, read_metadata
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.reading_names import SPEC_LEVELS, factor_levels
from neuroarm.studies.distance.measure import reach_distances
from neuroarm.task.schedule import TEST, TRAIN

EXPERIMENT = "causes"
SEEDS = (200, 201, 202)
REGIONS = ("mid", "spec", "reference")
SCALINGS = ("joint_range", "calibrate")
FIRST_TOUCH, DWELL = "first touch", "dwell 50"
REACHES = {0: FIRST_TOUCH, 50: DWELL}  # task.dwell_steps -> the reach criterion
LOAD = "gravity x4"
# row -> (targets, neurons, learning rate): Table 1 at 6 and 9 targets, Fig 2's sizes,
# Fig 3's learning rates (R4 is Fig 3's 5e-5 too)
ROWS = {
    "R1": (6, 5000, 5e-5),
    "R2": (9, 5000, 5e-5),
    "R3": (3, 2500, 5e-5),
    "R4": (3, 5000, 5e-5),
    "R5": (3, 10000, 5e-5),
    "R6": (3, 5000, 1e-3),
    "R7": (3, 5000, 1e-5),
}
FIRST_TOUCH_ONLY = ("R5",)  # a 10000-neuron run costs four of the others
# the 12 readings x 6 rows + the 6 first-touch readings x R5, per seed
RUNS_PER_SEED = len(REGIONS) * len(SCALINGS) * (len(REACHES) * len(ROWS) - len(FIRST_TOUCH_ONLY))
EXPECTED_RUNS = RUNS_PER_SEED * len(SEEDS)
# the factors every run shares, at the spec's level (common.reading_names.SPEC_LEVELS)
SHARED = ("kv", "vmax", "ensembles", "radius", "threshold", "map")
COLUMNS = ["region", "scaling", "reach", "row", "seed", "status", "test_mean", "train_mean",
           "test_reach", "train_reach", "completion", "test_timeouts", "input_clipped",
           "saturation", "mean_d", "run_name", "run_dir"]  # fmt: skip


def row_of(cfg: Any) -> str | None:
    """The row a config runs, or None."""
    for row, (targets, neurons, rate) in ROWS.items():
        if (int(cfg.n_targets), int(cfg.n_neurons)) == (targets, neurons) and bool(
            np.isclose(float(cfg.learning_rate), rate, rtol=1e-9, atol=0.0)
        ):
            return row
    return None


def reading_of_run(cfg: Any) -> tuple[str, str, str] | None:
    """(region, scaling, reach) of a stored ``causes`` config, or None if it is not one
    of the rule's runs (another seed, scale, load, precision or protocol, a factor off
    its default, or targets not drawn from the run's seed)."""
    if cfg.profile != "paper" or int(cfg.seed) not in SEEDS or cfg.task.name != "paper":
        return None
    if int(cfg.adaptation.get("precision", 64)) != 64 or targets_seed_of(cfg) != int(cfg.seed):
        return None
    if cfg.adaptation.get("pes_reference_neurons") is not None:
        return None
    levels = factor_levels(cfg)
    if levels["load"] != LOAD or any(levels[k] != SPEC_LEVELS[k] for k in SHARED):
        return None
    if levels["geometry"] not in REGIONS or levels["scaling"] not in SCALINGS:
        return None
    if levels["dwell"] not in REACHES:
        return None
    return levels["geometry"], levels["scaling"], REACHES[levels["dwell"]]


def run_numbers(tasks: pd.DataFrame) -> dict[str, float]:
    """The rule's numbers of one run's task table (a test timeout: a test task not
    reached)."""
    test, train = tasks[tasks.phase == TEST], tasks[tasks.phase == TRAIN]
    distances = pd.Series(reach_distances(tasks), index=tasks.index)
    return {
        "test_mean": float(test.steps.astype(float).mean()),
        "train_mean": float(train.steps.astype(float).mean()),
        "test_reach": float(test.reached.mean()),
        "train_reach": float(train.reached.mean()),
        "completion": float(tasks.reached.mean()),
        "test_timeouts": float((~test.reached).mean()),
        "mean_d": float(distances[tasks.phase == TEST].mean()),
    }


def _saturation(run_dir: Path) -> tuple[float, str]:
    saturation = read_metadata(run_dir).get("input_saturation") or {}
    return float(saturation.get("input_clipped_fraction", np.nan)), str(
        saturation.get("label", "unmeasured")
    )


def study_runs(results_root: Path) -> pd.DataFrame:
    """One row per finished run of the study (:data:`COLUMNS`)."""
    rows = []
    for found, cfg in finished_runs(results_root, EXPERIMENT):
        reading, row = reading_of_run(cfg), row_of(cfg)
        if reading is None or row is None:
            continue
        if row in FIRST_TOUCH_ONLY and reading[2] != FIRST_TOUCH:
            continue
        clipped, label = _saturation(Path(found.run_dir))
        rows.append(
            {
                **dict(zip(("region", "scaling", "reach"), reading, strict=True)),
                "row": row,
                "seed": int(cfg.seed),
                "status": str(found.status),
                **run_numbers(load_tasks(found.run_dir)),
                "input_clipped": clipped,
                "saturation": label,
                "run_name": Path(found.run_dir).name,
                "run_dir": Path(found.run_dir),
            }
        )
    return refuse_duplicates(pd.DataFrame(rows, columns=COLUMNS))


class DuplicateRuns(ValueError):
    """Two finished records are one reading, row and seed: the study would pick one."""


def refuse_duplicates(runs: pd.DataFrame) -> pd.DataFrame:
    """``runs`` unchanged, or :class:`DuplicateRuns` naming the first two records that
    answer one reading, row and seed."""
    keys = ["region", "scaling", "reach", "row", "seed"]
    twice = runs[runs.duplicated(keys, keep=False)]
    if not twice.empty:
        first = twice[twice[keys].eq(twice[keys].iloc[0]).all(axis=1)]
        names = " and ".join(first.run_name)
        raise DuplicateRuns(
            f"two finished records of one reading, row and seed: {names}; "
            "move one to another results root"
        )
    return runs


def complete(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that enter the comparisons: a diverged run leaves every one."""
    return runs[runs.status == STATUS_COMPLETE]
