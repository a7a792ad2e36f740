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

nengo's ``spherical_transform_tfww`` costs ~30 numpy calls for one sample (~25 us a
control step, more than the physics). :meth:`InputScaling.__call__` evaluates the same
expressions in the same order, for the odd sphere dimension n + 1 that [q, dq] gives:
the powers with one ``np.power`` call (numpy's SIMD power differs from the C library's
in the last bit for ~6% of arguments, so it must be numpy's), the unit cube before and
the rest of the transform after it compiled (IEEE arithmetic, ``sqrt``, and
``sin``/``cos`` of the C library, as numpy's). ``tests/test_scaling.py`` checks it
bit for bit against nengo's function. With m = n / 2 (TFWW, Fang and Wang 1994,
section 4.3 and eq. 1.5.28):

    g_m = 1,  g_j = g_(j+1) c_(j-1)^(2 / (2j + 1))  (j = m-1 ... 1),  g_0 = 0
    d_k = sqrt(g_(k+1) - g_k),  phi = c_(m-1 ...),  phi_k <- 2 pi phi_k (k >= 1)
    y_0 = d_0 (1 - 2 phi_0),  (y_1, y_2) = 2 d_0 sqrt(phi_0 (1 - phi_0)) (cos, sin)(phi_1)
    (y_(2k+1), y_(2k+2)) = d_k (cos, sin)(phi_(k+1))   (k = 1 ... m-1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from neuroarm.config.rules import Rule, check_all, finite_numbers, number_above

TWO_PI = 2 * np.pi  # nengo's factor of the angles phi_k, k >= 1
MEANS = finite_numbers()
VARIANCES = Rule(
    lambda values: MEANS.holds(values) and all(v > 0 for v in values), "finite numbers, all > 0"
)
FIT_RULES = {"n_std": number_above(0), "min_variance": number_above(0)}


@dataclass(frozen=True)
class InputScaling:
    """Per-input offset and scale of the joint state, in the order [q..., dq...]."""

    means: np.ndarray
    variances: np.ndarray
    _exponents: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        means = np.asarray(self.means, dtype=float)
        variances = np.asarray(self.variances, dtype=float)
        if means.ndim != 1 or means.shape != variances.shape:
            raise ValueError(
                "InputScaling: means and variances must be 1-D and of equal length, "
                f"got shapes {means.shape} and {variances.shape}"
            )
        MEANS.check("means", means.tolist(), "InputScaling")
        VARIANCES.check("variances", variances.tolist(), "InputScaling")
        if len(means) % 2 or not len(means):
            raise ValueError(
                "InputScaling: means and variances cover [q, dq] of the adapted joints, "
                f"an even number >= 2 of values; got {len(means)}"
            )
        object.__setattr__(self, "means", means)
        object.__setattr__(self, "variances", variances)
        # nengo's exponents 2 / (2j + 1) of c_(j-1), j = 1 ... m-1
        m = len(means) // 2
        exponents = np.array([2.0 / (2 * j + 1) for j in range(1, m)])
        object.__setattr__(self, "_exponents", exponents)

    @property
    def n_input(self) -> int:
        return len(self.means)

    def to_unit_cube(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """c = clip(([q, dq] - means) / variances / 2 + 1/2, 0, 1); NaN stays NaN."""
        cube = np.empty(self.n_input)
        _unit_cube(
            np.asarray(q, dtype=float), np.asarray(dq, dtype=float), self.means,
            self.variances, cube,
        )  # fmt: skip
        return cube

    def __call__(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """The network input for joint angles ``q`` and velocities ``dq``: n + 1 values,
        equal bit for bit to ``spherical_transform_tfww`` of the unit-cube point."""
        cube = self.to_unit_cube(q, dq)
        powers = np.power(cube[: len(self._exponents)], self._exponents)
        sphere = np.empty(self.n_input + 1)
        _tfww_odd(cube, powers, sphere)
        return sphere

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
    check_all("fit_scaling", FIT_RULES, n_std=n_std, min_variance=min_variance)
    return InputScaling(
        means=states.mean(axis=0),
        variances=np.maximum(n_std * states.std(axis=0), min_variance),
    )


@numba.njit(cache=True)
def _unit_cube(q, dq, means, variances, cube):
    """cube = clip(([q, dq] - means) / variances / 2 + 1/2, 0, 1), as numpy evaluates it."""
    n = len(q)
    for i in range(2 * n):
        value = q[i] if i < n else dq[i - n]
        value = (value - means[i]) / variances[i] / 2.0 + 0.5
        # np.clip's result for every value, NaN included
        value = 1.0 if value > 1.0 else value
        cube[i] = 0.0 if value < 0.0 else value


@numba.njit(cache=True)
def _tfww_odd(cube, powers, sphere):
    """nengo's ``spherical_transform_tfww`` of one point for odd s = len(cube) + 1,
    given powers[j - 1] = cube[j - 1] ** (2 / (2j + 1)); see the module docstring."""
    m = len(cube) // 2
    g = np.empty(m + 1)
    g[m] = 1.0
    for j in range(m - 1, 0, -1):
        g[j] = g[j + 1] * powers[j - 1]
    g[0] = 0.0
    d = np.empty(m)
    for k in range(m):
        d[k] = math.sqrt(g[k + 1] - g[k])
    phi0 = cube[m - 1]
    f = 2 * d[0] * math.sqrt(phi0 * (1 - phi0))
    sphere[0] = d[0] * (1 - 2 * phi0)
    phi1 = cube[m] * TWO_PI
    sphere[1] = f * math.cos(phi1)
    sphere[2] = f * math.sin(phi1)
    for k in range(1, m):
        phi = cube[m + k] * TWO_PI
        sphere[2 * k + 1] = d[k] * math.cos(phi)
        sphere[2 * k + 2] = d[k] * math.sin(phi)
