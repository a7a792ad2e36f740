"""The PES-scaling side test (``pes_scaling_rule.md``): Fig 2's ensemble sizes with PES's
step divided by a fixed n_ref = 5000 instead of the ensemble's size, beside Fig 2's own
records (nengo's rule, divided by the size).

nengo's PES changes a decoder by -lr dt / n · e · a per step (n the presynaptic
ensemble's size, e the error, a the activities), so the decoded output learns at a speed
that does not depend on n. The side test's runs use lr · n / n_ref instead
(``adaptation.pes_reference_neurons``), so 2500 neurons learn half as fast in the decoded
output and 10000 twice as fast. Per seed:

- c, the fraction of all tasks (training and test) reached, and the completion deficit of
  the smaller against the larger size, 100 (c_large - c_small) / c_large [%];
- the test and training means [steps, timeouts at 2000];
- the targets reached within the run's first :data:`BUDGET_STEPS` steps.

The judgement (:func:`judge`) is on the 10 seeds' deficits of 2500 against 5000 neurons,
under each rule: the side test's, nengo's on the side test's code
(``pes_scaling_same_code_rule.md``, experiment ``pes_scaling_nengo``) and nengo's in Fig
2's records, which an earlier code made. Two checks say whether the side test stands
(:func:`equality_problems`): its 5000-neuron runs against Fig 2's (its own rule's check)
and against nengo's on the same code (the amendment's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.config.arm_checks import targets_seed_of
from neuroarm.recording.records import STATUS_COMPLETE, load_tasks
from neuroarm.studies.common.default_condition import LEARNING_RATE, N_TARGETS
from neuroarm.studies.common.experiments import collect, finished_runs
from neuroarm.studies.common.reading_names import reading_of, under_reading
from neuroarm.studies.common.stats import TInterval, t_interval
from neuroarm.task.schedule import TEST, TRAIN

EXPERIMENT = "pes_scaling"
SAME_CODE_EXPERIMENT = "pes_scaling_nengo"
SIZES = (2500, 5000, 10000)
REFERENCE_NEURONS = 5000  # n_ref: at this size the option changes nothing
SEEDS = tuple(range(10))
BUDGET_STEPS = 200_000
PAPER_DEFICIT = (10.0, 15.0)  # "2500 neurons complete 10-15% fewer tasks than 5000"
CHECKED_COLUMNS = ("steps", "reached", "final_error")  # the rule's task-for-task check
SUPPORTS = "supports the hypothesis"
DIRECTION_ONLY = "direction only"
DOES_NOT_SUPPORT = "does not support it"
TOO_FEW = "too few seeds for an interval"
SIDE, SAME_CODE, FIG2 = "side test", "nengo, same code", "Fig 2"
# each rule's runs: the PES step they take and the code that made them
PES_RULES = {
    SIDE: "divided by n_ref = 5000 (pes_scaling_rule.md)",
    SAME_CODE: "nengo's, divided by n (pes_scaling_same_code_rule.md; the side test's code)",
    FIG2: "nengo's, divided by n (Fig 2's records: another machine, an earlier code)",
}


def in_side_test(cfg: Any, reading: str, reference_neurons: int | None) -> bool:
    """Whether a stored config is one of the rules' runs: paper scale, ``reading`` (the
    default), PES divided by ``reference_neurons`` (None: by n, nengo's), 3 targets, lr
    5e-5, training then test, 64 bits, targets drawn from the run's own seed, seeds 0-9,
    one of the three sizes."""
    return (
        cfg.profile == "paper"
        and cfg.adaptation.get("pes_reference_neurons") == reference_neurons
        and reading_of(cfg) == reading
        and int(cfg.n_targets) == N_TARGETS
        and bool(np.isclose(float(cfg.learning_rate), LEARNING_RATE))
        and cfg.task.name == "paper"
        and int(cfg.adaptation.get("precision", 64)) == 64
        and int(cfg.seed) in SEEDS
        and targets_seed_of(cfg) == int(cfg.seed)
        and int(cfg.n_neurons) in SIZES
    )


@dataclass(frozen=True)
class Run:
    """One finished record of either rule."""

    rule: str  # a key of PES_RULES
    n_neurons: int
    seed: int
    status: str
    run_dir: Path


def side_test_runs(results_root: Path, reading: str) -> list[Run]:
    """The finished records under ``reading`` of the side test and of nengo's rule on
    the same code."""
    found = []
    for rule, experiment, reference in ((SIDE, EXPERIMENT, REFERENCE_NEURONS),
                                        (SAME_CODE, SAME_CODE_EXPERIMENT, None)):  # fmt: skip
        found += [
            Run(rule, int(cfg.n_neurons), int(cfg.seed), str(row.status), Path(row.run_dir))
            for row, cfg in finished_runs(results_root, experiment)
            if in_side_test(cfg, reading, reference)
        ]
    return found


def fig2_runs(results_root: Path, reading: str) -> list[Run]:
    """Fig 2's finished records at seeds 0-9 under ``reading``, as comparison.md takes
    them."""
    study = collect(results_root, keep=under_reading(reading))["fig2_ensemble_size"]
    return [
        Run(FIG2, int(size), seed, status, condition.runs[seed])
        for size, condition in study.items()
        if int(size) in SIZES
        for seed, status in condition.status.items()
        if seed in SEEDS and condition.complete[seed]
    ]


def budget_reached(tasks: pd.DataFrame, budget: int = BUDGET_STEPS) -> int:
    """Targets reached by tasks that ended within the run's first ``budget`` steps."""
    ended = tasks.steps.astype(int).cumsum() <= budget
    return int((tasks.reached & ended).sum())


def run_numbers(run: Run) -> dict[str, Any]:
    """One run's row: its identity, completion, phase means and budget count."""
    tasks = load_tasks(run.run_dir)
    steps = tasks.steps.astype(float)
    return {
        "rule": run.rule,
        "n_neurons": run.n_neurons,
        "seed": run.seed,
        "status": run.status,
        "tasks": len(tasks),
        "completion": float(tasks.reached.mean()),
        "test_mean": float(steps[tasks.phase == TEST].mean()),
        "train_mean": float(steps[tasks.phase == TRAIN].mean()),
        f"reached in {BUDGET_STEPS} steps": budget_reached(tasks),
        "run_name": run.run_dir.name,
    }


def numbers(runs: list[Run]) -> pd.DataFrame:
    """:func:`run_numbers` of every run."""
    return pd.DataFrame([run_numbers(run) for run in runs])


def deficit(c_small: float, c_large: float) -> float:
    """100 (c_large - c_small) / c_large [%]: how many fewer tasks the smaller size
    completes (NaN if the larger completes none)."""
    return 100.0 * (c_large - c_small) / c_large if c_large else float("nan")


def deficits(runs: pd.DataFrame, small: int, large: int) -> pd.DataFrame:
    """Per rule and seed with both sizes complete: the deficit of ``small`` against
    ``large`` (diverged runs left out)."""
    complete = runs[runs.status == STATUS_COMPLETE]
    wide = complete.pivot_table(index=["rule", "seed"], columns="n_neurons", values="completion")
    if small not in wide or large not in wide:
        return pd.DataFrame(columns=["rule", "seed", "deficit"])
    both = wide[[small, large]].dropna()
    values = [deficit(s, g) for s, g in zip(both[small], both[large], strict=True)]
    return both.reset_index()[["rule", "seed"]].assign(deficit=values)


def verdict(interval: TInterval, paper: tuple[float, float] = PAPER_DEFICIT) -> str:
    """The rule's judgement of a deficit interval [points]."""
    if not interval.has_interval:
        return TOO_FEW
    if interval.low > 0:
        overlaps = interval.low <= paper[1] and interval.high >= paper[0]
        return SUPPORTS if overlaps else DIRECTION_ONLY
    return DOES_NOT_SUPPORT


@dataclass(frozen=True)
class Judged:
    """One rule's deficit of 2500 against 5000 neurons over its seeds, and its verdict."""

    rule: str
    interval: TInterval
    verdict: str


def judge(runs: pd.DataFrame) -> list[Judged]:
    """The judgement under each rule of :data:`PES_RULES` (the side test's first)."""
    found = deficits(runs, 2500, 5000)
    judged = []
    for rule in PES_RULES:
        interval = t_interval(found.deficit[found.rule == rule])
        judged.append(Judged(rule, interval, verdict(interval)
                             if interval.n == len(SEEDS) else
                             f"not judged yet: {interval.n} of {len(SEEDS)} seeds"))  # fmt: skip
    return judged


def equality_problems(runs: list[Run], against: str) -> dict[int, list[str] | None]:
    """Per seed of the side test's 5000-neuron runs: how it differs from the ``against``
    rule's 5000-neuron record of that seed in steps, reached and final error task for
    task (empty: equal; None: ``against`` has no finished record of that seed yet)."""
    at_reference = [run for run in runs if run.n_neurons == REFERENCE_NEURONS]
    theirs = {run.seed: run for run in at_reference if run.rule == against}
    problems = {}
    for run in sorted((r for r in at_reference if r.rule == SIDE), key=lambda r: r.seed):
        if run.seed not in theirs:
            problems[run.seed] = None
            continue
        problems[run.seed] = table_differences(
            load_tasks(run.run_dir), load_tasks(theirs[run.seed].run_dir)
        )
    return problems


VOID = "void"
EQUAL = "equal"


def check_outcome(problems: dict[int, list[str] | None]) -> str:
    """A check's outcome over its seeds: ``void`` if any seed differs, ``equal`` once
    all of seeds 0-9 are compared and equal, else how many are compared so far."""
    if any(problems.values()):
        return VOID
    equal = [seed for seed, found in problems.items() if found == []]
    if sorted(equal) == list(SEEDS):
        return EQUAL
    compared = f"not complete: {len(equal)} of {len(SEEDS)} seeds compared"
    return compared + (", all equal" if equal else "")


def side_test_verdict(runs: list[Run]) -> tuple[str, float, float]:
    """The side test's verdict as the same-code amendment gives it (``void`` if its
    check fails, the check's progress until it is complete), and the mean deficits of
    2500 against 5000 neurons under the side test and under nengo's rule on the same
    code."""
    judged = {found.rule: found for found in judge(numbers(runs))}
    outcome = check_outcome(equality_problems(runs, SAME_CODE))
    verdict = judged[SIDE].verdict if outcome == EQUAL else outcome
    return verdict, judged[SIDE].interval.mean, judged[SAME_CODE].interval.mean


def table_differences(ours: pd.DataFrame, theirs: pd.DataFrame) -> list[str]:
    """What differs in :data:`CHECKED_COLUMNS` between two task tables, exactly."""
    if len(ours) != len(theirs):
        return [f"{len(ours)} tasks against {len(theirs)}"]
    found = []
    for column in CHECKED_COLUMNS:
        same = ours[column].to_numpy() == theirs[column].to_numpy()
        if not same.all():
            first = int(np.flatnonzero(~same)[0])
            found.append(f"{column}: {int((~same).sum())} tasks differ, the first task {first}")
    return found
