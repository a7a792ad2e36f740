"""Where the targets of the reaching task lie (the-paper.md#task).

Targets are reachable points found by forward kinematics: perturb the home pose's
joints by uniform ±perturbation [rad], keep the end-effector position if every limited
joint stays ``limit_margin`` [rad] inside its limits, z > z_min [m], horizontal radius
> radius_min [m], and it is ≥ min_separation [m] from the previously kept target.

A region may also be a box in operational space: with ``box_half_width`` h [m], a point
is kept only if |x_i - s_i| <= h on every axis i, where s is the end-effector position
at the home pose (where the reference example's reach starts). The joint perturbation
then only has to be wide enough to reach the whole box; drawing through the joints keeps
every target reachable by construction.

"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neuroarm.checks import (
    REQUIRED,
    Param,
    check_all,
    finite_number,
    integer_at_least,
    number_above,
    number_at_least,
    optional,
    rules_of,
)
from neuroarm.plant.arm import Arm

# where a run draws its targets (``arm.targets``; the geometry group changes the region);
# the joints and the floor are each arm's (its conf/arm/ file)
PARAMS = {
    "perturbed_joints": Param(REQUIRED, None, "the joints perturbed around the start pose"),
    "perturbation": Param(0.6, number_above(0, "rad"), "each perturbed joint's uniform ± "
                          "around the start pose [rad] (the spec region; mid and tight: 0.4)"),
    "limit_margin": Param(0.2, number_at_least(0, "rad"), "how far inside each limited "
                          "joint's range a drawn angle stays [rad]"),
    "z_min": Param(REQUIRED, optional(finite_number("metres"), "no floor"),
                   "the lowest target [m]"),
    "radius_min": Param(REQUIRED, optional(finite_number("metres"), "no minimum"),
                        "the least horizontal distance from the base axis [m]"),
    "min_separation": Param(0.15, number_at_least(0, "metres"), "the least distance from the "
                            "previous target [m] (mid and tight: 0.10)"),
    "max_draws": Param(100000, integer_at_least(1), "draws before the region is refused"),
    "box_half_width": Param(None, optional(number_above(0, "metres"), "no box"), "keep only "
                            "targets within this of the home pose's end-effector position on "
                            "every axis [m] (conf/geometry/reference.yaml)"),
}  # fmt: skip
RULES = rules_of(PARAMS)


@dataclass(frozen=True)
class TargetRegion:
    """Where targets may lie, for one arm: every field from the arm's config
    (``arm.targets``; the geometry group chooses the region), with no second default
    here."""

    perturbed_joints: tuple[int, ...]
    perturbation: float
    limit_margin: float
    z_min: float | None
    radius_min: float | None
    min_separation: float
    max_draws: int
    box_half_width: float | None

    def __post_init__(self) -> None:
        values = {name: getattr(self, name) for name in RULES}
        check_all("TargetRegion", RULES, **values)


def sample_targets(
    arm: Arm, n_targets: int, region: TargetRegion, rng: np.random.Generator
) -> np.ndarray:
    """(n_targets, 3) reachable targets [m], drawn by rejection from joint perturbations."""
    return sample_targets_with_joints(arm, n_targets, region, rng)[0]


def sample_targets_with_joints(
    arm: Arm, n_targets: int, region: TargetRegion, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """The targets of :func:`sample_targets` [m] and the joint angles each was drawn from
    (n_targets, n_joints) [rad]. Targets are accepted one after the other, so the first k
    of a draw of N are the draw of k."""
    if n_targets < 1:
        raise ValueError(f"sample_targets: n_targets must be >= 1, got {n_targets}")
    home = arm.home_q
    limits = arm.joint_limits
    limited = ~np.isnan(limits[:, 0])
    joints = np.asarray(region.perturbed_joints, dtype=int)
    start = arm.forward_kinematics(home)
    targets: list[np.ndarray] = []
    angles: list[np.ndarray] = []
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
        if region.box_half_width is not None and np.any(
            np.abs(xyz - start) > region.box_half_width
        ):
            continue
        if targets and np.linalg.norm(xyz - targets[-1]) < region.min_separation:
            continue
        targets.append(xyz)
        angles.append(q)
        if len(targets) == n_targets:
            return np.array(targets), np.array(angles)
    raise RuntimeError(
        f"sample_targets: found only {len(targets)} of {n_targets} targets in "
        f"{region.max_draws} draws; loosen the arm's target region"
    )
