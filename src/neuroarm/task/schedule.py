"""The order the arm visits the targets in (the-paper.md#task).

The schedule has a training phase of ``train_cycles`` cycles 1→2→…→N (N·cycles tasks)
and a test phase of ``n_test_tasks`` tasks, each to a training target drawn at random,
never the one the arm is already at. The arm is never reset between tasks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neuroarm.checks import Param, Rule, boolean, integer_at_least, one_of

TRAIN = "train"
TEST = "test"
TEST_PHASE_TARGETS = Rule(
    lambda n: n >= 2, "a test phase needs >= 2 targets (a test task never repeats the current one)"
)


@dataclass(frozen=True)
class ScheduledTask:
    """One reach: its phase, its index within the phase, its cycle, and its target id."""

    phase: str
    task: int
    cycle: int
    target: int


CYCLIC, RANDOM = "cyclic", "random"
TRAIN_ORDERS = (CYCLIC, RANDOM)
# the protocol a run's config sets (``task``, and the top-level ``n_targets``)
PARAMS = {
    "n_targets": Param(3, integer_at_least(1), "targets per run (Table 1 and Fig 4: 4 to 9)"),
    "train_phase": Param(True, boolean(), "false: the test phase only (Fig 5 C)"),
    "train_cycles": Param(20, integer_at_least(0), "training cycles 1 -> 2 -> ... -> N over "
                          "the targets (the paper's 20)"),
    "n_test_tasks": Param(1000, integer_at_least(0), "test tasks, each to a random training "
                          "target (the paper's 1000)"),
    "train_order": Param(CYCLIC, one_of(TRAIN_ORDERS), "cyclic: the paper's 1 -> 2 -> ... -> "
                         "N; random: as many training tasks, each drawn as the test phase draws"),
    "test_targets": Param(None, None, "the test phase visits targets 0..k-1 only; null: all "
                          "n_targets"),
}  # fmt: skip


def schedule(
    n_targets: int,
    train_cycles: int,
    n_test_tasks: int,
    rng: np.random.Generator,
    train_order: str = CYCLIC,
    test_targets: int | None = None,
) -> list[ScheduledTask]:
    """Training over targets 0..N-1, then random test tasks (never the target the arm is at).

    ``train_order``: ``cyclic`` (the paper's: cycles 0 -> 1 -> ... -> N-1) or ``random``
    (the same number of tasks, each target drawn from those the arm is not at, as the
    test phase draws; drawn before the test phase, from the same stream). ``test_targets``:
    the test phase visits only targets 0..k-1 (None: all N).
    """
    k = n_targets if test_targets is None else test_targets
    if train_order == CYCLIC:
        tasks = [
            ScheduledTask(TRAIN, cycle * n_targets + target, cycle, target)
            for cycle in range(train_cycles)
            for target in range(n_targets)
        ]
    else:
        tasks, current = [], None
        for index in range(train_cycles * n_targets):
            current = _draw(rng, n_targets, current)
            tasks.append(ScheduledTask(TRAIN, index, index // n_targets, current))
    if n_test_tasks > 0:
        TEST_PHASE_TARGETS.check(
            "n_targets" if test_targets is None else "test_targets", k, "schedule"
        )
    current = tasks[-1].target if tasks else None
    for index in range(n_test_tasks):
        current = _draw(rng, k, current)
        tasks.append(ScheduledTask(TEST, index, -1, current))
    return tasks


def _draw(rng: np.random.Generator, n: int, current: int | None) -> int:
    """A target among 0..n-1 other than ``current``, uniformly."""
    return int(rng.choice([t for t in range(n) if t != current]))
