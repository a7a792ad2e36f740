"""The unmodelled load the arm carries (REPRODUCTION.md §5); the OSC never sees it.

- :class:`NoLoad`: nothing.
- :class:`ExtraGravity`: an extra joint torque factor * g(q) each step, g = -qfrc_bias
  (the reference example's "extra gravity"; factor 4 is the paper experiments' choice).
- :class:`PointMass`: a point mass at the end-effector, i.e. the Cartesian force
  mass_kg * gravity [N] on the end-effector body through MuJoCo's ``xfrc_applied``
  (not part of qfrc_bias, so not compensated by the OSC).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from neuroarm.plant.arm import Arm


class Load(Protocol):
    name: str

    def attach(self, arm: Arm) -> None:
        """Set up anything the load keeps on the arm (called after every reset)."""

    def torque(self, arm: Arm) -> np.ndarray | None:
        """Extra joint torque [N m] this step, or None."""


class NoLoad:
    name = "none"

    def attach(self, arm: Arm) -> None:
        return None

    def torque(self, arm: Arm) -> np.ndarray | None:
        return None


class ExtraGravity:
    """u += factor * g(q) at the current state."""

    name = "extra_gravity"

    def __init__(self, factor: float = 4.0) -> None:
        if not factor >= 0:
            raise ValueError(f"ExtraGravity: factor must be >= 0, got {factor}")
        self.factor = float(factor)

    def attach(self, arm: Arm) -> None:
        return None

    def torque(self, arm: Arm) -> np.ndarray:
        return self.factor * arm.gravity()


class PointMass:
    """A mass [kg] hanging at the end-effector point: force mass * gravity there."""

    name = "point_mass"

    def __init__(self, mass_kg: float = 1.0) -> None:
        if not mass_kg >= 0:
            raise ValueError(f"PointMass: mass_kg must be >= 0, got {mass_kg}")
        self.mass_kg = float(mass_kg)

    def attach(self, arm: Arm) -> None:
        arm.data.xfrc_applied[arm.ee_body_id, :3] = self.mass_kg * arm.model.opt.gravity
        arm.data.xfrc_applied[arm.ee_body_id, 3:] = 0.0

    def torque(self, arm: Arm) -> np.ndarray | None:
        return None


LOADS = {"none": NoLoad, "extra_gravity": ExtraGravity, "point_mass": PointMass}


def make_load(name: str, **params: float) -> Load:
    """Build a load by its config name with its parameters."""
    if name not in LOADS:
        raise ValueError(f"load: unknown name {name!r}; allowed: {', '.join(LOADS)}")
    return LOADS[name](**params)
