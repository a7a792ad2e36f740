"""The classical integral term in the network's place: Fig 1 A's I-branch.

Per adapted joint i, with the OSC's training signal u_train [N m] (the PD torque the
network learns from) and the phase's learning gain g (1 while learning, 0 frozen):

    u_I[t]     = I[t]                                            output this step [N m]
    I[t + 1]   = clip(I[t] + g * ki * dt * u_train[t], -limit, limit)

so u_I = ki * integral of u_train dt, held within +-limit against wind-up.
``ki`` [1/s]: u_I grows by ki * u_train per second; ``limit`` [N m] per joint; ``dt``
[s]. The integral is kept across tasks (the network keeps what it learned as well) and
never reset; a frozen phase (g = 0) holds it.

This is PES with every neuron's activity a constant 1: PES changes a decoder by
``kappa * dt / n * u_train * a_j`` and the output is ``sum_j d_j * a_j``; with a_j = 1
for all n neurons the output grows by ``kappa * dt * u_train`` per step, the update
above with ki = kappa (and no clamp). Output first, then the update, as in nengo's
simulator, where a step's output reads the weights before that step's PES delta
(``tests/adaptation/test_integral.py`` checks this against nengo with constant-rate neurons).
What the integral term cannot do is what the network is for: its output depends on
nothing but time, not on the arm's state.
"""

from __future__ import annotations

import numpy as np

from neuroarm.checks import (
    Param,
    check_all,
    integer_at_least,
    number_above,
    number_at_least,
    rules_of,
)

# the integral term's gains a run's config sets (adaptation=integral)
PARAMS = {
    "ki": Param(20.0, number_at_least(0, "1/s"), "integral gain [1/s]: u_I grows by ki * "
                "u_train per second; chosen by +experiment=integral_gain (quick scale, seed 0)"),
    "limit": Param(30.5, number_above(0, "N m"), "anti-wind-up clamp per joint [N m]: the "
                   "Jaco2's largest peak torque"),
}  # fmt: skip
RULES = {
    "n_output": integer_at_least(1),
    **rules_of(PARAMS),
    "dt": number_above(0, "seconds"),
    "learning_rate": number_at_least(0),
}


class IntegralTerm:
    """u_I = ki * integral(u_train) dt per joint, clamped to +-limit (module docstring).

    Parameters
    ----------
    n_output
        Adapted joints.
    ki
        Integral gain [1/s].
    limit
        Anti-wind-up clamp [N m], per joint.
    dt
        Control step [s].
    learning_rate
        The rate a phase's rate is relative to (as the network's built rate): a phase
        at rate r integrates with gain r / learning_rate; 0 freezes the integral.
    """

    def __init__(
        self, n_output: int, ki: float, limit: float, dt: float, learning_rate: float
    ) -> None:
        check_all(
            "IntegralTerm",
            RULES,
            n_output=n_output,
            ki=ki,
            limit=limit,
            dt=dt,
            learning_rate=learning_rate,
        )
        self.n_output = n_output
        self.ki = float(ki)
        self.limit = float(limit)
        self.dt = float(dt)
        self.learning_rate = float(learning_rate)
        self.gain = 1.0
        self.integral = np.zeros(n_output)

    def set_learning_rate(self, learning_rate: float) -> None:
        """Integrate at ``learning_rate / self.learning_rate`` times ki from now on."""
        RULES["learning_rate"].check("learning_rate", learning_rate, "IntegralTerm")
        self.gain = 0.0 if self.learning_rate == 0.0 else learning_rate / self.learning_rate

    def step(self, x: np.ndarray | None, training_signal: np.ndarray) -> np.ndarray:
        """This step's u_I [N m] (``x``, the arm's state, is not used), then integrate."""
        output = self.integral.copy()
        self.integral += (self.gain * self.ki * self.dt) * np.asarray(training_signal)
        np.clip(self.integral, -self.limit, self.limit, out=self.integral)
        return output

    def activity(self) -> None:
        """No neurons, no spikes: nothing to count."""
        return None

    def reset_activity(self) -> None:
        return None

    def state(self) -> dict[str, np.ndarray]:
        return {"integral": self.integral.copy()}

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        self.integral[...] = state["integral"]

    def close(self) -> None:
        return None
