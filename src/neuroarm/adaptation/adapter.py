"""What the closed loop calls: the network, the joints it drives, its input scaling."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neuroarm.adaptation.dynamics import DynamicsAdaptation
from neuroarm.adaptation.scaling import InputScaling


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
