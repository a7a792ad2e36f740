"""Fig 2's "2500 neurons complete 10-15% fewer tasks than 5000", judged by
``Comparison.completion_deficit_row``: known answers at and beside its thresholds.

The deficit is 100 (c_large - c_small) / c_large of the completion rates (reached tasks
over all tasks of both phases). Reproduced within [7.5, 17.5] (the published 10-15, +-2.5
points), ``direction only`` above 0 outside it, ``not reproduced`` at or below 0. The
rates below are chosen so that each deficit is exact in binary: with 40 of 64 tasks
reached by the large ensemble (0.625), 37 of 64 (0.578125) gives 7.5 and 33 of 64 gives
17.5 exactly.
"""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.comparison import Comparison
from neuroarm.studies.common.experiments import UNPAIRED, ConditionRuns
from neuroarm.task.schedule import TEST, TRAIN

EXP = "fig2_ensemble_size"
CLAIM = {
    "id": "fewer_tasks_2500",
    "where": "text on Fig 2",
    "experiment": EXP,
    "conditions": {"n_neurons": [2500, 5000]},
    "range": [10.0, 15.0],
}


def table(reached: int, n: int) -> pd.DataFrame:
    """``n`` tasks, half training and half test, the first ``reached`` of them reached
    (1000 steps) and the rest timed out (2000 steps)."""
    hit = np.arange(n) < reached
    return pd.DataFrame(
        {
            "phase": [TRAIN if i % 2 else TEST for i in range(n)],
            "steps": np.where(hit, 1000, 2000),
            "reached": hit,
            "diverged": False,
        }
    )


@dataclass
class InMemory(ConditionRuns):
    """A condition whose task tables are given, not read from run records."""

    tables: dict[int, pd.DataFrame] = field(default_factory=dict)
    unfinished: str = ""

    def tasks(self, seed: int) -> pd.DataFrame:
        return self.tables[seed]

    @property
    def max_steps(self) -> int:
        return 2000

    def partial(self) -> str:
        return self.unfinished


def study(small: dict[int, tuple[int, int]], large: dict[int, tuple[int, int]], **kw):
    def condition(value, tables):
        runs = {seed: Path(".") for seed in tables}
        status = dict.fromkeys(tables, "complete")
        frames = {seed: table(*counts) for seed, counts in tables.items()}
        return InMemory(value, "paper", runs, status, frames, **kw)

    return {EXP: {2500: condition(2500, small), 5000: condition(5000, large)}}


def row(small, large, **kw):
    return Comparison(study(small, large, **kw), {}, n_resamples=9, seed=0).completion_deficit_row(
        CLAIM
    )


@pytest.mark.parametrize(
    ("small_reached", "n", "ours", "verdict"),
    [
        (37, 64, "7.5", v.REPRODUCED),  # exactly at the low threshold
        (371, 640, "7.2", v.DIRECTION),  # 7.25: just below it
        (33, 64, "17.5", v.REPRODUCED),  # exactly at the high threshold
        (329, 640, "17.8", v.DIRECTION),  # 17.75: just above it
        (36, 64, "10.0", v.REPRODUCED),  # inside
        (398, 640, "0.5", v.DIRECTION),  # 0.5: positive, far below the range
        (40, 64, "0.0", v.NOT_REPRODUCED),  # no deficit
        (41, 64, "-2.5", v.NOT_REPRODUCED),  # the small ensemble completes more
    ],
)
def test_the_deficit_and_its_verdict_at_and_beside_the_thresholds(small_reached, n, ours, verdict):
    large = (40 * n // 64, n)  # 0.625 reached
    got = row({0: (small_reached, n)}, {0: large})
    assert (got.ours, got.verdict) == (ours, verdict)
    assert got.seeds == "" and got.spread == "", "one seed: no per-seed verdicts"
    assert got.profile == "paper"


def test_three_seeds_pool_their_tasks_and_give_each_seeds_verdict():
    """Hand-worked: the large ensemble reaches every task; the small one 85, 90 and 100 of
    100 (deficits 15, 10, 0). Pooled: 275 of 300, a deficit of 8.33 (reproduced); 2 of 3
    seeds reproduce, more than half, so the pooled verdict stands. Spread: mean 8.33,
    sample sd sqrt(((15-8.33)^2 + (10-8.33)^2 + (0-8.33)^2) / 2) = 7.64."""
    got = row({0: (85, 100), 1: (90, 100), 2: (100, 100)}, {s: (100, 100) for s in range(3)})
    assert (got.ours, got.verdict) == ("8.3", v.REPRODUCED)
    assert got.seeds == "2/3 reproduced"
    assert got.spread == "8.3 ± 7.6"
    # the 95% prediction interval for a new seed, on y = ln(1 - d/100) (the ratios 0.85,
    # 0.90, 1): mean -0.08929, sd 0.08244; -0.08929 +- t(0.975, 2) 0.08244 sqrt(1 + 1/3)
    # = -0.08929 +- 4.303 x 0.08244 x 1.155 = -0.08929 +- 0.4096, back by d = 100 (1 - e^y):
    # -37.8 to 39.3, 77 points wide (informative); the published centre 12.5 is in
    assert got.prediction == "plausible draw (-37.8-39.3, n=3)"
    assert got.where == "text on Fig 2"


def test_two_seeds_give_each_seeds_verdict_and_their_spread():
    """Deficits 15 and 10 (85 and 90 of 100 against 100 of 100): pooled 175 of 200, 12.5;
    both reproduce; sd of (15, 10) = 3.54; too few seeds for a prediction interval."""
    got = row({0: (85, 100), 1: (90, 100)}, {s: (100, 100) for s in range(2)})
    assert (got.ours, got.verdict, got.seeds) == ("12.5", v.REPRODUCED, "2/2 reproduced")
    assert got.spread == "12.5 ± 3.5"
    assert got.prediction == "n < 3"


def test_seeds_that_mostly_do_not_reproduce_make_the_pooled_verdict_disagree():
    """The large ensemble reaches 40 of 64 in each of 4 seeds; the small one 33, 33, 40
    and 40 of 64 (deficits 17.5, 17.5, 0, 0). Pooled: 146 of 256 against 160 of 256, a
    deficit of 8.75 (reproduced), but only 2 of 4 seeds reproduce: not more than half."""
    got = row(
        {0: (33, 64), 1: (33, 64), 2: (40, 64), 3: (40, 64)},
        {s: (40, 64) for s in range(4)},
    )
    assert got.ours == "8.8"
    assert (got.seeds, got.verdict) == ("2/4 reproduced", v.SEEDS_DISAGREE)


def test_only_the_seeds_both_sizes_ran_are_compared():
    """Seed 1 of the small ensemble has no twin: pooled and per seed, the deficit is
    seed 0's alone (10), not seed 0's large against seeds 0 and 1's small (55)."""
    got = row({0: (90, 100), 1: (0, 100)}, {0: (100, 100)})
    assert (got.ours, got.verdict, got.seeds) == ("10.0", v.REPRODUCED, "")


def test_an_unfinished_run_or_a_missing_size_judges_nothing():
    unfinished = row({0: (90, 100)}, {0: (100, 100)}, unfinished="5 of 10 tasks (seed 0)")
    assert unfinished.verdict == "partial: 5 of 10 tasks (seed 0)" and unfinished.ours == ""
    one_unfinished = study({0: (90, 100)}, {0: (100, 100)})
    one_unfinished[EXP][5000].unfinished = "3 of 10 tasks (seed 0)"
    got = Comparison(one_unfinished, {}, n_resamples=9, seed=0).completion_deficit_row(CLAIM)
    assert got.verdict == "partial: 3 of 10 tasks (seed 0)" and got.ours == ""
    one_size = study({0: (90, 100)}, {0: (100, 100)})
    del one_size[EXP][5000]
    got = Comparison(one_size, {}, n_resamples=9, seed=0).completion_deficit_row(CLAIM)
    assert (got.verdict, got.ours) == (v.NOT_RUN, "")
    missing = Comparison({EXP: {}}, {}, n_resamples=9, seed=0).completion_deficit_row(CLAIM)
    assert (missing.verdict, missing.ours) == (v.NOT_RUN, "")
    label = "fewer tasks completed, 2500 vs 5000 neurons [%]"
    assert (missing.id, missing.quantity, missing.published) == ("fewer_tasks_2500", label, "10-15")


def test_sizes_with_no_seed_in_common_judge_nothing():
    got = row({1: (90, 100)}, {0: (100, 100)})
    assert (got.verdict, got.ours) == (v.NOT_RUN, "")


def test_a_large_ensemble_that_reaches_nothing_gives_no_deficit():
    """0 of 64 reached by 5000 neurons: the deficit, relative to it, is not a number."""
    got = row({0: (10, 64)}, {0: (0, 64)})
    assert (got.ours, got.verdict) == ("nan", v.NOT_REPRODUCED)


def test_runs_without_a_stored_profile_give_an_empty_profile_cell():
    one_run = {"runs": {0: Path(".")}, "status": {0: "complete"}}
    runs = {
        2500: InMemory(2500, None, **one_run, tables={0: table(36, 64)}),
        5000: InMemory(5000, None, **one_run, tables={0: table(40, 64)}),
    }
    got = Comparison({EXP: runs}, {}, n_resamples=9, seed=0).completion_deficit_row(CLAIM)
    assert (got.ours, got.profile) == ("10.0", "")


def _unpaired(tables: dict[int, tuple[int, int]], status: dict[int, str] | None = None):
    runs = {seed: Path(".") for seed in tables}
    status = {**dict.fromkeys(tables, "complete"), **(status or {})}
    frames = {seed: table(*counts) for seed, counts in tables.items()}
    return InMemory(2500, "paper", runs, status, frames)


def _with_unpaired(unpaired, large: dict[int, tuple[int, int]]):
    return Comparison(  # the paired sizes reach alike: no paired deficit
        {**study(dict(large), large), UNPAIRED.name: {2500: unpaired}},
        {}, n_resamples=9, seed=0,
    ).completion_deficit_row(CLAIM)  # fmt: skip


@pytest.mark.parametrize(
    ("small", "large", "cell"),
    [
        # on y = ln(1 - d/100), back by d = 100 (1 - e^y), t(0.975, 2) = 4.3027:
        # deficits 10, 12, 14 (45, 44, 43 of 100 against 50 of 100): y mean -0.12801, sd
        # 0.02273, half-width 4.3027 x 0.02273 x sqrt(4/3) = 0.11294; 1.5-21.4, 12.5 inside
        ({0: (45, 100), 1: (44, 100), 2: (43, 100)}, (50, 100), "plausible draw (1.5-21.4, n=3)"),
        # deficits 0, 1, 2 (100, 99, 98 of 200 against 100 of 200): -0.01008 +- 0.05019;
        # -4.1-5.8, 12.5 outside
        (
            {0: (100, 200), 1: (99, 200), 2: (98, 200)},
            (100, 200),
            "not a plausible draw (-4.1-5.8, n=3)",
        ),
        # just inside and just outside at the published centre, 12.5: deficits 7, 8, 9
        # give -0.08342 +- 0.05401, up to 12.8; deficits 6, 7, 8 give -0.07261 +- 0.05342,
        # up to 11.8
        ({0: (93, 200), 1: (92, 200), 2: (91, 200)}, (100, 200), "plausible draw (2.9-12.8, n=3)"),
        (
            {0: (94, 200), 1: (93, 200), 2: (92, 200)},
            (100, 200),
            "not a plausible draw (1.9-11.8, n=3)",
        ),
        ({0: (45, 100), 1: (44, 100)}, (50, 100), "n < 3"),  # two draws: no interval
    ],
)
def test_the_unpaired_interval_by_hand(small, large, cell):
    got = _with_unpaired(_unpaired(small), {s: large for s in small})
    assert got.prediction_unpaired == cell
    assert got.ours == "0.0", "the paired deficit is judged as before, on its own runs"


def test_a_diverged_draw_is_left_out_and_named_and_an_unfinished_one_waits():
    small = {0: (45, 100), 1: (44, 100), 2: (0, 100), 3: (43, 100)}
    unpaired = _unpaired(small, status={2: "diverged", 3: "running"})
    got = _with_unpaired(unpaired, {s: (50, 100) for s in small})
    assert got.prediction_unpaired == "n < 3; diverged, left out: seed 2"


def test_without_unpaired_runs_the_cell_stays_empty():
    got = row({0: (85, 100), 1: (90, 100), 2: (100, 100)}, {s: (100, 100) for s in range(3)})
    assert got.prediction_unpaired == ""
