"""Mapping of the arm's joint state onto the unit hypersphere the ensembles represent.

DeWolf et al. (2016) feed the network (q, dq) of the adapted joints, scaled to the unit
cube and then spread over the surface of the (n + 1)-sphere:

    s = (x - means) / variances          x = [q, dq] of the adapted joints
    c = s / 2 + 1/2                      in the unit cube [0, 1]^n, where
    c <- c - floor(c)                    a periodic coordinate wraps (one turn: 2 variances)
    c <- clip(c, 0, 1)                   any other coordinate is clipped
    y = T(c)                             on the unit sphere in R^(n+1)

``variances`` is a scale (same units as x: rad or rad/s), not a squared quantity; the
name follows the reference example. Unclipped values would leave the cube, where T is
undefined (NaN). A clipped coordinate is saturation: a clipped first coordinate makes
every later sphere coordinate 0, whatever the state. Each call counts its clipped
coordinates (:data:`ANY_CLIPPED`, :data:`ANGLE_CLIPPED`), so a record can say how often
its network saw a saturated input.

The means and scales are a **choice** (``arm.input_scaling.mode``):

- ``joint_range`` (:func:`joint_range_scaling`): no joint angle ever leaves the cube. A
  continuous joint (no range in the MJCF) is periodic around its home angle with
  variance pi, so one turn spans the cube, as a real joint encoder reports it; a
  limited joint has mean = the middle of its range and variance = half the range plus
  a margin (MuJoCo's joint limits are soft);
  a velocity has mean 0 and variance = a bound per joint. Only velocities beyond their
  bound clip.
- ``calibrate``: fitted by :func:`fit_scaling` to joint states a PD-only calibration
  visit recorded (the arm leaves that posture under learning, so its angles clip).
- ``fixed``: values from the config.

The map T (``input_map``), ``sct`` (the reference's, the default) or ``tfww``, is
:mod:`neuroarm.adaptation.sphere_maps`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from neuroarm.adaptation.sphere_maps import BETAINCINV, INPUT_MAP, SCT, sct_map, tfww_odd
from neuroarm.checks import (
    REQUIRED,
    Param,
    Rule,
    check_all,
    finite_numbers,
    integer_at_least,
    number_above,
    one_of,
)

MEANS = finite_numbers()
VARIANCES = Rule(
    lambda values: MEANS.holds(values) and all(v > 0 for v in values), "finite numbers, all > 0"
)
FIT_RULES = {"n_std": number_above(0), "min_variance": number_above(0)}
VELOCITY_BOUNDS = Rule(
    lambda values: MEANS.holds(values) and all(v > 0 for v in values), "rad/s, finite, all > 0"
)
RANGE_MARGIN = Rule(lambda v: v >= 0 and math.isfinite(v), "rad, finite, >= 0")
SCALING_MODES = ("joint_range", "calibrate", "fixed")
CALIBRATION_LOADS = ("none", "run")
# how a run scales the joint state to the network's input (``arm.input_scaling``); the
# mode and the velocity bounds are each arm's (its conf/arm/ file)
PARAMS = {
    "mode": Param(REQUIRED, one_of(SCALING_MODES), "joint_range: continuous joints wrap "
                  "into one turn around home, limited joints span their MJCF range, velocities "
                  "span ±velocity_bounds, so no joint angle clips; calibrate: fitted to a "
                  "PD-only visit, then clipped (every record before joint_range); fixed: the "
                  "means and variances given"),
    "velocity_bounds": Param(REQUIRED, None, "|dq| [rad/s] per adapted joint spanning the "
                             "input (mode=joint_range); only faster velocities clip"),
    "range_margin": Param(0.1, RANGE_MARGIN, "how far past each limited joint's MJCF range "
                          "[rad] the input still spans (mode=joint_range): MuJoCo's limits "
                          "are soft, and the load presses joints against them"),
    "means": Param(None, None, "[q..., dq...] of the adapted joints (mode=fixed)"),
    "variances": Param(None, None, "their variances (mode=fixed)"),
    "calibration_cycles": Param(1, integer_at_least(1), "PD-only visits of the targets the "
                                "scaling is fitted to (mode=calibrate)"),
    "calibration_load": Param("run", one_of(CALIBRATION_LOADS), "run: calibrate under the "
                              "run's load; none: the unloaded PD reach"),
    "n_std": Param(2.0, FIT_RULES["n_std"], "variances = n_std * std of the calibration states"),
    "min_variance": Param(1e-3, FIT_RULES["min_variance"], "the least variance a fitted "
                          "input gets"),
}  # fmt: skip
# the counters each call of the scaling advances: calls with any coordinate clipped, and
# calls with a joint-angle coordinate clipped
ANY_CLIPPED, ANGLE_CLIPPED = 0, 1
N_CLIP_COUNTERS = 2


@dataclass(frozen=True)
class InputScaling:
    """Per-input offset and scale of the joint state, in the order [q..., dq...], the
    map of the unit cube onto the sphere (``input_map``, :data:`INPUT_MAPS`), and which
    inputs are periodic (``periodic``: wrapped into the cube, never clipped; default
    none)."""

    means: np.ndarray
    variances: np.ndarray
    input_map: str = SCT
    periodic: np.ndarray | None = None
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
        INPUT_MAP.check("input_map", self.input_map, "InputScaling")
        if len(means) % 2 or not len(means):
            raise ValueError(
                "InputScaling: means and variances cover [q, dq] of the adapted joints, "
                f"an even number >= 2 of values; got {len(means)}"
            )
        periodic = np.zeros(len(means), bool) if self.periodic is None else self.periodic
        periodic = np.asarray(periodic)
        if periodic.dtype != bool or periodic.shape != means.shape:
            raise ValueError(
                "InputScaling: periodic must be one bool per input, "
                f"got {periodic.dtype} of shape {periodic.shape}"
            )
        object.__setattr__(self, "means", means)
        object.__setattr__(self, "variances", variances)
        object.__setattr__(self, "periodic", periodic)
        # nengo's exponents 2 / (2j + 1) of c_(j-1), j = 1 ... m-1
        m = len(means) // 2
        exponents = np.array([2.0 / (2 * j + 1) for j in range(1, m)])
        object.__setattr__(self, "_exponents", exponents)

    @property
    def n_input(self) -> int:
        return len(self.means)

    def to_unit_cube(
        self, q: np.ndarray, dq: np.ndarray, clips: np.ndarray | None = None
    ) -> np.ndarray:
        """c = ([q, dq] - means) / variances / 2 + 1/2, wrapped into [0, 1] where periodic
        and clipped to [0, 1] elsewhere; NaN stays NaN. ``clips`` (int64, length
        :data:`N_CLIP_COUNTERS`), if given, counts this call's clipping."""
        cube = np.empty(self.n_input)
        if clips is None:
            clips = np.zeros(N_CLIP_COUNTERS, np.int64)
        fill_unit_cube(
            np.asarray(q, dtype=float), np.asarray(dq, dtype=float), self.means,
            self.variances, self.periodic, cube, clips,
        )  # fmt: skip
        return cube

    def __call__(
        self, q: np.ndarray, dq: np.ndarray, clips: np.ndarray | None = None
    ) -> np.ndarray:
        """The network input for joint angles ``q`` and velocities ``dq``: n + 1 values,
        the ``input_map`` of the unit-cube point (see the module docstring); ``clips``
        as in :meth:`to_unit_cube`."""
        cube = self.to_unit_cube(q, dq, clips)
        sphere = np.empty(self.n_input + 1)
        if self.input_map == SCT:
            sct_map(cube, sphere, BETAINCINV)
            return sphere
        powers = np.power(cube[: len(self._exponents)], self._exponents)
        tfww_odd(cube, powers, sphere)
        return sphere

    def as_dict(self) -> dict[str, list[float] | str]:
        return {
            "means": self.means.tolist(),
            "variances": self.variances.tolist(),
            "input_map": self.input_map,
            "periodic": self.periodic.tolist(),
        }


def joint_range_scaling(
    home: np.ndarray,
    limits: np.ndarray,
    velocity_bounds: np.ndarray,
    input_map: str,
    range_margin: float = PARAMS["range_margin"].default,
) -> InputScaling:
    """The scaling under which no joint angle leaves the cube (``mode=joint_range``).

    ``home``: the adapted joints' start angles [rad]; ``limits``: their (n, 2) ranges
    [rad], NaN for a continuous joint; ``velocity_bounds``: |dq| [rad/s] per joint that
    spans the cube (faster clips); ``input_map``: the cube's map to the sphere
    (``adaptation.input_map``); ``range_margin`` [rad]: how far past its range a
    limited joint still spans the cube (MuJoCo's limits are soft: a joint pressed against
    its limit passes it a little).

    continuous joint:  mean = home,                   variance = pi,  periodic
    limited joint:     mean = (low + high) / 2,       variance = (high - low) / 2 + margin
    velocity:          mean = 0,                      variance = velocity bound
    """
    home = np.asarray(home, dtype=float)
    limits = np.asarray(limits, dtype=float)
    bounds = np.asarray(velocity_bounds, dtype=float)
    if limits.shape != (len(home), 2) or bounds.shape != home.shape:
        raise ValueError(
            f"joint_range_scaling: {len(home)} joints need limits of shape ({len(home)}, 2) "
            f"and as many velocity bounds; got {limits.shape} and {bounds.shape}"
        )
    VELOCITY_BOUNDS.check("velocity_bounds", bounds.tolist(), "joint_range_scaling")
    RANGE_MARGIN.check("range_margin", range_margin, "joint_range_scaling")
    continuous = np.isnan(limits).any(axis=1)
    middle, half = limits.mean(axis=1), (limits[:, 1] - limits[:, 0]) / 2 + range_margin
    return InputScaling(
        means=np.concatenate([np.where(continuous, home, middle), np.zeros(len(home))]),
        variances=np.concatenate([np.where(continuous, np.pi, half), bounds]),
        input_map=input_map,
        periodic=np.concatenate([continuous, np.zeros(len(home), bool)]),
    )


def fit_scaling(
    states: np.ndarray,
    n_std: float = PARAMS["n_std"].default,
    min_variance: float = PARAMS["min_variance"].default,
    input_map: str = SCT,
) -> InputScaling:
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
        input_map=input_map,
    )


@numba.njit(cache=True)
def fill_unit_cube(q, dq, means, variances, periodic, cube, clips):
    """cube = ([q, dq] - means) / variances / 2 + 1/2 as numpy evaluates it, then
    c - floor(c) where ``periodic`` (in [0, 1]) and np.clip's [0, 1] elsewhere; adds 1 to
    clips[ANY_CLIPPED] if any coordinate was clipped and to clips[ANGLE_CLIPPED] if a
    joint angle's (the first n) was. NaN stays NaN and counts as no clip."""
    n = len(q)
    any_clipped = False
    angle_clipped = False
    for i in range(2 * n):
        value = q[i] if i < n else dq[i - n]
        value = (value - means[i]) / variances[i] / 2.0 + 0.5
        if periodic[i]:
            cube[i] = value - math.floor(value)
            continue
        if value > 1.0 or value < 0.0:
            any_clipped = True
            angle_clipped = angle_clipped or i < n
        # np.clip's result for every value, NaN included
        value = 1.0 if value > 1.0 else value
        cube[i] = 0.0 if value < 0.0 else value
    if any_clipped:
        clips[ANY_CLIPPED] += 1
    if angle_clipped:
        clips[ANGLE_CLIPPED] += 1
