"""The pre-training comparison (``pretraining_rule.md``): each strategy
against the paper's cyclic training, paired by seed.

Per strategy and outcome (test mean [steps], test reach rate [%]): the paired
differences strategy - cyclic, their mean with the 95% t interval, the paired t-test p,
Holm-adjusted over the four strategies within the outcome (statsmodels), and the verdict
(``helps``: adjusted p < 0.05 in the better direction; ``hurts``: the other way;
otherwise ``no difference detected``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats
from statsmodels.stats.multitest import multipletests

from neuroarm.recording.provenance import cpus_of, machines_of
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.studies.common.experiments import finished_runs
from neuroarm.studies.common.reading_names import reading_of, scaling_of
from neuroarm.studies.common.stats import CONFIDENCE
from neuroarm.studies.common.verdicts import NOT_JUDGED
from neuroarm.task.schedule import RANDOM, TEST

EXPERIMENT = "pretraining"
REFERENCE = "cyclic"
STRATEGIES = ("random", "double", "none", "wider")
# outcome -> True when lower is better
OUTCOMES = {"test_mean": True, "test_reach": False}
HELPS, HURTS, NONE = "helps", "hurts", "no difference detected"
EXPECTED_SEEDS = 10  # seeds 0-9 per strategy


# each strategy's design as the rule defines it: (n_targets, test_targets, train_phase,
# train_cycles, train_order); train_cycles is not a design factor without training
DESIGNS = {
    (3, None, True, 20, "cyclic"): REFERENCE,
    (3, None, True, 20, RANDOM): "random",
    (3, None, True, 40, "cyclic"): "double",
    (3, None, False, None, "cyclic"): "none",
    (6, 3, True, 20, "cyclic"): "wider",
}


def strategy_of(cfg) -> str | None:
    """Which strategy of the rule a stored config runs, by its design (targets, test
    targets, training phase, cycles and order); None for a design the rule does not name
    (e.g. the wider strategy's key on three targets, which trains cyclically on them)."""
    task = cfg.task
    train_phase = bool(task.train_phase)
    key = (
        int(cfg.n_targets),
        task.get("test_targets"),
        train_phase,
        int(task.train_cycles) if train_phase else None,
        task.get("train_order", "cyclic"),
    )
    return DESIGNS.get(key)


@dataclass(frozen=True)
class Outcomes:
    """A study's finished runs (:func:`outcomes`): ``frame``, one row per complete run
    (strategy, seed, what it ran under: input scaling, reading, precision [bits], task
    scale, the CPU model(s) it ran on, and with their ISA levels where recorded; both
    outcomes); ``diverged``, one per diverged run
    (strategy, seed, input scaling, run_name); ``off_design``, the run names whose design
    the rule does not name (:func:`strategy_of`), left out."""

    frame: pd.DataFrame
    diverged: pd.DataFrame
    off_design: list[str]


def outcomes(results_root: Path, experiment: str = EXPERIMENT) -> Outcomes:
    """The finished runs of ``experiment``, by strategy (:class:`Outcomes`)."""
    rows, diverged, off_design = [], [], []
    for row, cfg in finished_runs(results_root, experiment):
        strategy = strategy_of(cfg)
        if strategy is None:
            off_design.append(row.run_name)
            continue
        if row.status != "complete":
            diverged.append({"strategy": strategy, "seed": int(cfg.seed),
                             "scaling": scaling_of(cfg), "run_name": row.run_name})  # fmt: skip
            continue
        tasks = load_tasks(row.run_dir)
        test = tasks[tasks.phase == TEST]
        metadata = read_metadata(row.run_dir)
        rows.append(
            {
                "strategy": strategy,
                "seed": int(cfg.seed),
                "scaling": scaling_of(cfg),
                "reading": reading_of(cfg),
                "precision": int(cfg.adaptation.precision),
                "scale": str(cfg.task.name),
                "cpu": " + ".join(cpus_of(metadata)),
                "machine": " + ".join(machines_of(metadata)),
                "reused_from": metadata.get("reused_from"),  # a copy of another run's record
                "test_mean": float(test.steps.mean()),
                "test_reach": 100.0 * float(test.reached.mean()),
            }
        )
    diverged_frame = pd.DataFrame(diverged, columns=["strategy", "seed", "scaling", "run_name"])
    return Outcomes(pd.DataFrame(rows), diverged_frame, sorted(off_design))


def finished_seeds(frame: pd.DataFrame, diverged: pd.DataFrame) -> dict[str, int]:
    """Per strategy (cyclic among them), how many of its seeds have finished, complete or
    diverged (:func:`outcomes`' two frames)."""
    both = pd.concat([frame[["strategy", "seed"]] if not frame.empty else None,
                      diverged[["strategy", "seed"]]])  # fmt: skip
    counts = both.groupby("strategy").seed.nunique()
    return {s: int(counts.get(s, 0)) for s in (REFERENCE, *STRATEGIES)}


def judged(results: pd.DataFrame, finished: dict[str, int]) -> pd.DataFrame:
    """:func:`compare`'s rows as the rule judges them: once every strategy has finished
    all ``EXPECTED_SEEDS`` seeds (:func:`finished_seeds`), its verdicts; before that,
    every verdict reads ``NOT_JUDGED`` (the intervals of the pairs so far stay)."""
    complete = all(finished.get(s, 0) >= EXPECTED_SEEDS for s in (REFERENCE, *STRATEGIES))
    if complete or results.empty:
        return results
    return results.assign(verdict=NOT_JUDGED)


def paired(d: np.ndarray) -> dict[str, float]:
    """Paired differences ``d`` (one per seed, at least two): their count, mean with the
    95% t interval (n - 1 degrees of freedom), sd and the one-sample t-test p against 0."""
    half = stats.t.ppf(0.5 + CONFIDENCE / 2, len(d) - 1) * d.std(ddof=1) / np.sqrt(len(d))
    return {"seeds": len(d), "mean difference": float(d.mean()),
            "low": float(d.mean() - half), "high": float(d.mean() + half),
            "sd": float(d.std(ddof=1)), "p": float(stats.ttest_1samp(d, 0.0).pvalue)}  # fmt: skip


def compare(frame: pd.DataFrame) -> pd.DataFrame:
    """Per strategy and outcome: seeds, mean paired difference, 95% CI, p, Holm p, verdict."""
    rows = []
    if frame.empty:
        return pd.DataFrame()
    wide = frame.pivot_table(index="seed", columns="strategy", values=list(OUTCOMES))
    for outcome, lower_is_better in OUTCOMES.items():
        found = []
        for strategy in STRATEGIES:
            if (outcome, strategy) not in wide or (outcome, REFERENCE) not in wide:
                continue
            d = (wide[(outcome, strategy)] - wide[(outcome, REFERENCE)]).dropna().to_numpy()
            if len(d) < 2:
                continue
            found.append({"outcome": outcome, "strategy": strategy, **paired(d)})
        if not found:
            continue
        adjusted = multipletests([r["p"] for r in found], method="holm")[1]
        for row, p_holm in zip(found, adjusted, strict=True):
            better = row["mean difference"] < 0 if lower_is_better else row["mean difference"] > 0
            row["p (Holm)"] = float(p_holm)
            row["verdict"] = NONE if p_holm >= 0.05 else (HELPS if better else HURTS)
            rows.append(row)
    return pd.DataFrame(rows)
