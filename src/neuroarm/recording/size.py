"""How big a run is before it starts: its tasks, their schedule's memory, its worst time.

A run of many times the paper's ~1000-1200 tasks (a typo such as
``task.n_test_tasks=100000000``) would otherwise build its schedule for minutes, silently,
before the first step. Past :data:`MAX_TASKS` the run is refused with one line giving
the estimate, unless ``allow_huge=true``.

The worst time is every task timing out (``task.max_steps`` steps each) at the step time
the finished runs of the same network size and precision under ``results_root`` measured
(their median ``ms_per_step``); without such runs only the steps are given.
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

from omegaconf import DictConfig

from neuroarm.config.validation import ConfigError, training_cycles
from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import FINAL_STATUSES
from neuroarm.task.schedule import ScheduledTask

MAX_TASKS = 50_000  # ~40 times the paper's largest run (9 targets: 1180 tasks)
MAX_STEPS_PER_TASK = 100_000  # 50 times the paper's timeout (2000 steps)
BYTES_PER_CALIBRATION_STATE = 200  # one recorded [q, dq] of the PD visit, with its list slot
BYTES_PER_TASK = sys.getsizeof(ScheduledTask("train", 0, 0, 0)) + 8  # and its list slot


def n_tasks(cfg: DictConfig) -> int:
    return training_cycles(cfg) * int(cfg.n_targets) + int(cfg.task.n_test_tasks)


def measured_ms_per_step(cfg: DictConfig) -> float | None:
    """Median ms per step of the finished runs like this one under results_root."""
    runs = find_runs(Path(cfg.results_root))
    if runs.empty or "ms_per_step" not in runs:
        return None
    like = runs[
        runs.status.isin(FINAL_STATUSES)
        & (runs.get("n_neurons") == cfg.n_neurons)
        & (runs.get("n_ensembles") == cfg.adaptation.n_ensembles)
        & (runs.get("precision", 64) == cfg.adaptation.precision)
    ].ms_per_step.dropna()
    return float(statistics.median(like)) if len(like) else None


def refuse_huge(cfg: DictConfig) -> None:
    """Raise :class:`ConfigError` (one line with the estimate) for a run of more than
    :data:`MAX_TASKS` tasks or a timeout of more than :data:`MAX_STEPS_PER_TASK` steps,
    unless ``allow_huge=true``."""
    tasks = n_tasks(cfg)
    max_steps = int(cfg.task.max_steps)
    if max_steps > MAX_STEPS_PER_TASK and not cfg.allow_huge:
        visits = int(cfg.n_targets) * int(cfg.arm.input_scaling.calibration_cycles)
        memory = visits * max_steps * BYTES_PER_CALIBRATION_STATE / 2**20
        calibration = (
            f"; the calibration visit alone records up to {memory:.0f} MiB of states"
            if cfg.arm.input_scaling.mode == "calibrate"
            else ""
        )
        raise ConfigError(
            f"task.max_steps={max_steps} (more than {MAX_STEPS_PER_TASK}) allows up to "
            f"{tasks * max_steps} steps{calibration}; set allow_huge=true to run it anyway"
        )
    if tasks <= MAX_TASKS or cfg.allow_huge:
        return
    steps = tasks * int(cfg.task.max_steps)
    memory = tasks * BYTES_PER_TASK / 2**20
    ms = measured_ms_per_step(cfg)
    time = f", up to {steps * ms / 3.6e6:.0f} h at the {ms:.3f} ms per step measured" if ms else ""
    raise ConfigError(
        f"task: {tasks} tasks (more than {MAX_TASKS}) would need about {memory:.0f} MiB of "
        f"schedule and up to {steps} steps{time}; set allow_huge=true to run it anyway"
    )
