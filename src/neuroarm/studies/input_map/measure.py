"""The input-map comparison (``input_map_rule.md``): each ``sct`` run of
the rule beside its ``tfww`` twin, the paired differences and their verdicts.

The rule's runs are all under the calibrated scaling (every record before the
``joint_range`` scaling); later ``sct`` runs under another scaling are not its runs.
A twin is the stored run of the same config with ``adaptation.input_map=tfww``: its
directory is the ``sct`` run's with the digest of that config (:mod:`neuroarm.config.digest`
keeps every ``tfww`` record's digest), in the same experiment.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from scipy import stats

from neuroarm.config.digest import config_digest
from neuroarm.recording.listing import find_runs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import STATUS_COMPLETE, load_tasks, read_metadata
from neuroarm.studies.common.reading_names import SPEC_LEVELS, reading_name, reading_of
from neuroarm.studies.common.stats import CONFIDENCE
from neuroarm.task.schedule import TEST, TRAIN

# the rule's runs: experiment -> the key and values it is run at (lr 5e-5 throughout)
RULE_RUNS = {
    "fig2_ensemble_size": ("n_neurons", (5000,)),
    "fig4_target_count": ("n_targets", (5, 9)),
}
RULE_SEEDS = (0, 1, 2)
# the rule's readings by name -> config key; its runs were all made under the calibrated
# scaling (later sct runs under another scaling are not its runs)
READINGS = {
    reading_name({**SPEC_LEVELS, "load": "gravity x4", "geometry": geometry,
                  "scaling": "calibrate"}): key
    for geometry, key in (("mid", "best_fit"), ("spec", "spec"))
}  # fmt: skip
# number -> (kind, threshold of "the map matters"): relative for means, points for rates
NUMBERS = {
    "test_mean": ("relative", 0.10),
    "train_mean": ("relative", 0.10),
    "test_reach": ("points", 5.0),
    "train_reach": ("points", 5.0),
}
MATTERS, SMALL, NONE = "the map matters", "small but real", "no difference detected"


def twin_dir(run_dir: Path) -> Path:
    """Where the ``tfww`` twin of the stored ``sct`` run ``run_dir`` is recorded."""
    cfg = OmegaConf.merge(read_config(run_dir), {"adaptation": {"input_map": "tfww"}})
    prefix = run_dir.name.rsplit("_", 1)[0]
    return run_dir.parent / f"{prefix}_{config_digest(cfg)}"


def phase_numbers(run_dir: Path) -> dict[str, float]:
    """The rule's four numbers of one run: means [steps] and reach rates [%] per phase."""
    tasks = load_tasks(run_dir)
    numbers = {}
    for phase, name in ((TEST, "test"), (TRAIN, "train")):
        mine = tasks[tasks.phase == phase]
        numbers[f"{name}_mean"] = float(mine.steps.mean())
        numbers[f"{name}_reach"] = 100.0 * float(mine.reached.mean())
    return numbers


def pairs(results_root: Path) -> tuple[pd.DataFrame, list[str]]:
    """One row per complete pair of the rule (reading, condition, seed, both runs' numbers
    and the differences), and the names of runs left out (unfinished, diverged or
    twinless)."""
    runs = find_runs(results_root)
    rows, left_out = [], []
    if runs.empty:
        return pd.DataFrame(), left_out
    for row in runs.itertuples():
        if row.experiment not in RULE_RUNS or getattr(row, "input_map", None) != "sct":
            continue
        cfg = read_config(Path(row.run_dir))
        key, values = RULE_RUNS[row.experiment]
        reading = READINGS.get(reading_of(cfg))
        if (reading is None or cfg[key] not in values or int(cfg.seed) not in RULE_SEEDS
                or float(cfg.learning_rate) != 5e-5 or cfg.profile != "paper"
                or int(cfg.adaptation.precision) != 64
                or cfg.arm.input_scaling.mode != "calibrate"):  # fmt: skip
            continue
        twin = twin_dir(Path(row.run_dir))
        statuses = [row.status, _status(twin)]
        if statuses != [STATUS_COMPLETE, STATUS_COMPLETE]:
            left_out.append(f"{row.run_name} ({statuses[0]}; tfww twin {statuses[1]})")
            continue
        sct, tfww = phase_numbers(Path(row.run_dir)), phase_numbers(twin)
        record = {"reading": reading, "condition": f"{key} {cfg[key]}", "seed": int(cfg.seed),
                  "sct_run": row.run_name, "tfww_run": twin.name}  # fmt: skip
        for name, (kind, _) in NUMBERS.items():
            record[f"{name}: sct"], record[f"{name}: tfww"] = sct[name], tfww[name]
            record[f"{name}: diff"] = (
                sct[name] / tfww[name] - 1.0 if kind == "relative" else sct[name] - tfww[name]
            )
        rows.append(record)
    frame = pd.DataFrame(rows)
    if not frame.empty:
        frame = frame.sort_values(["reading", "condition", "seed"], ignore_index=True)
    return frame, left_out


def _status(run_dir: Path) -> str:
    try:
        return str(read_metadata(run_dir).get("status"))
    except (OSError, ValueError):
        return "missing"


@dataclass(frozen=True)
class Judgement:
    number: str
    n: int
    mean: float  # fraction for means, points for reach rates
    low: float
    high: float
    lower: int  # pairs with a difference below 0 (sct lower)
    verdict: str


def judge_differences(
    differences: np.ndarray, threshold: float, verdicts: tuple[str, str, str]
) -> dict[str, Any]:
    """Paired differences judged as the input-map and input-scaling rules judge them:
    n, mean, Student's t 95% CI (``low``, ``high``; NaN below 2 pairs), how many are
    below 0 (``lower``) and the verdict, one of ``verdicts`` = (matters, small but real,
    no difference): matters when the CI excludes 0 and |mean| >= ``threshold``."""
    matters, small, none = verdicts
    d = np.asarray(differences, dtype=float)
    n = len(d)
    mean = float(d.mean()) if n else float("nan")
    lower = int((d < 0).sum())
    if n < 2:
        return {"n": n, "mean": mean, "low": float("nan"), "high": float("nan"),
                "lower": lower, "verdict": none}  # fmt: skip
    half = stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1) * d.std(ddof=1) / np.sqrt(n)
    low, high = mean - half, mean + half
    if not (low > 0 or high < 0):
        verdict = none
    else:
        verdict = matters if abs(mean) >= threshold else small
    return {"n": n, "mean": mean, "low": float(low), "high": float(high), "lower": lower,
            "verdict": verdict}  # fmt: skip


def judge(differences: np.ndarray, number: str) -> Judgement:
    """The rule's verdict on one number's paired differences (mean, Student's t CI)."""
    j = judge_differences(differences, NUMBERS[number][1], (MATTERS, SMALL, NONE))
    return Judgement(number, j["n"], j["mean"], j["low"], j["high"], j["lower"], j["verdict"])


def judgements(frame: pd.DataFrame) -> pd.DataFrame:
    """Per scope (all pairs, then each reading) and number: the rule's judgement."""
    rows = []
    scopes = [("all pairs", frame)]
    if not frame.empty:
        scopes += [(f"reading {r}", mine) for r, mine in frame.groupby("reading")]
    for scope, mine in scopes:
        for number in NUMBERS:
            values = mine[f"{number}: diff"].to_numpy() if not mine.empty else np.array([])
            rows.append({"scope": scope, **judge(values, number).__dict__})
    return pd.DataFrame(rows)
