"""Running the project from Python, without the Hydra command line.

Every function takes a config that :func:`compose` composes from the same ``conf/``
defaults and overrides as ``reproduce/run.py``, so what a script gets is what the command
line gets for the same overrides::

    import neuroarm
    cfg = neuroarm.compose("+experiment=smoke", seed=1)  # reproduce/run.py +experiment=smoke seed=1
    tasks = neuroarm.tasks(cfg)  # runs it, or reads its finished record
    print(tasks.groupby("phase").steps.mean())

- :func:`compose`: overrides as Hydra's strings (``"task.max_steps=300"``) or keywords
  (``n_neurons=2500``, ``load="point_mass"``; ``**{"task.max_steps": 300}`` for a dotted
  key); everything else (the network's input size, its backend, the velocity bounds,
  the schedule) comes from the config.
- :func:`build`: the built run, before its first step: the closed loop
  (``.loop.reach(target, max_steps, threshold)``), its targets and its schedule.
- :func:`targets` and :func:`schedule`: the paper's targets and task order for a
  config, drawn from its seeds as a run draws them.
- :func:`tasks`: the paper's protocol run to its end, its task table returned; the record
  is written under ``results_root`` as the command line writes it (a second call reads
  it back). :func:`run` does the same and returns the run directory.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig

from neuroarm.config.arm_checks import checked_arm, seed_streams
from neuroarm.config.compose import CONF
from neuroarm.config.compose import compose as compose_overrides
from neuroarm.recording import runner
from neuroarm.recording.build import Run, schedule_of
from neuroarm.recording.build import build as build_run
from neuroarm.recording.records import load_tasks
from neuroarm.task.schedule import ScheduledTask

__all__ = ["CONF", "build", "compose", "run", "schedule", "targets", "tasks", "write_plots"]


def override_text(key: str, value: Any) -> str:
    """One Hydra override for ``key`` = the Python ``value`` (None is ``null``, a bool
    ``true``/``false``, a list ``[a,b]``)."""
    return f"{key}={_hydra_value(value)}"


def _hydra_value(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple | np.ndarray):
        return "[" + ",".join(_hydra_value(v) for v in value) + "]"
    return str(value)


def compose(*overrides: str, results_root: str | Path = "results", **values: Any) -> DictConfig:
    """The run config ``reproduce/run.py <overrides>`` would run: Hydra override strings
    first, then each keyword as ``key=value`` (a group's option too: ``load="none"``)."""
    keyword = [override_text(key, value) for key, value in values.items()]
    return compose_overrides(*overrides, *keyword, results_root=results_root)


def build(cfg: DictConfig) -> Run:
    """The run of ``cfg``, checked and built, before its first simulation step
    (:class:`neuroarm.recording.build.Run`: ``loop``, ``network``, ``targets``, ``tasks``)."""
    return build_run(cfg)


def targets(cfg: DictConfig) -> np.ndarray:
    """The run's targets [m], (n_targets, 3), drawn from its target seed as the run draws
    them (the arm is loaded, nothing is simulated)."""
    return checked_arm(cfg).targets


def schedule(cfg: DictConfig) -> list[ScheduledTask]:
    """The run's tasks in order (:class:`neuroarm.task.schedule.ScheduledTask`: phase,
    task, cycle, target index), drawn from its seed as the run draws them."""
    return schedule_of(cfg, np.random.default_rng(seed_streams(cfg.seed)[1]))


def write_plots(run_dir: Path, tasks: pd.DataFrame, targets: np.ndarray) -> None:
    """The run plots (learning_curve.png, paths.png) of a run that has just finished: the
    hook the entry points give the runner."""
    from neuroarm.viz.run_plots import plot_finished_run  # matplotlib: only once a run ends

    plot_finished_run(run_dir, tasks, targets)


def run(*overrides: str | DictConfig, results_root: str | Path = "results") -> Path:
    """Run one config (a :func:`compose`, or override strings composed with
    ``results_root``); return its run directory (a finished record of the same config is
    returned as it is, an unfinished one continued)."""
    cfg = _config_of(overrides, results_root)
    return runner.run(cfg, after_run=write_plots)


def tasks(*overrides: str | DictConfig, results_root: str | Path = "results") -> pd.DataFrame:
    """The task table of :func:`run`'s record: one row per task (``phase``, ``task``,
    ``target``, ``steps``, ``reached``, ... as :mod:`neuroarm.recording.records` says)."""
    return load_tasks(run(*overrides, results_root=results_root))


def _config_of(overrides: tuple, results_root: str | Path) -> DictConfig:
    if len(overrides) == 1 and isinstance(overrides[0], DictConfig):
        return overrides[0]
    if any(isinstance(o, DictConfig) for o in overrides):
        raise TypeError("give one config, or override strings, not both")
    return compose(*overrides, results_root=results_root)
