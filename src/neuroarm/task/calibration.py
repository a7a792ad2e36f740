"""Fitting the network's input scaling to the joint states the task will visit
(the-paper.md#network).

The reference example's fixed means and scales do not fit this start pose, so by default
(a **choice**, ``arm.input_scaling.mode=calibrate``) the scaling is fitted to the joint
states of a PD-only visit: the OSC without the adaptive network, under the run's load,
reaching the run's targets in training order for ``cycles`` cycles on a copy of the arm
(the run's own arm stays untouched at its start pose).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from neuroarm.adaptation.scaling import InputScaling, fit_scaling
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import Load
from neuroarm.task.loop import ClosedLoop


def calibrate_scaling(
    arm: Arm,
    make_osc: Callable[[Arm], OSC],
    load: Load,
    targets: np.ndarray,
    joints: np.ndarray,
    *,
    cycles: int,
    max_steps: int,
    threshold: float,
    n_std: float,
    min_variance: float,
    input_map: str,
) -> tuple[InputScaling, int]:
    """Fitted scaling of [q, dq] of ``joints`` onto the sphere by ``input_map``, and the
    number of states it was fitted to."""
    if cycles < 1:
        raise ValueError(f"calibrate_scaling: cycles must be >= 1, got {cycles}")
    visit = arm.copy()
    loop = ClosedLoop(visit, make_osc(visit), load, max_joint_speed=math.inf)  # PD only: no guard
    states: list[np.ndarray] = []

    def record(state: Arm) -> None:
        states.append(np.concatenate([state.data.qpos[joints], state.data.qvel[joints]]))

    for _ in range(cycles):
        for target in targets:
            loop.reach(target, max_steps, threshold, observe=record)
    fitted = fit_scaling(np.array(states), n_std, min_variance, input_map)
    return fitted, len(states)
