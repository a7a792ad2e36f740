"""The closed loop: one control step in the order of the-paper.md#control-step, and one reach.

1. read q, dq                       (kept current by Arm.step)
2. u = controller.generate(q, dq, target) (the OSC's law); u_train = its training signal
3. u[adapted] += network.step(scale(q, dq)[adapted], u_train[adapted])
   (or the integral term's output; nothing for PD only)
4. the load acts (extra torque, or the force it keeps on the end-effector)
5. one MuJoCo step
6. the reach criterion |x_EE - target| < threshold, and the divergence check: a joint
   speed above ``max_joint_speed``, a non-finite position, or MuJoCo's own instability
   handling (it zeroes non-finite or huge controls, resets a bad state and goes on)
   ends the task as diverged
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numba
import numpy as np

from neuroarm.adaptation.adapter import Adapter
from neuroarm.adaptation.scaling import ANGLE_CLIPPED, ANY_CLIPPED, N_CLIP_COUNTERS
from neuroarm.checks import (
    Param,
    Rule,
    check_all,
    integer_at_least,
    number_above,
    optional,
    rules_of,
)
from neuroarm.control.controller import Controller
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import Load
from neuroarm.task.compiled_step import CompiledStep

# MuJoCo's warnings when it finds a non-finite or huge value: it zeroes the controls
# (BADCTRL) or resets the state (BADQPOS, BADQVEL, BADQACC) and goes on
INSTABILITY_WARNINGS = tuple(
    int(getattr(mujoco.mjtWarning, f"mjWARN_{name}"))
    for name in ("BADCTRL", "BADQPOS", "BADQVEL", "BADQACC")
)
PARAMS = {
    "max_joint_speed": Param(50.0, Rule(lambda v: v > 0 and v == v, "rad/s > 0 (inf: no "
                             "speed check)"), "a task diverges when a joint speed exceeds this "
                             "[rad/s] (a choice: the default run's reaches peak at 4 rad/s)"),
    "training_signal_clip": Param(None, optional(number_above(0, "N m"), "off"), "clip each "
                                  "joint's training signal to ±this [N m]; null: off"),
}  # fmt: skip
RULES = rules_of(PARAMS)
# how a task is judged (``task``): its timeout and reach criterion
REACH_PARAMS = {
    "max_steps": Param(2000, integer_at_least(1), "timeout [steps of dt = 1 ms]; a timeout "
                       "counts its full max_steps"),
    "threshold": Param(0.02, number_above(0, "metres"), "reach criterion [m]: the hand within "
                       "this of the target"),
    "dwell_steps": Param(0, integer_at_least(0), "a reach needs this many consecutive steps "
                         "within the threshold; 0 or 1: the first step inside (the reference's "
                         "random-target example waits 50)"),
}  # fmt: skip


@dataclass(frozen=True)
class Reach:
    """Outcome of one task: steps taken, whether the target was reached, final error [m].

    A diverged task stopped at step ``steps``, where the state first became unphysical.
    ``clipped_steps`` and ``angle_clipped_steps``: of those steps, how many fed the
    network an input with any coordinate clipped, and with a joint angle's coordinate
    clipped (None without a scaled input).
    """

    steps: int
    reached: bool
    final_error: float
    diverged: bool = False
    clipped_steps: int | None = None
    angle_clipped_steps: int | None = None


class ClosedLoop:
    """Arm + controller + load, and optionally the adaptive network adding its torques.

    Parameters
    ----------
    controller
        Torques towards the target and the training signal (:class:`Controller`; the
        paper's is :class:`~neuroarm.control.osc.OSC`).
    max_joint_speed
        A task diverges when any joint speed exceeds this [rad/s].
    training_signal_clip
        If given, each joint's training signal is clipped to ±this [N m] before the
        network learns from it (a guard; the paper has none).
    compiled
        Reach with :class:`~neuroarm.task.compiled_step.CompiledStep` where it applies
        (the same numbers as :meth:`step`, tested; faster); False: always :meth:`step`.
    """

    def __init__(
        self,
        arm: Arm,
        controller: Controller,
        load: Load,
        adapter: Adapter | None = None,
        *,
        max_joint_speed: float = PARAMS["max_joint_speed"].default,
        training_signal_clip: float | None = PARAMS["training_signal_clip"].default,
        compiled: bool = True,
    ) -> None:
        check_all(
            "ClosedLoop",
            RULES,
            max_joint_speed=max_joint_speed,
            training_signal_clip=training_signal_clip,
        )
        self.arm = arm
        self.controller = controller
        self.load = load
        self.adapter = adapter
        self.max_joint_speed = float(max_joint_speed)
        self.training_signal_clip = training_signal_clip
        self._target_mocap = 0 if arm.model.nmocap else None
        self.last_adapt: np.ndarray | None = None  # u_adapt of the last step [N m]
        # the input scaling's clipping counters (neuroarm.adaptation.scaling), per reach
        self.input_clips = np.zeros(N_CLIP_COUNTERS, np.int64)
        load.attach(arm)
        self.compiled_step = CompiledStep(self) if compiled and CompiledStep.applies(self) else None

    def reset_arm(self) -> None:
        """The arm back at rest in its home pose, the load re-attached; the network keeps
        what it learned."""
        self.arm.reset()
        self.load.attach(self.arm)

    def step(self, target: np.ndarray) -> None:
        """Advance the arm one time step towards ``target`` [m]."""
        arm = self.arm
        u = self.controller.generate(arm.data.qpos, arm.data.qvel, target)
        if self.adapter is not None:
            joints = self.adapter.joints
            scaling = self.adapter.scaling
            x = (
                None
                if scaling is None
                else scaling(arm.data.qpos[joints], arm.data.qvel[joints], self.input_clips)
            )
            training = self.controller.training_signal[joints]
            if self.training_signal_clip is not None:
                np.clip(training, -self.training_signal_clip, self.training_signal_clip, training)
            self.last_adapt = self.adapter.network.step(x, training)
            u[joints] += self.last_adapt
        extra = self.load.torque(arm)
        if extra is not None:
            u += extra
        arm.step(u)

    def reach(
        self,
        target: np.ndarray,
        max_steps: int = REACH_PARAMS["max_steps"].default,
        threshold: float = REACH_PARAMS["threshold"].default,
        observe: Callable[[Arm], None] | None = None,
        dwell_steps: int = REACH_PARAMS["dwell_steps"].default,
    ) -> Reach:
        """Step until the end-effector has been within ``threshold`` [m] for
        ``dwell_steps`` consecutive steps (0 or 1: the first step inside), or
        ``max_steps`` pass. A reach's ``steps`` is the step that completed the dwell.

        ``observe(arm)``, if given, is called after every step.
        """
        target = np.asarray(target, dtype=float)
        if self._target_mocap is not None:
            self.arm.data.mocap_pos[self._target_mocap] = target
        error = float("nan")
        # views of MuJoCo's buffers, current after every step
        qvel = self.arm.data.qvel
        ee_position = self.arm.data.xpos[self.arm.ee_body_id]
        instability = [self.arm.data.warning[i] for i in INSTABILITY_WARNINGS]
        resets = sum([w.number for w in instability])
        compiled = self.compiled_step if observe is None else None
        self.input_clips[:] = 0
        inside, needed = 0, max(dwell_steps, 1)  # consecutive steps within the threshold
        steps = compiled.reach_steps(target) if compiled is not None else None
        for step in range(1, max_steps + 1):
            if steps is not None:
                next(steps)
            else:
                self.step(target)
            if observe is not None:
                observe(self.arm)
            offset = ee_position - target
            error = math.sqrt(offset.dot(offset))  # np.linalg.norm's own two operations
            if not (
                math.isfinite(error)
                and _speeds_within(qvel, self.max_joint_speed)
                and sum([w.number for w in instability]) == resets
            ):
                reach = Reach(step, False, error, diverged=True)
                break
            inside = inside + 1 if error < threshold else 0
            if inside >= needed:
                reach = Reach(step, True, error)
                break
        else:
            reach = Reach(max_steps, False, error)
        if compiled is not None:
            compiled.finish(reach.steps)
        if self.adapter is not None and self.adapter.scaling is not None:
            reach = dataclasses.replace(
                reach,
                clipped_steps=int(self.input_clips[ANY_CLIPPED]),
                angle_clipped_steps=int(self.input_clips[ANGLE_CLIPPED]),
            )
        return reach


@numba.njit(cache=True)
def _speeds_within(qvel: np.ndarray, limit: float) -> bool:
    """|qvel| <= limit for every joint (False for NaN)."""
    for value in qvel:
        if not abs(value) <= limit:
            return False
    return True
