"""Mapping of the arm's joint state onto the unit hypersphere the ensembles represent.

DeWolf et al. (2016) feed the network (q, dq) of the adapted joints, scaled to the unit
cube and then spread over the surface of the (n + 1)-sphere (REPRODUCTION.md §4):

    s = (x - means) / variances          x = [q, dq] of the adapted joints
    c = clip(s / 2 + 1/2, 0, 1)          in the unit cube [0, 1]^n
    y = spherical_transform_tfww(c)      on the unit sphere in R^(n+1)

``variances`` is a scale (same units as x: rad or rad/s), not a squared quantity; the
name follows the reference example. Unclipped values would make the transform NaN.

The means and scales are a **choice**: fitted by :func:`fit_scaling` to joint states a
PD-only calibration visit recorded, or fixed values from the config.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from nengo.dists import ScatteredHypersphere


@dataclass(frozen=True)
class InputScaling:
    """Per-input offset and scale of the joint state, in the order [q..., dq...]."""

    means: np.ndarray
    variances: np.ndarray

    def __post_init__(self) -> None:
        means = np.asarray(self.means, dtype=float)
        variances = np.asarray(self.variances, dtype=float)
        if means.ndim != 1 or means.shape != variances.shape:
            raise ValueError(
                "InputScaling: means and variances must be 1-D and of equal length, "
                f"got shapes {means.shape} and {variances.shape}"
            )
        if not np.all(variances > 0):
            raise ValueError(f"InputScaling: variances must all be > 0, got {variances}")
        object.__setattr__(self, "means", means)
        object.__setattr__(self, "variances", variances)

    @property
    def n_input(self) -> int:
        return len(self.means)

    def to_unit_cube(self, state: np.ndarray) -> np.ndarray:
        """c = clip((state - means) / variances / 2 + 1/2, 0, 1)."""
        scaled = (np.asarray(state, dtype=float) - self.means) / self.variances
        return np.clip(scaled / 2.0 + 0.5, 0.0, 1.0)

    def __call__(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """The network input for joint angles ``q`` and velocities ``dq``: n + 1 values."""
        cube = self.to_unit_cube(np.concatenate([q, dq]))
        # spherical_transform_tfww scales part of its argument in place: give it a copy.
        return ScatteredHypersphere.spherical_transform_tfww(cube[np.newaxis].copy())[0]

    def as_dict(self) -> dict[str, list[float]]:
        return {"means": self.means.tolist(), "variances": self.variances.tolist()}


def fit_scaling(states: np.ndarray, n_std: float = 2.0, min_variance: float = 1e-3) -> InputScaling:
    """Fit means and scales to recorded joint states (rows: time, columns: [q, dq]).

    means = mean over time; variances = max(n_std * std, min_variance), so that
    about ±n_std standard deviations of each input span the unit cube.
    """
    states = np.asarray(states, dtype=float)
    if states.ndim != 2 or len(states) < 2:
        raise ValueError(f"fit_scaling: need a 2-D array of >= 2 states, got shape {states.shape}")
    if not n_std > 0 or not min_variance > 0:
        raise ValueError("fit_scaling: n_std and min_variance must be > 0")
    return InputScaling(
        means=states.mean(axis=0),
        variances=np.maximum(n_std * states.std(axis=0), min_variance),
    )
