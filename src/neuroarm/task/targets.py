"""The reaching task: which targets exist and the order the arm visits them in (spec §6).

Targets are reachable points found by forward kinematics: perturb the home pose's
joints by uniform ±perturbation [rad], keep the end-effector position if every limited
joint stays ``limit_margin`` [rad] inside its limits, z > z_min [m], horizontal radius
> radius_min [m], and it is ≥ min_separation [m] from the previously kept target.

The schedule has a training phase of ``train_cycles`` cycles 1→2→…→N (N·cycles tasks)
and a test phase of ``n_test_tasks`` tasks, each to a training target drawn at random,
never the one the arm is already at. The arm is never reset between tasks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neuroarm.plant.arm import Arm

TRAIN = "train"
TEST = "test"


@dataclass(frozen=True)
class TargetRegion:
    """Where targets may lie, for one arm (all fields from the arm's config)."""

    perturbed_joints: tuple[int, ...]
    perturbation: float = 0.6
    limit_margin: float = 0.2
    z_min: float | None = 0.25
    radius_min: float | None = 0.25
    min_separation: float = 0.15
    max_draws: int = 100_000


def sample_targets(
    arm: Arm, n_targets: int, region: TargetRegion, rng: np.random.Generator
) -> np.ndarray:
    """(n_targets, 3) reachable targets [m], drawn by rejection from joint perturbations."""
    if n_targets < 1:
        raise ValueError(f"sample_targets: n_targets must be >= 1, got {n_targets}")
    home = arm.home_q
    limits = arm.joint_limits
    limited = ~np.isnan(limits[:, 0])
    joints = np.asarray(region.perturbed_joints, dtype=int)
    targets: list[np.ndarray] = []
    for _ in range(region.max_draws):
        q = home.copy()
        q[joints] += rng.uniform(-region.perturbation, region.perturbation, size=len(joints))
        inside = (q[limited] >= limits[limited, 0] + region.limit_margin) & (
            q[limited] <= limits[limited, 1] - region.limit_margin
        )
        if not np.all(inside):
            continue
        xyz = arm.forward_kinematics(q)
        if region.z_min is not None and xyz[2] <= region.z_min:
            continue
        if region.radius_min is not None and np.hypot(xyz[0], xyz[1]) <= region.radius_min:
            continue
        if targets and np.linalg.norm(xyz - targets[-1]) < region.min_separation:
            continue
        targets.append(xyz)
        if len(targets) == n_targets:
            return np.array(targets)
    raise RuntimeError(
        f"sample_targets: found only {len(targets)} of {n_targets} targets in "
        f"{region.max_draws} draws; loosen the arm's target region"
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
    if n_test_tasks > 0 and n_targets < 2:
        raise ValueError("schedule: a test phase needs n_targets >= 2 (never the current target)")
    current = tasks[-1].target if tasks else None
    for index in range(n_test_tasks):
        choices = [t for t in range(n_targets) if t != current]
        current = int(rng.choice(choices))
        tasks.append(ScheduledTask(TEST, index, -1, current))
    return tasks
