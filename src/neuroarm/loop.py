"""The closed loop: one control step in the order of REPRODUCTION.md §2, and one reach.

1. read q, dq                       (kept current by Arm.step)
2. u = OSC(target); u_train = the OSC's training signal
3. u[adapted] += network.step(scale(q, dq)[adapted], u_train[adapted])
4. the load acts (extra torque, or the force it keeps on the end-effector)
5. one MuJoCo step
6. the reach criterion |x_EE - target| < threshold
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.arm import Arm
from neuroarm.control import OSC
from neuroarm.loads import Load
from neuroarm.scaling import InputScaling


@dataclass(frozen=True)
class Reach:
    """Outcome of one task: steps taken, whether the target was reached, final error [m]."""

    steps: int
    reached: bool
    final_error: float


@dataclass
class Adapter:
    """The adaptive network with the joints it drives and the scaling of its input."""

    network: DynamicsAdaptation
    joints: np.ndarray
    scaling: InputScaling

    def __post_init__(self) -> None:
        self.joints = np.asarray(self.joints, dtype=int)
        expected = 2 * len(self.joints)
        if self.scaling.n_input != expected or self.network.n_input != expected:
            raise ValueError(
                f"Adapter: {len(self.joints)} adapted joints need {expected} scaled inputs; "
                f"scaling has {self.scaling.n_input}, network {self.network.n_input}"
            )


class ClosedLoop:
    """Arm + OSC + load, and optionally the adaptive network adding its torques."""

    def __init__(self, arm: Arm, osc: OSC, load: Load, adapter: Adapter | None = None) -> None:
        self.arm = arm
        self.osc = osc
        self.load = load
        self.adapter = adapter
        self._target_mocap = 0 if arm.model.nmocap else None
        self.last_adapt: np.ndarray | None = None  # u_adapt of the last step [N m]
        load.attach(arm)

    def step(self, target: np.ndarray) -> None:
        """Advance the arm one time step towards ``target`` [m]."""
        arm = self.arm
        u = self.osc.generate(target)
        if self.adapter is not None:
            joints = self.adapter.joints
            x = self.adapter.scaling(arm.data.qpos[joints], arm.data.qvel[joints])
            self.last_adapt = self.adapter.network.step(x, self.osc.training_signal[joints])
            u[joints] += self.last_adapt
        extra = self.load.torque(arm)
        if extra is not None:
            u += extra
        arm.step(u)

    def reach(
        self,
        target: np.ndarray,
        max_steps: int,
        threshold: float,
        observe: Callable[[Arm], None] | None = None,
    ) -> Reach:
        """Step until the end-effector is within ``threshold`` [m] or ``max_steps`` pass.

        ``observe(arm)``, if given, is called after every step.
        """
        target = np.asarray(target, dtype=float)
        if self._target_mocap is not None:
            self.arm.data.mocap_pos[self._target_mocap] = target
        error = float("nan")
        for step in range(1, max_steps + 1):
            self.step(target)
            if observe is not None:
                observe(self.arm)
            error = float(np.linalg.norm(self.arm.ee_position - target))
            if error < threshold:
                return Reach(step, True, error)
        return Reach(max_steps, False, error)
