"""Stand-ins the tests of several packages share: a thread chooser's, and the fused
backend's twin networks and input stream."""

import numpy as np

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.adaptation.scaling import InputScaling

SCALING = InputScaling(np.zeros(10), np.ones(10), "tfww")


class StepLog:
    """A chooser's stand-in: which steps were timed, which only counted."""

    def __init__(self) -> None:
        self.calls: list[str] = []

    def record(self, seconds: float) -> None:
        self.calls.append("timed")

    def count_untimed(self) -> None:
        self.calls.append("untimed")


def twins(**kwargs):
    params = {"n_input": 10, "n_output": 5, "n_neurons": 120, "n_ensembles": 3, "seed": 0}
    params.update(kwargs)
    return (
        DynamicsAdaptation(**params, backend="nengo"),
        DynamicsAdaptation(**params, backend="fused"),
    )


def inputs(steps, seed=0, jump_at=None):
    """A random walk of the joint state and a slowly varying training signal.

    With ``jump_at``, the state jumps there to a far corner and stays, so that neurons
    active before fall silent for the rest of the run.
    """
    rng = np.random.default_rng(seed)
    q = rng.normal(size=5)
    for step in range(steps):
        q = q + 0.02 * rng.normal(size=5) if jump_at is None or step < jump_at else q
        if step == jump_at:
            q = np.full(5, 3.0)
        training = 2.0 * np.sin(0.004 * step + np.arange(5)) + 0.3 * rng.normal(size=5)
        yield SCALING(np.sin(q), np.cos(q)), training
