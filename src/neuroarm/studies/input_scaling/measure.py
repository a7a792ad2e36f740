"""The input-scaling comparison (``input_scaling_rule.md``): each
``joint_range`` run of the rule beside its ``calibrate`` twin, the paired differences and
their verdicts, the divergence counts, and whether the network's size matters.

A twin is the stored run of the same config with ``arm.input_scaling.mode=calibrate``:
its directory is the ``joint_range`` run's with that config's digest (the keys only
``joint_range`` reads are left out of the other modes' digests, so every ``calibrate``
record keeps its own), in the same experiment.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from neuroarm.config.digest import config_digest
from neuroarm.recording.listing import find_runs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import FINAL_STATUSES, STATUS_COMPLETE, load_tasks, read_metadata
from neuroarm.recording.saturation import UNMEASURED, saturation_label
from neuroarm.studies.common.default_condition import DEFAULT, N_NEURONS
from neuroarm.studies.common.reading_names import reading_of
from neuroarm.studies.input_map.measure import (
    NUMBERS,
    READINGS,
    RULE_SEEDS,
    judge_differences,
    phase_numbers,
)

NEW, OLD = "joint_range", "calibrate"
# the rule's conditions: name -> (experiment, key, value); the default condition (3
# targets, 5000 neurons, lr 5e-5) unless the condition's key says otherwise
CONDITIONS = {
    "default": ("fig2_ensemble_size", "n_neurons", N_NEURONS),
    "2500 neurons": ("fig2_ensemble_size", "n_neurons", 2500),
    "lr 1e-3": ("fig3_learning_rate", "learning_rate", 1e-3),
    "5 targets": ("fig4_target_count", "n_targets", 5),
    "9 targets": ("fig4_target_count", "n_targets", 9),
}
BASE = DEFAULT
# the seeds, readings, numbers and thresholds are the input-map rule's, restated by this rule
MATTERS, SMALL, NONE = "the scaling matters", "small but real", "no difference detected"
SIZE_MATTERS, SIZE_DOES_NOT, SIZE_MIXED = "size matters", "size does not matter", "mixed"
SIZE_MATTERS_BELOW, SIZE_DOES_NOT_FROM = 0.25, 0.5  # fractions of tasks with equal steps
NEAR_STEPS = 5  # also reported: tasks within this many steps
EXPECTED_RUNS = len(CONDITIONS) * len(RULE_SEEDS) * len(READINGS)


def _equal(a: float, b: float) -> bool:
    return abs(float(a) - float(b)) <= 1e-12 * max(abs(float(b)), 1e-300)


def condition_of(cfg: DictConfig, experiment: str) -> str | None:
    """The rule's condition a stored config is, or None."""
    for name, (exp, key, value) in CONDITIONS.items():
        wanted = {**BASE, key: value}
        if exp == experiment and all(_equal(cfg[k], v) for k, v in wanted.items()):
            return name
    return None


def calibrated(cfg: DictConfig) -> DictConfig:
    """``cfg`` with the calibrated scaling (the twin's config)."""
    twin = OmegaConf.create(OmegaConf.to_container(cfg))
    twin.arm.input_scaling.mode = OLD
    return twin


def twin_dir(run_dir: Path) -> Path:
    """Where the ``calibrate`` twin of the stored ``joint_range`` run ``run_dir`` is."""
    cfg = read_config(run_dir)
    prefix = run_dir.name.rsplit("_", 1)[0]
    return run_dir.parent / f"{prefix}_{config_digest(calibrated(cfg))}"


def _metadata(run_dir: Path) -> dict[str, Any]:
    try:
        return read_metadata(run_dir)
    except (OSError, ValueError):
        return {}


def saturation_of(run_dir: Path) -> tuple[float, str]:
    """A stored run's clipped fraction of steps and its label (NaN and ``unmeasured``
    for a record made before saturation was counted)."""
    saturation = _metadata(run_dir).get("input_saturation") or {"label": UNMEASURED}
    fraction = float(saturation.get("input_clipped_fraction", np.nan))
    return fraction, saturation_label(fraction)


@dataclass(frozen=True)
class RuleRun:
    """One joint_range run of the rule with its twin."""

    reading: str
    condition: str
    seed: int
    run_dir: Path
    twin: Path

    def statuses(self) -> tuple[str, str]:
        return (
            str(_metadata(self.run_dir).get("status", "missing")),
            str(_metadata(self.twin).get("status", "missing")),
        )


def rule_runs(results_root: Path) -> list[RuleRun]:
    """Every stored joint_range run the rule names (paper scale, 64 bits, sct)."""
    runs = find_runs(results_root)
    found = []
    for row in runs.itertuples() if not runs.empty else ():
        if getattr(row, "input_map", None) != "sct":
            continue
        cfg = read_config(Path(row.run_dir))
        if cfg.arm.input_scaling.mode != NEW or cfg.profile != "paper":
            continue
        condition = condition_of(cfg, row.experiment)
        reading = READINGS.get(reading_of(calibrated(cfg)))
        if (condition is None or reading is None or int(cfg.seed) not in RULE_SEEDS
                or int(cfg.adaptation.precision) != 64):  # fmt: skip
            continue
        run_dir = Path(row.run_dir)
        found.append(RuleRun(reading, condition, int(cfg.seed), run_dir, twin_dir(run_dir)))
    return sorted(found, key=lambda r: (r.reading, list(CONDITIONS).index(r.condition), r.seed))


def runs_table(runs: list[RuleRun]) -> pd.DataFrame:
    """One row per run of either scaling: reading, condition, seed, scaling, status, the
    four numbers (finished runs) and the saturation."""
    rows = []
    for run in runs:
        for scaling, run_dir, status in zip((NEW, OLD), (run.run_dir, run.twin), run.statuses(),
                                            strict=True):  # fmt: skip
            numbers = phase_numbers(run_dir) if status in FINAL_STATUSES else {}
            fraction, label = saturation_of(run_dir)
            rows.append({"reading": run.reading, "condition": run.condition, "seed": run.seed,
                         "scaling": scaling, "status": status, **numbers,
                         "clipped_fraction": fraction, "saturation": label,
                         "run": run_dir.name})  # fmt: skip
    return pd.DataFrame(rows)


def pairs(runs: list[RuleRun]) -> tuple[pd.DataFrame, list[str]]:
    """One row per complete pair (both runs ``complete``) with both runs' numbers and the
    differences, and the names of the runs whose pair is left out."""
    rows, left_out = [], []
    for run in runs:
        statuses = run.statuses()
        if statuses != (STATUS_COMPLETE, STATUS_COMPLETE):
            left_out.append(f"{run.run_dir.name} ({statuses[0]}; calibrate twin {statuses[1]})")
            continue
        new, old = phase_numbers(run.run_dir), phase_numbers(run.twin)
        record = {"reading": run.reading, "condition": run.condition, "seed": run.seed}
        for name, (kind, _) in NUMBERS.items():
            record[f"{name}: {NEW}"], record[f"{name}: {OLD}"] = new[name], old[name]
            record[f"{name}: diff"] = (
                new[name] / old[name] - 1.0 if kind == "relative" else new[name] - old[name]
            )
        record["joint_range_run"], record["calibrate_run"] = run.run_dir.name, run.twin.name
        rows.append(record)
    return pd.DataFrame(rows), left_out


def judgements(frame: pd.DataFrame) -> pd.DataFrame:
    """Per scope (all pairs, each reading, each condition) and number: the verdict."""
    rows = []
    scopes: list[tuple[str, pd.DataFrame]] = [("all pairs", frame)]
    if not frame.empty:
        scopes += [(f"reading {r}", mine) for r, mine in frame.groupby("reading")]
        scopes += [
            (c, frame[frame.condition == c]) for c in CONDITIONS if c in set(frame.condition)
        ]
    for scope, mine in scopes:
        for number, (_, threshold) in NUMBERS.items():
            values = mine[f"{number}: diff"].to_numpy() if not mine.empty else np.array([])
            verdict = judge_differences(values, threshold, (MATTERS, SMALL, NONE))
            rows.append({"scope": scope, "number": number, **verdict})
    return pd.DataFrame(rows)


def divergence(table: pd.DataFrame) -> pd.DataFrame:
    """Per condition and scaling: runs finished, and how many diverged."""
    rows = []
    for (condition, scaling), mine in table.groupby(["condition", "scaling"], sort=False):
        finished = mine[mine.status.isin(FINAL_STATUSES)]
        rows.append({"condition": condition, "scaling": scaling, "runs finished": len(finished),
                     "diverged": int((finished.status != STATUS_COMPLETE).sum())})  # fmt: skip
    return pd.DataFrame(rows)


def step_identity(ours: pd.DataFrame, theirs: pd.DataFrame, max_steps: int) -> dict[str, Any]:
    """Over the tasks both tables ran, less those that timed out in both: how many, and
    the fractions with equal steps and with steps within NEAR_STEPS."""
    n = min(len(ours), len(theirs))
    a, b = ours.steps.to_numpy()[:n], theirs.steps.to_numpy()[:n]
    timed_out = ~ours.reached.to_numpy()[:n] & ~theirs.reached.to_numpy()[:n]
    both_timeout = timed_out & (a == max_steps) & (b == max_steps)
    a, b = a[~both_timeout], b[~both_timeout]
    if not len(a):
        return {"tasks": 0, "equal": np.nan, "within": np.nan}
    return {"tasks": len(a), "equal": float(np.mean(a == b)),
            "within": float(np.mean(np.abs(a - b) <= NEAR_STEPS))}  # fmt: skip


def size_pairs(runs: list[RuleRun]) -> pd.DataFrame:
    """Per scaling, reading and seed: the 2500- against the 5000-neuron run's steps."""
    by_key = {(r.reading, r.condition, r.seed): r for r in runs}
    rows = []
    for (reading, condition, seed), small in by_key.items():
        large = by_key.get((reading, "default", seed))
        if condition != "2500 neurons" or large is None:
            continue
        for scaling, pick in ((NEW, lambda r: r.run_dir), (OLD, lambda r: r.twin)):
            status = [str(_metadata(pick(r)).get("status")) for r in (small, large)]
            if status != [STATUS_COMPLETE, STATUS_COMPLETE]:
                continue
            max_steps = int(read_config(pick(large)).task.max_steps)
            identity = step_identity(load_tasks(pick(small)), load_tasks(pick(large)), max_steps)
            rows.append({"scaling": scaling, "reading": reading, "seed": seed, **identity})
    return pd.DataFrame(rows)


def size_verdict(fractions: list[float]) -> str:
    """The rule's verdict on one scaling's equal-step fractions (one per pair)."""
    measured = [f for f in fractions if not np.isnan(f)]
    if not measured:
        return SIZE_MIXED
    if any(f >= SIZE_DOES_NOT_FROM for f in measured):
        return SIZE_DOES_NOT
    if all(f < SIZE_MATTERS_BELOW for f in measured):
        return SIZE_MATTERS
    return SIZE_MIXED
