"""The default reading decided again on seeds no choice has seen
(``default_reading_rule.md``).

The best fit (``reading=best_fit``) and the spec reading (``reading=spec``), both on the
reference's input map ``sct`` at 64 bits, are each judged on the hold-out's 13 numbers
(:func:`~neuroarm.studies.readings.holdout.holdout_numbers`) over the tasks of seeds 3-9
pooled, with the comparison's seeds rule: a pooled ``reproduced`` that 4 or more of the
7 seeds do not reproduce counts as ``seeds disagree``. A reading's score is how many of
the 13 are ``reproduced`` (a diverged run's numbers are not). Once all 56 runs have
finished, the best fit stays the default if its score is at least the spec reading's;
otherwise the spec reading becomes the default.

The rule is applied once per input scaling (``arm.input_scaling.mode``), each on its own
records: first under the calibrated, clipped scaling, whose input became a constant
within a few tasks; then, as ``readings_rescreen_rule.md`` says, under ``joint_range``,
between the best fit that study chose again (gravity x4 / mid) and the spec reading.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from neuroarm.config.arm_checks import targets_seed_of
from neuroarm.recording.records import STATUS_DIVERGED
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.comparison import Comparison, Row
from neuroarm.studies.common.default_condition import LEARNING_RATE, N_NEURONS, N_TARGETS
from neuroarm.studies.common.experiments import ConditionRuns, collect
from neuroarm.studies.common.inputs import INPUT_SCALINGS
from neuroarm.studies.common.reading_names import (
    SPEC_LEVELS,
    reading_name,
    spec_reading,
    under_reading,
)
from neuroarm.studies.readings.holdout import holdout_numbers

NEW_SEEDS = tuple(range(3, 10))
PRECISION = 64  # bits
# the input scalings the rule was applied under, the one that decides the default first
SCALINGS = INPUT_SCALINGS
# the best fit's levels under every scaling: the readings study chose them under both
BEST_FIT_LEVELS = {"load": "gravity x4", "geometry": "mid"}
# (experiment, the run key it varies, value): the hold-out's four conditions
CONDITIONS = (
    ("fig2_ensemble_size", "n_neurons", N_NEURONS),
    ("fig2_ensemble_size", "n_neurons", 2500),
    ("fig4_target_count", "n_targets", 5),
    ("fig4_target_count", "n_targets", 9),
)
HOLDOUT_TARGETS = (5, 9)
KEYS = ("best_fit", "spec")  # the two config keys (conf/reading/) the rule compares
EXPECTED_RUNS = len(KEYS) * len(CONDITIONS) * len(NEW_SEEDS)  # 56
BEST_FIT_STAYS = "the best fit stays the default"
SPEC_BECOMES = "the spec reading becomes the default"


def readings(scaling: str) -> dict[str, str]:
    """Config key -> the reading name it is judged under, on the reference's map and
    under the input ``scaling``."""
    if scaling not in SCALINGS:
        raise ValueError(f"the rule was applied under {', '.join(SCALINGS)}, not {scaling!r}")
    best_fit = reading_name({**SPEC_LEVELS, **BEST_FIT_LEVELS, "scaling": scaling})
    return {"best_fit": best_fit, "spec": spec_reading(scaling=scaling)}


def in_rule(cfg: Any) -> bool:
    """Whether a stored config is one of the rule's runs, under whichever reading: a new
    seed, 64 bits, targets drawn from the run's seed, one of the four conditions (Fig 2's
    at 3 targets, Table 1's at 5000 neurons), paper protocol at lr 5e-5."""
    if int(cfg.seed) not in NEW_SEEDS or int(cfg.adaptation.precision) != PRECISION:
        return False
    if targets_seed_of(cfg) != int(cfg.seed) or cfg.task.name != "paper":
        return False
    if abs(float(cfg.learning_rate) - LEARNING_RATE) > 1e-12:
        return False
    for experiment, key, value in CONDITIONS:
        if cfg.experiment_name == experiment and int(cfg[key]) == value:
            other = ("n_targets", N_TARGETS) if key == "n_neurons" else ("n_neurons", N_NEURONS)
            return int(cfg[other[0]]) == other[1]
    return False


def study_of(results_root: Path, reading: str) -> dict[str, dict[Any, ConditionRuns]]:
    """The rule's runs of one reading (its name), where the comparison looks for them."""
    under = under_reading(reading)
    return collect(results_root, keep=lambda cfg: in_rule(cfg) and under(cfg))


@dataclass(frozen=True)
class Judged:
    """One reading's part in the decision under one input scaling."""

    scaling: str
    key: str
    rows: list[Row]
    finished: int  # of the reading's 28 runs, complete or diverged
    diverged: list[str]  # run names

    @property
    def score(self) -> int:
        return sum(row.verdict == v.REPRODUCED for row in self.rows)


def judge(
    results_root: Path,
    published: dict,
    n_resamples: int,
    seed: int,
    margin: float,
    scaling: str,
) -> list[Judged]:
    """Both readings' 13 numbers on seeds 3-9 pooled under the input ``scaling``, their
    finished and diverged runs."""
    found = []
    for key, name in readings(scaling).items():
        study = study_of(results_root, name)
        conditions = [study[e].get(value) for e, _, value in CONDITIONS]
        finished = sum(done for c in conditions if c is not None for done in c.complete.values())
        diverged = [
            c.runs[s].name
            for c in conditions
            if c is not None
            for s, status in c.status.items()
            if status == STATUS_DIVERGED
        ]
        comparison = Comparison(study, published, n_resamples, seed, margin, True)
        rows = holdout_numbers(comparison, published, HOLDOUT_TARGETS)
        found.append(Judged(scaling, key, rows, int(finished), sorted(diverged)))
    return found


def decision(scores: dict[str, int], numbers: int, finished: int) -> str:
    """The rule's decision from the two scores (of ``numbers``), once all
    ``EXPECTED_RUNS`` have finished (``finished``: complete or diverged)."""
    if finished < EXPECTED_RUNS:
        return f"not decided yet: {finished} of {EXPECTED_RUNS} runs finished"
    best, spec = scores["best_fit"], scores["spec"]
    outcome = BEST_FIT_STAYS if best >= spec else SPEC_BECOMES
    return f"{outcome} (best fit {best} of {numbers}, spec reading {spec} of {numbers})"
