"""The paper's experiments as stored runs: which run answers which condition.

An experiment (the-paper.md#experiments) varies one thing; a *condition* is one value of
it. For every experiment and condition this module picks the stored runs, one per seed, preferring
the ``paper`` profile over ``quick`` (so ``make reproduce-quick`` and full runs can sit
side by side and the report says which it used). Missing conditions are simply absent:
later stages say "not run yet".
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import pandas as pd
import yaml
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import DictConfig

from neuroarm.config.compose import CONF
from neuroarm.config.validation import training_cycles
from neuroarm.recording.listing import find_runs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import CONFIG_FILE, FINAL_STATUSES, load_tasks, readable

PROFILE_PREFERENCE = ("paper", "quick")


@dataclass(frozen=True)
class Experiment:
    """One figure's grid: the run key it varies and the values the paper shows."""

    name: str
    figure: str
    key: str | tuple[str, ...]
    values: tuple[Any, ...]
    label: str

    @property
    def keys(self) -> tuple[str, ...]:
        """The run keys it varies, one or several."""
        return self.key if isinstance(self.key, tuple) else (self.key,)


def swept_values(name: str) -> dict[str, tuple[Any, ...]]:
    """Each key ``conf/experiment/<name>.yaml`` sweeps and its values, in the file's
    order, as Hydra's own override parser reads the sweep syntax (``a,b``, ``range()``)."""
    params = yaml.safe_load((CONF / "experiment" / f"{name}.yaml").read_text())
    parser = OverridesParser.create()
    swept = {}
    for key, text in params["hydra"]["sweeper"]["params"].items():
        override = parser.parse_override(f"{key}={text}")
        swept[key] = tuple(override.sweep_iterator())
    return swept


def _grid(name: str, figure: str, key: str | tuple[str, ...], label: str) -> Experiment:
    """The experiment ``name`` with the values its config file sweeps (the run key
    ``task_name`` is swept as the config group ``task``; several keys: their product)."""
    swept = swept_values(name)
    keys = key if isinstance(key, tuple) else (key,)
    columns = [swept["task" if k == "task_name" else k] for k in keys]
    values = tuple(itertools.product(*columns)) if len(keys) > 1 else columns[0]
    return Experiment(name, figure, key, values, label)


EXPERIMENTS = (
    _grid("fig2_ensemble_size", "Fig 2", "n_neurons", "neurons"),
    _grid("fig3_learning_rate", "Fig 3", "learning_rate", "lr"),
    _grid("fig4_target_count", "Fig 4", "n_targets", "targets"),
    _grid("fig5_training_variants", "Fig 5", "task_name", "variant"),
    _grid("load_sensitivity", "Load", ("load", "learning_rate"), "load, lr"),
)
# Fig 2's 2500-neuron runs on targets drawn apart from the 5000-neuron runs' (task.target_seed
# = 1000 + seed; src/neuroarm/studies/prediction/prediction_unpaired_rule.md): only the deficit's
# unpaired interval reads them (collect_unpaired), no figure
UNPAIRED = Experiment("fig2_unpaired", "Fig 2", "n_neurons", (2500,), "neurons")
FIG5_PANELS = {
    "no_learning": "A: lr 0 throughout",
    "frozen_test": "B: lr 0 in test",
    "test_only": "C: no training phase",
    "paper": "D: training then test",
}


def experiment(name: str) -> Experiment:
    return next(e for e in EXPERIMENTS if e.name == name)


def condition_label(exp: Experiment, value: Any) -> str:
    if exp.name == "fig5_training_variants":
        return FIG5_PANELS[value]
    if isinstance(value, tuple):
        return ", ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in value)
    return f"{value:g} {exp.label}" if isinstance(value, float) else f"{value} {exp.label}"


class DuplicateRuns(ValueError):
    """Two finished runs answer one condition and seed: a report would pick one."""


@dataclass
class ConditionRuns:
    """The runs of one condition: one per seed, all of one profile."""

    value: Any
    profile: str | None = None
    runs: dict[int, Path] = field(default_factory=dict)
    status: dict[int, str] = field(default_factory=dict)  # metadata status per seed

    @property
    def complete(self) -> dict[int, bool]:
        """Per seed: is the run finished (complete, or stopped at a diverged task)?"""
        return {seed: status in FINAL_STATUSES for seed, status in self.status.items()}

    def tasks(self, seed: int) -> pd.DataFrame:
        return load_tasks(self.runs[seed])

    def config(self, seed: int | None = None) -> DictConfig:
        """The stored config of one seed's run (the lowest seed's by default)."""
        return read_config(self.runs[self.seeds[0] if seed is None else seed])

    @property
    def max_steps(self) -> int:
        """The runs' timeout [steps]: a task that took this many did not reach."""
        return int(self.config().task.max_steps)

    def partial(self) -> str:
        """'' if every seed's run is finished, else "n of N tasks" of the first unfinished."""
        for seed, done in self.complete.items():
            if not done:
                cfg = self.config(seed)
                expected = training_cycles(cfg) * cfg.n_targets + cfg.task.n_test_tasks
                return f"{len(self.tasks(seed))} of {expected} tasks (seed {seed})"
        return ""

    @property
    def seeds(self) -> list[int]:
        return sorted(self.runs)


def _matches(row: pd.Series, keys: tuple[str, ...], value: Any) -> bool:
    values = value if isinstance(value, tuple) else (value,)
    return all(_equal(row.get(k), v) for k, v in zip(keys, values, strict=True))


def _equal(a: Any, b: Any) -> bool:
    if isinstance(b, float) and a is not None:
        return abs(float(a) - b) <= 1e-12 * max(abs(b), 1e-300)
    return a == b


def collect(
    results_root: Path, keep: Callable[[DictConfig], bool] | None = None
) -> dict[str, dict[Any, ConditionRuns]]:
    """experiment name -> condition value -> its runs (only conditions with runs).

    ``keep``, if given, takes a run's stored config and says whether the run counts
    (e.g. only the runs of one reading: two readings' runs of a condition and seed
    would otherwise compete for one place)."""
    runs = _kept_runs(results_root, keep)
    return {exp.name: _conditions(runs, exp) for exp in EXPERIMENTS}


def collect_unpaired(
    results_root: Path, keep: Callable[[DictConfig], bool] | None = None
) -> dict[Any, ConditionRuns]:
    """:data:`UNPAIRED`'s runs as :func:`collect` finds an experiment's: value -> runs."""
    return _conditions(_kept_runs(results_root, keep), UNPAIRED)


def _kept_runs(results_root: Path, keep: Callable[[DictConfig], bool] | None) -> pd.DataFrame:
    runs = find_runs(results_root)
    if keep is not None and not runs.empty:
        dirs = [Path(d) for d in runs.run_dir]
        runs = runs[[(d / CONFIG_FILE).exists() and keep(read_config(d)) for d in dirs]]
    return runs


def _conditions(runs: pd.DataFrame, exp: Experiment) -> dict[Any, ConditionRuns]:
    """The conditions of ``exp`` that have runs: one run per seed, of the first profile
    of PROFILE_PREFERENCE that has any (DuplicateRuns where two finished runs compete)."""
    found: dict[Any, ConditionRuns] = {}
    if runs.empty:
        return found
    mine = runs[runs.experiment == exp.name]
    for value in exp.values:
        rows = mine[[_matches(r, exp.keys, value) for _, r in mine.iterrows()]]
        for profile in PROFILE_PREFERENCE:
            chosen = rows[rows.get("profile", pd.Series("paper", rows.index)) == profile]
            if chosen.empty:
                continue
            condition = ConditionRuns(value, profile)
            for _, row in chosen.sort_values("run_dir").iterrows():
                if not readable(row.run_dir):
                    continue
                seed = int(row.seed)
                if condition.status.get(seed) in FINAL_STATUSES and row.status in FINAL_STATUSES:
                    raise DuplicateRuns(
                        f"two finished runs of {exp.name} / {condition_label(exp, value)} "
                        f"/ seed {seed} ({profile} scale): {condition.runs[seed]} and "
                        f"{row.run_dir}; move one to another results root (a report "
                        "takes one run per condition and seed)"
                    )
                if seed not in condition.runs or row.status in FINAL_STATUSES:
                    condition.runs[seed] = Path(row.run_dir)
                    condition.status[seed] = str(row.status)
            if not condition.runs:
                continue  # every run of this profile was unreadable
            found[value] = condition
            break
    return found


def finished_runs(
    results_root: Path, experiment: str | None = None
) -> Iterator[tuple[Any, DictConfig]]:
    """(find_runs row, stored config) of every finished, readable run (of ``experiment``)."""
    runs = find_runs(results_root, experiment)
    for row in runs.itertuples() if not runs.empty else ():
        if row.status in FINAL_STATUSES and readable(row.run_dir):
            yield row, read_config(Path(row.run_dir))


def published() -> dict[str, Any]:
    """The paper's numbers (src/neuroarm/data/published.yaml)."""
    text = resources.files("neuroarm.data").joinpath("published.yaml").read_text()
    return yaml.safe_load(text)


def run_choices(condition: ConditionRuns) -> dict[str, Any]:
    """The spec's choices a condition's runs depended on, read from the stored config."""
    cfg = condition.config()
    load = cfg.load
    load_text = load.name + "".join(f", {k}={v}" for k, v in load.items() if k != "name")
    scaling = cfg.arm.input_scaling
    calibration = f" ({scaling.calibration_load} load, {scaling.n_std} std)"
    return {
        "load": load_text,
        "threshold [m]": cfg.task.threshold,
        "max steps": cfg.task.max_steps,
        "input scaling": scaling.mode + (calibration if scaling.mode == "calibrate" else ""),
        "radius": cfg.adaptation.radius if cfg.adaptation.radius is not None else "sqrt(d)",
        "ensembles": cfg.adaptation.n_ensembles,
        "controller kv": cfg.controller.kv if cfg.controller.kv is not None else "sqrt(2 kp)",
        "null-space kd": cfg.controller.null_kd,
        "target region": f"±{cfg.arm.targets.perturbation} rad, "
        f">= {cfg.arm.targets.min_separation} m apart",
        "backend": cfg.adaptation.backend,
        "adapted joints": list(cfg.arm.adapted_joints),
    }
