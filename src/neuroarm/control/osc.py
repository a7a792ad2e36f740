"""Operational space control of the end-effector position (Khatib 1987), position only.

At the state (q, dq) it is given, with J the 3 x n translational Jacobian, M the joint-space
inertia and g = -qfrc_bias (docs/explanation/the-paper.md#osc):

    Mx      = (J M^-1 J^T)^-1            (pinv, rcond 1e-4, if |det(J M^-1 J^T)| < 1e-3)
    e       = x - x_target               [m]
    lamb    = kp / kv,  sat = vmax / lamb
    e      <- e * sat / |e|   if |e| > sat          (velocity limiting, vmax [m/s])
    u_task  = kv * lamb * e                         (= kp * e when not saturated)
    u       = -kv M dq - J^T Mx u_task              <- the training signal
    u      <- u - g                                 (gravity/Coriolis compensation)
    u_null  = M (-kd dq),   Jbar = M^-1 J^T Mx
    u      <- u + (I - J^T Jbar^T) u_null           (joint damping in the null space)

Together this is the PD part of the paper's PID: the adaptive network supplies the rest.
The law is one numba-compiled function (LAPACK inv/det/pinv as numpy's), tested
against an independent numpy formulation of the same equations.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from neuroarm.checks import Param, check_all, number_above, number_at_least, optional, rules_of
from neuroarm.plant.arm import Arm

PARAMS = {
    "kp": Param(200.0, number_above(0), "task-space position gain [1/s^2] (the paper's Kp = 200)"),
    "kv": Param(None, optional(number_above(0), "sqrt(2 kp)"),
                "task-space velocity gain [1/s]; null: sqrt(2 kp), 20 for kp = 200"),
    "vmax": Param(0.5, number_above(0, "m/s"),
                  "end-effector speed limit of the velocity-limited error [m/s]"),
    "null_kd": Param(10.0, number_at_least(0), "null-space joint damping gain [1/s] (the "
                     "paper's Kd = 10, read as this; the other reading is controller.kv=10)"),
}  # fmt: skip
RULES = rules_of(PARAMS)

SINGULAR_DET = 1e-3
PINV_RCOND = 1e-4


class OSC:
    """Operational space controller with velocity limiting and null-space damping: a
    :class:`~neuroarm.control.controller.Controller` of one arm, given its state per call.

    Parameters
    ----------
    arm
        The arm (its model) the controller drives.
    kp
        Task-space position gain [1/s^2].
    kv
        Task-space velocity gain [1/s]; ``None`` gives sqrt(2 kp) (20 for kp = 200).
    vmax
        End-effector speed limit of the velocity-limited error [m/s].
    null_kd
        Joint damping gain of the null-space controller [1/s].
    """

    def __init__(
        self,
        arm: Arm,
        kp: float = PARAMS["kp"].default,
        kv: float | None = PARAMS["kv"].default,
        vmax: float = PARAMS["vmax"].default,
        null_kd: float = PARAMS["null_kd"].default,
    ) -> None:
        check_all("OSC", RULES, kp=kp, kv=kv, vmax=vmax, null_kd=null_kd)
        self.arm = arm
        self.kp = float(kp)
        self.kv = math.sqrt(2.0 * kp) if kv is None else float(kv)
        self.vmax = float(vmax)
        self.null_kd = float(null_kd)
        self.training_signal = np.zeros(arm.n_joints)

    def generate(self, q: np.ndarray, dq: np.ndarray, target: np.ndarray) -> np.ndarray:
        """Joint torques [N m] at joint angles ``q`` [rad] and velocities ``dq`` [rad/s]
        that drive the end-effector towards ``target`` [m] (abr_control's
        ``generate(q, dq, target)``). At the arm's own state the quantities MuJoCo has
        computed for it are used; at any other they are computed for (q, dq)
        (:meth:`~neuroarm.plant.arm.Arm.dynamics_at`), the arm left as it is."""
        arm = self.arm
        if np.array_equal(q, arm.data.qpos) and np.array_equal(dq, arm.data.qvel):
            ee, jacobian, mass = arm.ee_position, arm.jacobian(), arm.inertia()
            bias = -arm.gravity()  # qfrc_bias (the negation is exact)
        else:
            ee, jacobian, mass, bias = arm.dynamics_at(q, dq)
        u = np.empty(arm.n_joints)
        osc_law(
            jacobian,
            mass,
            np.array(dq, dtype=float),
            ee - np.asarray(target, dtype=float),
            bias,
            self.kp,
            self.kv,
            self.vmax,
            self.null_kd,
            u,
            self.training_signal,
        )
        return u


@numba.njit(cache=True)
def osc_law(jac, mass, dq, error, bias, kp, kv, vmax, kd, u, training):
    """The control law of the module docstring, compiled (one call per control step).

    ``error`` = x - x_target [m]; ``bias`` = qfrc_bias = -g. Writes the torques into
    ``u`` and the training signal into ``training``.
    """
    mass_inv = np.linalg.inv(mass)
    mx_inv = jac @ mass_inv @ jac.T
    if abs(np.linalg.det(mx_inv)) >= SINGULAR_DET:
        mx = np.linalg.inv(mx_inv)
    else:
        mx = np.linalg.pinv(mx_inv, rcond=PINV_RCOND)

    lamb = kp / kv
    saturation = vmax / lamb
    norm = np.sqrt(np.sum(error * error))
    if norm > saturation:
        error = error * (saturation / norm)
    u_task = kv * lamb * error

    train = -kv * (mass @ dq) - jac.T @ (mx @ u_task)
    training[:] = train
    u_null = mass @ (-kd * dq)
    jbar = mass_inv @ jac.T @ mx
    projector = np.eye(len(dq)) - jac.T @ jbar.T
    u[:] = (train + bias) + projector @ u_null
