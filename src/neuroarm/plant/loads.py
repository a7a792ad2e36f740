"""The unmodelled load the arm carries (docs/explanation/the-paper.md#load); the OSC never sees it.

- :class:`NoLoad`: nothing.
- :class:`ExtraGravity`: an extra joint torque factor * g(q) each step, g = -qfrc_bias
  (the reference example's "extra gravity"; factor 4 is the paper experiments' choice).
- :class:`PointMass`: a point mass at the end-effector, i.e. the Cartesian force
  mass_kg * gravity [N] on the end-effector body through MuJoCo's ``xfrc_applied``
  (not part of qfrc_bias, so not compensated by the OSC).
"""

from __future__ import annotations

from typing import ClassVar, Protocol

import numpy as np

from neuroarm.checks import Param, Rule, check_all, number_at_least, one_of, rules_of
from neuroarm.plant.arm import Arm


class Load(Protocol):
    name: str

    def attach(self, arm: Arm) -> None:
        """Set up anything the load keeps on the arm (called after every reset)."""

    def torque(self, arm: Arm) -> np.ndarray | None:
        """Extra joint torque [N m] this step, or None."""


class NoLoad:
    name = "none"
    RULES: ClassVar[dict[str, Rule]] = {}

    def attach(self, arm: Arm) -> None:
        return None

    def torque(self, arm: Arm) -> np.ndarray | None:
        return None


class ExtraGravity:
    """u += factor * g(q) at the current state."""

    name = "extra_gravity"
    PARAMS: ClassVar[dict[str, Param]] = {
        "factor": Param(4.0, number_at_least(0), "u += factor * g(q); 4: the reference "
                        "example's extra gravity, the paper's experiments' load"),
    }  # fmt: skip
    RULES: ClassVar[dict[str, Rule]] = rules_of(PARAMS)

    def __init__(self, factor: float = PARAMS["factor"].default) -> None:
        check_all("ExtraGravity", self.RULES, factor=factor)
        self.factor = float(factor)

    def attach(self, arm: Arm) -> None:
        return None

    def torque(self, arm: Arm) -> np.ndarray:
        return self.factor * arm.gravity()


class PointMass:
    """A mass [kg] hanging at the end-effector point: force mass * gravity there."""

    name = "point_mass"
    PARAMS: ClassVar[dict[str, Param]] = {
        "mass_kg": Param(1.0, number_at_least(0, "kg"), "the mass hanging at the end-effector "
                         "[kg] (the paper's 'equivalent weight of 1kg')"),
    }  # fmt: skip
    RULES: ClassVar[dict[str, Rule]] = rules_of(PARAMS)

    def __init__(self, mass_kg: float = PARAMS["mass_kg"].default) -> None:
        check_all("PointMass", self.RULES, mass_kg=mass_kg)
        self.mass_kg = float(mass_kg)

    def attach(self, arm: Arm) -> None:
        arm.data.xfrc_applied[arm.ee_body_id, :3] = self.mass_kg * arm.model.opt.gravity
        arm.data.xfrc_applied[arm.ee_body_id, 3:] = 0.0

    def torque(self, arm: Arm) -> np.ndarray | None:
        return None


LOADS = {"none": NoLoad, "extra_gravity": ExtraGravity, "point_mass": PointMass}
LOAD_NAME = one_of(LOADS)


def make_load(name: str, **params: float) -> Load:
    """Build a load by its config name with its parameters."""
    LOAD_NAME.check("load", name)
    return LOADS[name](**params)
