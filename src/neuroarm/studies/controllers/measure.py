"""The controller comparison: PD only, PD + integral term, PD + SNN.

The runs are those of ``+experiment=controllers`` (same load, targets, seeds and
protocol for the three controllers), grouped by reading, scale and controller, seeds
pooled. Per group: the reach rate (all tasks, with each seed's), the mean time to target
of each phase with its 95% bootstrap CI over the pooled tasks that did not diverge, the
speed-up of test over training, the network's activity per step (step-weighted means of
the per-task columns) and the energy estimate of :mod:`neuroarm.studies.common.energy`.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from neuroarm.recording.records import diverged_mask, load_tasks
from neuroarm.studies.common.energy import (
    EnergyConstants,
    dense_macs_per_step,
    dense_uj_per_step,
    neuromorphic_uj_per_step,
)
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.reading_names import reading_of, scaling_of
from neuroarm.studies.common.stats import bootstrap_mean, speedup_percent
from neuroarm.task.schedule import TEST, TRAIN

EXPERIMENT = "controllers"
GAIN_SWEEP = "integral_gain"  # conf/experiment/integral_gain.yaml: its rule chooses ki
CONTROLLERS = {
    "none": "PD only",
    "integral": "PD + integral term",
    "network": "PD + SNN (the paper's)",
}
SCALES = {"paper": "paper scale", "quick": "quick scale"}
log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ControllerRun:
    """One finished run of the comparison."""

    reading: str
    scale: str
    controller: str
    seed: int
    config: DictConfig
    tasks: pd.DataFrame


def collect(results_root: Path) -> list[ControllerRun]:
    """Every finished, readable run of the comparison under ``results_root``."""
    return [
        ControllerRun(
            reading_of(cfg),
            cfg.profile,
            OmegaConf.select(cfg, "adaptation.name", default="network"),
            int(cfg.seed),
            cfg,
            load_tasks(row.run_dir),
        )
        for row, cfg in finished_runs(results_root, EXPERIMENT)
    ]


def _weighted(tasks: pd.DataFrame, column: str) -> float:
    """Per-step mean of a per-task column over all tasks (weighted by their steps)."""
    values = tasks[column].to_numpy(float)
    if np.isnan(values).all():
        return math.nan
    steps = tasks.steps.to_numpy(float)
    keep = ~np.isnan(values)
    return float(np.sum(values[keep] * steps[keep]) / np.sum(steps[keep]))


def grouped(runs: list[ControllerRun]) -> dict[tuple[str, str, str], list[ControllerRun]]:
    """(reading, scale, controller) -> its runs by seed, in the report's order."""
    keys = sorted({(r.reading, r.scale, r.controller) for r in runs}, key=_order)
    return {
        key: sorted((r for r in runs if (r.reading, r.scale, r.controller) == key),
                    key=lambda r: r.seed)
        for key in keys
    }  # fmt: skip


def summary(
    runs: list[ControllerRun], constants: EnergyConstants, n_resamples: int, seed: int
) -> pd.DataFrame:
    """One row per (reading, scale, controller); columns as in the module docstring."""
    rows = []
    for (reading, scale, controller), group in grouped(runs).items():
        tasks = pd.concat([r.tasks for r in group], ignore_index=True)
        timed = tasks[~diverged_mask(tasks)]
        train = timed.loc[timed.phase == TRAIN, "steps"].to_numpy(float)
        test = timed.loc[timed.phase == TEST, "steps"].to_numpy(float)
        train_mean = bootstrap_mean(train, n_resamples, seed)
        test_mean = bootstrap_mean(test, n_resamples, seed + 1)
        cfg = group[0].config
        n_output = len(cfg.arm.adapted_joints)
        spikes = _weighted(tasks, "spikes_per_step")
        updates = _weighted(tasks, "weight_updates_per_step")
        neuro, dense = _energies(controller, cfg, n_output, spikes, updates, constants)
        # the same spikes without learning (a frozen phase: no PES updates)
        frozen = _energies(controller, cfg, n_output, spikes, 0.0, constants)
        rows.append(
            {
                "reading": reading,
                "scale": SCALES.get(scale, scale),
                "controller": CONTROLLERS.get(controller, controller),
                "input_scaling": scaling_of(cfg) if controller == "network" else "none",
                "seeds": ",".join(str(r.seed) for r in group),
                "tasks": len(tasks),
                "reached_pct": 100.0 * float(tasks.reached.mean()),
                "reached_pct_by_seed": ", ".join(
                    f"{100.0 * r.tasks.reached.mean():.1f}" for r in group
                ),
                "train_mean": train_mean.value,
                "train_ci": _interval(train_mean),
                "test_mean": test_mean.value,
                "test_ci": _interval(test_mean),
                "test_mean_by_seed": ", ".join(
                    f"{r.tasks[r.tasks.phase == TEST].steps.mean():.0f}" for r in group
                ),
                "speedup_pct": speedup_percent(train, test)
                if len(train) and len(test)
                else math.nan,
                "diverged": int(diverged_mask(tasks).sum()),
                "spikes_per_step": spikes,
                "rate_hz": _weighted(tasks, "rate_hz"),
                "synaptic_events_per_step": _weighted(tasks, "synaptic_events_per_step"),
                "energy_neuromorphic_uj": neuro,
                "energy_dense_uj": dense,
                "energy_neuromorphic_frozen_uj": frozen[0],
                "energy_dense_frozen_uj": frozen[1],
            }
        )
    return pd.DataFrame(rows)


def _order(key: tuple[str, str, str]) -> tuple:
    reading, scale, controller = key
    controllers = list(CONTROLLERS)
    position = controllers.index(controller) if controller in controllers else len(controllers)
    return (reading, list(SCALES).index(scale) if scale in SCALES else 9, position)


def _interval(estimate) -> str:
    if math.isnan(estimate.low):
        return ""
    return f"{estimate.low:.0f}-{estimate.high:.0f}"


def _energies(
    controller: str,
    cfg: DictConfig,
    n_output: int,
    spikes: float,
    updates: float,
    constants: EnergyConstants,
) -> tuple[float, float]:
    """(neuromorphic, dense) [uJ per step] of one controller's adaptive term."""
    if controller == "none":
        return 0.0, 0.0
    if controller == "integral":
        return math.nan, dense_uj_per_step(n_output, constants)  # one MAC per joint
    neurons = int(cfg.n_neurons) * int(cfg.adaptation.n_ensembles)
    dimensions = 2 * n_output + 1
    neuro = neuromorphic_uj_per_step(neurons, n_output, spikes, updates, constants)
    macs = dense_macs_per_step(
        neurons, dimensions, n_output, 0.0 if math.isnan(updates) else updates
    )
    return neuro, dense_uj_per_step(macs, constants)


REACH_TIE_POINTS = 1.0  # a reach rate this many points apart or fewer is "alike"
TEST_MEAN_TIE = 0.05  # test means this fraction apart or closer are "alike"


def _lead(snn: float, integral: float, tie: float) -> int:
    """+1 where the SNN leads by more than ``tie``, -1 where the integral term does, 0."""
    if abs(snn - integral) <= tie:
        return 0
    return 1 if snn > integral else -1


def seeds_label(seeds: str) -> str:
    """'seed 0' or 'seeds 0,1,2' from a table's ``seeds`` cell."""
    return f"seed {seeds}" if "," not in str(seeds) else f"seeds {seeds}"


def comparison_words(integral: Any, snn: Any) -> str:
    """Which controller does better, outcome by outcome, as a sentence.

    Descriptive, not a pre-registered rule: the reach rate over all tasks (more is better;
    :data:`REACH_TIE_POINTS` apart or fewer is alike) and the test mean (fewer steps is
    better; within :data:`TEST_MEAN_TIE` of the larger is alike). Where the seeds were
    several, it adds on how many the SNN reached more targets, from
    ``reached_pct_by_seed``."""
    reach = _lead(snn.reached_pct, integral.reached_pct, REACH_TIE_POINTS)
    larger = max(snn.test_mean, integral.test_mean)
    speed = _lead(-snn.test_mean, -integral.test_mean, TEST_MEAN_TIE * larger)
    if reach == speed == 0:
        words = "the SNN and the integral term do alike"
    elif reach >= 0 and speed >= 0:
        words = "the SNN does better than the integral term"
    elif reach <= 0 and speed <= 0:
        words = "the integral term does better than the SNN"
    else:
        more = "the SNN" if reach > 0 else "the integral term"
        faster = "the SNN" if speed > 0 else "the integral term"
        words = f"mixed: {more} reaches more targets, {faster} is faster in test"
    snn_seeds = [float(v) for v in str(snn.reached_pct_by_seed).split(", ")]
    integral_seeds = [float(v) for v in str(integral.reached_pct_by_seed).split(", ")]
    if len(snn_seeds) == 1 or len(snn_seeds) != len(integral_seeds):
        return f"{words} (one seed)." if len(snn_seeds) == 1 else f"{words}."
    pairs = zip(snn_seeds, integral_seeds, strict=True)
    ahead = sum(_lead(a, b, REACH_TIE_POINTS) > 0 for a, b in pairs)
    return f"{words}; the SNN reaches more targets on {ahead} of {len(snn_seeds)} seeds."


def findings(table: pd.DataFrame) -> list[str]:
    """Plain sentences of what the numbers say, one per reading and scale."""
    sentences = []
    for (reading, scale), group in table.groupby(["reading", "scale"], sort=False):
        by = {row.controller: row for row in group.itertuples()}
        pd_only, integral, snn = (by.get(CONTROLLERS[k]) for k in ("none", "integral", "network"))
        reaches = [
            f"{label} reaches {row.reached_pct:.1f}% of targets (test mean {row.test_mean:.0f} "
            "steps)"
            for label, row in (("PD only", pd_only), ("the integral term", integral),
                               ("the SNN", snn))
            if row is not None
        ]  # fmt: skip
        parts = [
            f"**{reading}, {scale}** ({seeds_label(group.seeds.iloc[0])}): " + "; ".join(reaches)
        ]
        if integral is not None and snn is not None:
            parts[0] += "; " + comparison_words(integral, snn)
        else:
            parts[0] += "."
        if snn is not None and not math.isnan(snn.energy_neuromorphic_uj):
            parts.append(
                f"The SNN's adaptive term costs an estimated {snn.energy_neuromorphic_uj:.2f} uJ "
                f"per step on Loihi-class hardware against {snn.energy_dense_uj:.2f} uJ as dense "
                f"arithmetic, most of it PES's weight updates: without learning "
                f"{snn.energy_neuromorphic_frozen_uj:.2f} against "
                f"{snn.energy_dense_frozen_uj:.2f} uJ"
                + (
                    f" (the integral term: {integral.energy_dense_uj * 1e3:.3f} nJ)."
                    if integral is not None
                    else "."
                )
            )
        sentences.append(" ".join(parts))
    return sentences


def gain_sweep(results_root: Path) -> pd.DataFrame:
    """The integral gain sweep: one row per ki, its reach rate and mean steps over all
    tasks, and which ki the sweep's rule chooses (highest reach rate, then fewest steps)."""
    rows = []
    for row, cfg in finished_runs(results_root, GAIN_SWEEP):
        tasks = load_tasks(row.run_dir)
        rows.append(
            {
                "ki": float(cfg.adaptation.integral.ki),
                "seed": int(cfg.seed),
                "reached_pct": 100.0 * float(tasks.reached.mean()),
                "mean_steps": float(tasks.steps.mean()),
                "diverged": int(diverged_mask(tasks).sum()),
            }
        )
    table = pd.DataFrame(rows, columns=["ki", "seed", "reached_pct", "mean_steps", "diverged"])
    if table.empty:
        return table.assign(chosen=pd.Series(dtype=bool))
    table = table.sort_values("ki", ignore_index=True)
    best = table.sort_values(["reached_pct", "mean_steps"], ascending=[False, True]).index[0]
    table["chosen"] = table.index == best
    return table
