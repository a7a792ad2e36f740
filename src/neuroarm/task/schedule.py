"""The order the arm visits the targets in (spec §6).

The schedule has a training phase of ``train_cycles`` cycles 1→2→…→N (N·cycles tasks)
and a test phase of ``n_test_tasks`` tasks, each to a training target drawn at random,
never the one the arm is already at. The arm is never reset between tasks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neuroarm.config.rules import Rule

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


def schedule(
    n_targets: int, train_cycles: int, n_test_tasks: int, rng: np.random.Generator
) -> list[ScheduledTask]:
    """Training cycles over targets 0..N-1, then random test tasks (no repeated target)."""
    tasks = [
        ScheduledTask(TRAIN, cycle * n_targets + target, cycle, target)
        for cycle in range(train_cycles)
        for target in range(n_targets)
    ]
    if n_test_tasks > 0:
        TEST_PHASE_TARGETS.check("n_targets", n_targets, "schedule")
    current = tasks[-1].target if tasks else None
    for index in range(n_test_tasks):
        choices = [t for t in range(n_targets) if t != current]
        current = int(rng.choice(choices))
        tasks.append(ScheduledTask(TEST, index, -1, current))
    return tasks
