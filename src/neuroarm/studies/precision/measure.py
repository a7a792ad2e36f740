"""Is the float32 network the same science as float64?

From the runs of ``+experiment=precision`` (the default conditions at quick scale, the
same seeds at 64 and 32 bits), pooled over seeds: each precision's reach rate and mean
time to target, the two-sample Kolmogorov-Smirnov test of the time-to-target
distributions (all tasks; a timeout counts as the run's ``task.max_steps``), and the
difference of mean steps (32 - 64) with its 95% bootstrap CI, per phase and over all
tasks. Each seed's pair of runs is compared task by task as well: how many tasks took
exactly the same number of steps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from scipy import stats

from neuroarm.recording.records import load_tasks
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.reading_names import reading_of
from neuroarm.studies.common.stats import CONFIDENCE

EXPERIMENT = "precision"  # quick scale, seeds 0-2
PAPER_SCALE = "precision_paper"  # the default run at paper scale, seed 0, both precisions
PHASES = ("train", "test", "all")


def runs_by_precision(
    results_root: Path, experiment: str = EXPERIMENT
) -> dict[str, dict[int, dict[int, pd.DataFrame]]]:
    """reading -> precision -> seed -> the tasks of its finished run: records of
    different readings (another input map or input scaling) are never paired."""
    found: dict[str, dict[int, dict[int, pd.DataFrame]]] = {}
    for row, cfg in finished_runs(results_root, experiment):
        bits = int(OmegaConf.select(cfg, "adaptation.precision", default=64))
        reading = found.setdefault(reading_of(cfg), {})
        reading.setdefault(bits, {})[int(cfg.seed)] = load_tasks(row.run_dir)
    return found


def paired(runs: dict[int, dict[int, pd.DataFrame]]) -> bool:
    """Whether one reading's runs hold both precisions at a common seed."""
    return {64, 32} <= set(runs) and bool(set(runs[64]) & set(runs[32]))


def equivalence(
    runs: dict[int, dict[int, pd.DataFrame]], n_resamples: int, seed: int
) -> pd.DataFrame:
    """One row per phase (train, test, all): both precisions' numbers, KS and the
    difference of means with its CI, over the seeds both precisions have."""
    seeds = sorted(set(runs.get(64, {})) & set(runs.get(32, {})))
    rows = []
    for phase in PHASES:
        steps = {}
        reached = {}
        for bits in (64, 32):
            tasks = pd.concat([runs[bits][s] for s in seeds], ignore_index=True)
            if phase != "all":
                tasks = tasks[tasks.phase == phase]
            steps[bits] = tasks.steps.to_numpy(float)
            reached[bits] = 100.0 * float(tasks.reached.mean())
        a, b = steps[64], steps[32]
        ks = stats.ks_2samp(a, b)
        difference = stats.bootstrap(
            (b, a),
            lambda x, y, axis=-1: x.mean(axis=axis) - y.mean(axis=axis),
            confidence_level=CONFIDENCE,
            n_resamples=n_resamples,
            method="percentile",
            rng=np.random.default_rng(seed),
        ).confidence_interval
        same = sum(
            int((runs[64][s].steps.to_numpy() == runs[32][s].steps.to_numpy()).sum())
            for s in seeds
            if len(runs[64][s]) == len(runs[32][s])
        ) if phase == "all" else np.nan  # fmt: skip
        rows.append(
            {
                "phase": phase,
                "seeds": ",".join(map(str, seeds)),
                "tasks per precision": len(a),
                "reached 64 [%]": reached[64],
                "reached 32 [%]": reached[32],
                "mean 64 [steps]": a.mean(),
                "mean 32 [steps]": b.mean(),
                "32 - 64 [steps]": b.mean() - a.mean(),
                "95% CI": f"{difference.low:.1f} to {difference.high:.1f}",
                "KS D": ks.statistic,
                "KS p": ks.pvalue,
                "tasks with equal steps": same,
            }
        )
    return pd.DataFrame(rows)
