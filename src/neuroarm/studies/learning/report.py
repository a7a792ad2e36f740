"""learning.md, learning.csv, learning_runs.csv, learning_curves.csv and learning.png:
the paper's "faster in
test" as a claim about the method, from the stored runs.

For every experiment of the paper and every reading of ``paper_readings``, over the runs
with a training and a test phase (each condition's runs, one per seed):

- the paper-style speed-up (test against the whole training phase) and the matched
  speed-up (test against the last five training cycles on the same transitions from a
  reached start; :mod:`neuroarm.studies.common.transitions`), each the mean over the runs with
  its 95% t interval across them;
- the regression's split of the phase difference into rest, transient, geometry, start
  and runs' mix (:mod:`neuroarm.studies.learning.measure`), each with its 95% CI;
- the learning curve per training cycle, mean over seeds with the seeds' 95% interval,
  beside each condition's test-phase level.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.recording.records import read_metadata
from neuroarm.studies.common.drawn import drawn
from neuroarm.studies.common.experiments import EXPERIMENTS, collect, condition_label
from neuroarm.studies.common.reading_names import map_of_reading, under_reading
from neuroarm.studies.common.stats import Estimate
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.common.transitions import (
    LATE_CYCLES,
    cycle_means,
    matched_pairs,
    matched_speedup,
    paper_speedup,
    transitions,
)
from neuroarm.studies.common.verdicts import fmt
from neuroarm.studies.learning.measure import PARTS, across_runs, phase_split
from neuroarm.task.schedule import TEST, TRAIN


def run_frames(results_root: Path, reading: str) -> dict[str, dict[Any, dict[int, pd.DataFrame]]]:
    """experiment -> condition -> seed -> transition frame, for every finished run under
    ``reading`` with both phases."""
    study = collect(results_root, keep=under_reading(reading))
    found: dict[str, dict[Any, dict[int, pd.DataFrame]]] = {}
    for exp, conditions in study.items():
        for value, condition in conditions.items():
            if condition.partial():
                continue
            for seed in condition.seeds:
                tasks = condition.tasks(seed)
                if not {TRAIN, TEST} <= set(tasks.phase):
                    continue
                targets = read_metadata(condition.runs[seed])["targets_xyz"]
                frame = transitions(tasks, targets)
                found.setdefault(exp, {}).setdefault(value, {})[seed] = frame
    return found


def run_rows(reading: str, frames: dict[str, dict[Any, dict[int, pd.DataFrame]]]) -> pd.DataFrame:
    """One row per run: its condition, phase means and both speed-ups."""
    rows = []
    for exp in EXPERIMENTS:
        for value, seeds in frames.get(exp.name, {}).items():
            for seed, frame in seeds.items():
                timed = frame[~frame.diverged]
                pairs = matched_pairs(frame)
                rows.append(
                    {
                        "experiment": exp.name,
                        "reading": reading,
                        "condition": condition_label(exp, value),
                        "seed": seed,
                        "train_mean": timed[timed.phase == TRAIN].steps.mean(),
                        "late_mean": timed[timed.late].steps.mean(),
                        "test_mean": timed[timed.phase == TEST].steps.mean(),
                        "paper_speedup_pct": paper_speedup(frame),
                        "matched_speedup_pct": matched_speedup(frame),
                        "matched_test_tasks": int(pairs.n_test.sum()) if not pairs.empty else 0,
                    }
                )
    return pd.DataFrame(rows)


def _ci(estimate: Estimate, digits: int = 1) -> str:
    if np.isnan(estimate.low):
        return fmt(estimate.value, digits)
    return (
        f"{fmt(estimate.value, digits)} [{fmt(estimate.low, digits)}, {fmt(estimate.high, digits)}]"
    )


def summary_rows(
    reading: str, frames: dict[str, dict[Any, dict[int, pd.DataFrame]]], runs: pd.DataFrame
) -> list[dict[str, Any]]:
    """One row per experiment under ``reading``: both speed-ups across runs, the split."""
    rows = []
    for exp in EXPERIMENTS:
        by_run = {
            f"{value}/s{seed}": frame
            for value, seeds in frames.get(exp.name, {}).items()
            for seed, frame in seeds.items()
        }
        if not by_run:
            continue
        mine = runs[runs.experiment == exp.name]
        paper = across_runs(mine.paper_speedup_pct.tolist())
        matched = across_runs(mine.matched_speedup_pct.tolist())
        split = phase_split(by_run) if len(by_run) >= 2 else None
        row: dict[str, Any] = {
            "experiment": exp.name,
            "reading": reading,
            "runs": len(by_run),
            "seeds": int(mine.seed.nunique()),
            "paper-style speed-up [%]": _ci(paper),
            "matched speed-up [%]": _ci(matched),
            "split: total [%]": fmt(split.total) if split else "",
        }
        for part in PARTS:
            row[f"split: {part} [%]"] = _ci(split.parts[part]) if split else ""
        for name, estimate in (("paper", paper), ("matched", matched)):
            row[f"{name}_value"], row[f"{name}_low"], row[f"{name}_high"] = (
                estimate.value, estimate.low, estimate.high,
            )  # fmt: skip
        if split:
            for part in PARTS:
                e = split.parts[part]
                row[f"{part}_value"], row[f"{part}_low"], row[f"{part}_high"] = (
                    e.value,
                    e.low,
                    e.high,
                )
        rows.append(row)
    return rows


def curves(frames: dict[str, dict[Any, dict[int, pd.DataFrame]]]) -> pd.DataFrame:
    """Per experiment, condition and training cycle: the mean steps over seeds, the seeds'
    95% interval, and the condition's test-phase mean (over seeds)."""
    rows = []
    for exp in EXPERIMENTS:
        for value, seeds in frames.get(exp.name, {}).items():
            per_seed = pd.DataFrame({s: cycle_means(f) for s, f in seeds.items()})
            tests = [f[(f.phase == TEST) & ~f.diverged].steps.mean() for f in seeds.values()]
            for cycle, values in per_seed.iterrows():
                e = across_runs(values.tolist())
                rows.append(
                    {"experiment": exp.name, "condition": condition_label(exp, value),
                     "cycle": int(cycle), "mean": e.value, "low": e.low, "high": e.high,
                     "test_mean": float(np.mean(tests)), "seeds": len(seeds)}
                )  # fmt: skip
    return pd.DataFrame(rows)


INTRO = f"""\
# Learning, transient and geometry, separated

The paper compares the test phase with the whole training phase ("~15% faster in
test"). That difference mixes three things: the learning transient (the first training
cycles come before the network has learned the load), the geometry (training goes round
the cycle 1 -> 2 -> ... -> N -> 1, the test phase draws random target pairs, whose
distances differ), and what is left. Per experiment and reading, over its runs with a
training and a test phase:

- **paper-style speed-up**: 100 (m_train - m_test) / m_train per run, the mean over the
  runs with its 95% t interval across them;
- **matched speed-up**: the test phase against the last {LATE_CYCLES} training cycles on
  the same transitions (same origin and target), from a reached start, each transition
  weighted by its test tasks: > 0 means the test phase reaches the same targets faster;
- **split**: the regression steps = a + b test + c distance + d start_reached + early
  training cycles + run effects (OLS, standard errors clustered by run) splits the
  difference of the phase means exactly into *rest* (-b: test against late training at
  equal distance and start), *transient* (the early cycles' excess), *geometry* (c times
  the drop of the mean transition distance), *start* and *runs' mix*, each in % of the
  training mean with its 95% CI (t with runs - 1 degrees of freedom).

A timeout counts as its 2000 steps; diverged tasks and each run's first task (from the
home pose) are left out. `learning_runs.csv` has every run's numbers,
`learning_curves.csv` every reading's mean per training cycle with its 95% interval
across seeds, and `learning.png` the default reading's curves. Written by
`make figures` from the run records.
"""


def report(summary: pd.DataFrame, runs: pd.DataFrame, readings: dict[str, str]) -> str:
    parts = [INTRO]
    maps = (
        ", ".join(f"{key}: `{name}` ({input_map})" for key, (name, input_map) in readings.items())
        if readings
        else "none"
    )
    parts.append(f"Readings (key: name (input map)): {maps}.\n")
    if summary.empty:
        return "\n".join([*parts, "Not run yet.\n"])
    shown = [c for c in summary.columns if not c.endswith(("_value", "_low", "_high"))]
    parts += ["## Per experiment and reading\n", markdown(summary[shown]), ""]
    seeds = runs.groupby(["experiment", "reading"]).seed.nunique()
    single = [f"{e} ({r})" for (e, r), n in seeds.items() if n < 2]
    if single:
        parts.append("Resting on one seed: " + ", ".join(single) + ".\n")
    return "\n".join(parts) + "\n"


def write(settings: Any, out: Path) -> list[Path]:
    """Write the learning outputs into ``out`` from ``settings.results_root``."""
    from neuroarm.studies.learning.figures import learning_figure

    summaries, all_runs, all_curves, readings = [], [], [], {}
    for key, name in settings.paper_readings.items():
        frames = run_frames(settings.results_root, name)
        if not frames:
            continue
        runs = run_rows(name, frames)
        readings[key] = (name, map_of_reading(name))
        all_runs.append(runs)
        summaries += summary_rows(name, frames, runs)
        all_curves.append(curves(frames).assign(reading=name))
    summary = pd.DataFrame(summaries)
    runs = pd.concat(all_runs, ignore_index=True) if all_runs else pd.DataFrame()
    written = [
        write_text(out / "learning.md", report(summary, runs, readings)),
        write_text(out / "learning.csv", summary.to_csv(index=False)),
        write_text(out / "learning_runs.csv", runs.to_csv(index=False)),
    ]
    every_curve = pd.concat(all_curves, ignore_index=True) if all_curves else None
    if every_curve is not None:
        written.append(write_text(out / "learning_curves.csv", every_curve.to_csv(index=False)))
    default = next(iter(settings.paper_readings.values()), "")
    return [
        *written,
        *drawn(out, "learning", learning_figure, every_curve, default, formats=("png",)),
    ]
