"""What the closed loop asks of a controller: torques towards a target, and the signal the
adaptive term learns from.

Per step, :class:`~neuroarm.task.loop.ClosedLoop` calls ``u = generate(q, dq, target)``
with the arm's current joint angles and velocities, then hands the adaptive term
``training_signal`` (the controller's own correction of that step, [N m] per joint) and
adds the term's torques to ``u``. Any object with these two members can drive the loop;
:class:`~neuroarm.control.osc.OSC` is the paper's.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Controller(Protocol):
    """A joint-torque controller of one arm.

    Attributes
    ----------
    training_signal
        (n_joints,) the training signal of the last :meth:`generate` call [N m]: the
        error the adaptive term's learning rule drives towards zero (for the OSC, its
        PD torques before gravity compensation and null-space damping).
    """

    training_signal: np.ndarray

    def generate(self, q: np.ndarray, dq: np.ndarray, target: np.ndarray) -> np.ndarray:
        """Joint torques [N m] at joint angles ``q`` [rad] and velocities ``dq`` [rad/s]
        towards ``target`` [m]."""
        ...
