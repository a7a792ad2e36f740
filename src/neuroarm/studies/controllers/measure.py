"""The controller comparison: PD only, PD + integral term, PD + SNN.

The runs are those of ``+experiment=controllers`` (same load, targets, seeds and
protocol for the three controllers), grouped by reading, scale and controller, seeds
pooled. Per group: the reach rate (all tasks, with each seed's), the mean time to target
of each phase with its 95% bootstrap CI over the pooled tasks that did not diverge, the
speed-up of test over training, the network's activity per step (step-weighted means of
the per-task columns) and the energy estimate of :mod:`neuroarm.studies.controllers.energy`.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from neuroarm.runs.records import diverged_mask, load_tasks
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.stats import bootstrap_mean, speedup_percent
from neuroarm.studies.controllers.energy import (
    EnergyConstants,
    dense_macs_per_step,
    dense_uj_per_step,
    neuromorphic_uj_per_step,
)
from neuroarm.studies.readings.names import reading_of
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


def findings(table: pd.DataFrame) -> list[str]:
    """Plain sentences of what the numbers say, one per reading and scale."""
    sentences = []
    for (reading, scale), group in table.groupby(["reading", "scale"], sort=False):
        by = {row.controller: row for row in group.itertuples()}
        pd_only, integral, snn = (by.get(CONTROLLERS[k]) for k in ("none", "integral", "network"))
        parts = [f"**{reading}, {scale}** (seeds {group.seeds.iloc[0]}):"]
        for label, row in (("PD only", pd_only), ("the integral term", integral), ("the SNN", snn)):
            if row is not None:
                parts.append(
                    f"{label} reaches {row.reached_pct:.1f}% of targets "
                    f"(test mean {row.test_mean:.0f} steps);"
                )
        if integral is not None and snn is not None:
            as_good = (
                integral.reached_pct >= snn.reached_pct - 1.0
                and integral.test_mean <= snn.test_mean * 1.05
            )
            parts.append(
                "the integral term does as well as the SNN or better under this load."
                if as_good
                else "the SNN does better than the integral term under this load."
            )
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
