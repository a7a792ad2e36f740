"""The distance law of ``causes_rule.md``: a test task's steps against how far it reaches.

Each test task starts where the previous task ended (the arm is never reset), so its reach
is d = |target - previous target| [m]. Under the OSC's speed limit vmax [m/s] travel takes
d / (vmax dt) steps (2000 per metre at 0.5 m/s and dt = 1 ms), whatever the network
learned. The law, per input scaling, is the straight line

    steps = a + b d

by ordinary least squares over every test task (timeouts at their 2000 steps) of the
records the rule names (:func:`law_records`), both target regions pooled: if a region
acted through its spacing alone, one line would serve both. A run's predicted test mean
is then a + b mean(d), exactly the mean of its tasks' predictions.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import statsmodels.api as sm

from neuroarm.plant.arm import Arm
from neuroarm.recording.records import load_tasks
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.reading_names import reading_of
from neuroarm.task.schedule import TEST

EXPERIMENTS = ("fig2_ensemble_size", "fig3_learning_rate", "fig4_target_count",
               "fig5_training_variants")  # fmt: skip
LEARNING_RATES = (5e-5, 1e-4, 1e-3)
SEEDS = range(10)
# the readings of the law's records, by scaling: gravity x4, mid or spec, every other
# choice the default (a reading's name lists each factor that differs from it)
READINGS = {
    "joint_range": ("gravity x4 / mid", "gravity x4 / spec"),
    "calibrate": ("gravity x4 / mid / scaling calibrate", "gravity x4 / spec / scaling calibrate"),
}
TASK_COLUMNS = ["scaling", "region", "experiment", "run_name", "seed", "n_targets",
                "distance_m", "steps", "reached", "travel_steps_per_m"]  # fmt: skip


def reach_distances(tasks: pd.DataFrame) -> np.ndarray:
    """Per task [m], the distance from the previous task's target (NaN for the first)."""
    xyz = np.stack(tasks.target_xyz.to_numpy()).astype(float)
    return np.r_[np.nan, np.linalg.norm(np.diff(xyz, axis=0), axis=1)]


def law_reading(experiment: str, cfg: Any) -> tuple[str, str] | None:
    """(scaling, region) of the law a finished record enters, or None if the rule leaves
    it out."""
    if experiment not in EXPERIMENTS or cfg.profile != "paper" or int(cfg.seed) not in SEEDS:
        return None
    if experiment == "fig5_training_variants" and cfg.task.name != "paper":
        return None
    if not any(np.isclose(float(cfg.learning_rate), rate) for rate in LEARNING_RATES):
        return None
    if cfg.adaptation.get("precision", 64) != 64:
        return None
    reading = reading_of(cfg)
    scaling = next((s for s, names in READINGS.items() if reading in names), None)
    return None if scaling is None else (scaling, reading.split(" / ")[1])


@cache
def _timestep(model: str) -> float:
    return Arm.load(model).dt


def travel_steps_per_metre(cfg: Any) -> float:
    """1 / (vmax dt): the steps a metre of travel takes at the OSC's speed limit."""
    return 1.0 / (float(cfg.controller.vmax) * _timestep(str(cfg.arm.model)))


def law_records(results_root: Path) -> Iterator[tuple[str, str, Any, pd.DataFrame]]:
    """(scaling, region, config, tasks) of every complete record the law is fitted on."""
    for experiment in EXPERIMENTS:
        for row, cfg in finished_runs(results_root, experiment):
            law = law_reading(experiment, cfg)
            if law is None or row.status != "complete":
                continue
            yield *law, cfg, load_tasks(row.run_dir).assign(experiment=experiment)


def test_tasks(results_root: Path) -> pd.DataFrame:
    """One row per test task of the law's records (TASK_COLUMNS)."""
    frames = []
    for scaling, region, cfg, tasks in law_records(results_root):
        tasks = tasks.assign(distance_m=reach_distances(tasks))
        test = tasks[(tasks.phase == TEST) & tasks.distance_m.notna()]
        frames.append(
            pd.DataFrame(
                {
                    "scaling": scaling,
                    "region": region,
                    "experiment": test.experiment,
                    "run_name": Path(str(cfg.run_name)).name,
                    "seed": int(cfg.seed),
                    "n_targets": int(cfg.n_targets),
                    "distance_m": test.distance_m,
                    "steps": test.steps.astype(float),
                    "reached": test.reached,
                    "travel_steps_per_m": travel_steps_per_metre(cfg),
                }
            )
        )
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=TASK_COLUMNS)


@dataclass(frozen=True)
class Law:
    """steps = intercept + slope * d [steps, steps per metre], with 95% intervals."""

    intercept: float
    slope: float
    intercept_ci: tuple[float, float]
    slope_ci: tuple[float, float]
    n_tasks: int

    def predict(self, distance_m: np.ndarray | float) -> np.ndarray | float:
        return self.intercept + self.slope * distance_m


def fit_law(tasks: pd.DataFrame) -> Law:
    """OLS of steps on distance over ``tasks`` (statsmodels), with its 95% intervals."""
    model = sm.OLS(tasks.steps.to_numpy(), sm.add_constant(tasks.distance_m.to_numpy())).fit()
    (a_low, a_high), (b_low, b_high) = model.conf_int(0.05)
    a, b = model.params
    return Law(float(a), float(b), (float(a_low), float(a_high)), (float(b_low), float(b_high)),
               len(tasks))  # fmt: skip


def run_means(tasks: pd.DataFrame) -> pd.DataFrame:
    """Per run: its seed, region, target count, experiment, mean d and test mean."""
    keys = ["run_name", "seed", "region", "n_targets", "experiment"]
    return tasks.groupby(keys, as_index=False).agg(
        distance_m=("distance_m", "mean"), test_mean=("steps", "mean")
    )


def r_squared(observed: np.ndarray, predicted: np.ndarray) -> float:
    """1 - SS_res / SS_tot of ``predicted`` against ``observed`` (NaN below 2 values)."""
    observed, predicted = np.asarray(observed, float), np.asarray(predicted, float)
    if len(observed) < 2:
        return float("nan")
    total = np.sum((observed - observed.mean()) ** 2)
    return float(1.0 - np.sum((observed - predicted) ** 2) / total)


def held_out_predictions(tasks: pd.DataFrame) -> pd.DataFrame:
    """:func:`run_means` with each run's test mean predicted by the law fitted on every
    other seed's tasks (leave one seed out)."""
    means = run_means(tasks)
    predicted = np.empty(len(means))
    for seed in means.seed.unique():
        law = fit_law(tasks[tasks.seed != seed])
        rows = (means.seed == seed).to_numpy()
        predicted[rows] = law.predict(means.distance_m.to_numpy()[rows])
    return means.assign(predicted=predicted)


def implied_spacing(law: Law, published_mean: float) -> float:
    """The mean reach d* [m] at which the law gives ``published_mean`` steps."""
    return (published_mean - law.intercept) / law.slope
