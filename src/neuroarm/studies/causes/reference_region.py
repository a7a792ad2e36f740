"""The reference target region: a box around the start, sized by the reference example's reach.

The paper draws "random target points in the operational space" and gives no region. The
reference library's adaptive-control example reaches once, from the start position s to
s + (0.2, -0.2, -0.2) m: a reach of length L = |(0.2, -0.2, -0.2)| = 0.3464 m. The
reference region reads the paper's phrase literally, as a box in operational space
centred on s (``arm.targets.box_half_width`` h [m]), and takes its size from that
example alone: h is the half-width at which two distinct targets of a set lie L apart on
average. No simulation and no published number enters; only forward kinematics does.

The targets are drawn as every region's are (:func:`neuroarm.task.targets.sample_targets`),
with the region ``conf/geometry/reference.yaml`` configures (:func:`configured_region`):
joint perturbations around home, wide enough that the box, not the perturbation, bounds
the region, with the spec's filters (limit margin, floor, radius, 0.15 m from the
previous target), so every target is reachable by construction. Only its half-width is
solved here.

A set's spacing is the mean of |x_i - x_j| over its distinct ordered pairs: what a test
task's reach averages, since each test target is drawn uniformly from the targets the arm
is not at. :func:`mean_spacing` averages it over :data:`CALIBRATION_SEEDS` sets at each
target count of :data:`TARGET_COUNTS`; :func:`solve_half_width` bisects h to
:data:`RESOLUTION`. The calibration seeds are not the seeds of any run.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from neuroarm.config.arm_checks import target_region
from neuroarm.config.compose import compose
from neuroarm.plant.arm import Arm
from neuroarm.task.targets import TargetRegion, sample_targets

REACH = (0.2, -0.2, -0.2)  # m: the reference example's reach from the start position
REACH_LENGTH = float(np.linalg.norm(REACH))
TARGET_COUNTS = (3, 6, 9)  # the study's rows: Figs 2-3 (3 targets), Table 1 (6, 9)
CALIBRATION_SEEDS = range(9000, 9100)
RESOLUTION = 0.001  # m
BRACKET = (0.15, 0.45)  # m: half-widths between which the solution lies


def configured_region(geometry: str) -> TargetRegion:
    """The Jaco2's target region under ``geometry=<geometry>`` (``conf/geometry/``)."""
    return target_region(compose(f"geometry={geometry}"))


def region_of(half_width: float) -> TargetRegion:
    """The configured reference region with its box at ``half_width`` [m]."""
    return replace(configured_region("reference"), box_half_width=half_width)


def set_spacing(targets: np.ndarray) -> float:
    """Mean distance [m] between the distinct targets of one set, over ordered pairs."""
    n = len(targets)
    distances = np.linalg.norm(targets[:, None, :] - targets[None, :, :], axis=2)
    return float(distances[~np.eye(n, dtype=bool)].mean())


def mean_spacing(arm: Arm, region: TargetRegion, seeds=CALIBRATION_SEEDS) -> float:
    """The spacing of sets drawn from ``region``, averaged over seeds and TARGET_COUNTS."""
    spacings = [
        set_spacing(sample_targets(arm, n, region, np.random.default_rng(seed)))
        for n in TARGET_COUNTS
        for seed in seeds
    ]
    return float(np.mean(spacings))


def solve_half_width(arm: Arm, target: float = REACH_LENGTH) -> float:
    """The half-width [m], to RESOLUTION, whose mean spacing is ``target`` (bisection;
    the spacing grows with the box)."""
    low, high = BRACKET
    reference = configured_region("reference")
    while high - low > RESOLUTION / 2:
        middle = (low + high) / 2
        if mean_spacing(arm, replace(reference, box_half_width=middle)) < target:
            low = middle
        else:
            high = middle
    return round((low + high) / 2 / RESOLUTION) * RESOLUTION
