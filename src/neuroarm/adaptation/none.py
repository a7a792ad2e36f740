"""``adaptation=none``: no adaptive term at all, the OSC's PD control alone.

Not the same as a network at learning rate 0, which still runs and adds its output
(zero only because its decoders start at zero). This object stands where the network
would, so the run's phases, checkpoints and records need no special case.
"""

from __future__ import annotations

import numpy as np


class NoAdaptiveTerm:
    """Adds nothing, learns nothing, counts nothing."""

    def set_learning_rate(self, learning_rate: float) -> None:
        return None

    def activity(self) -> None:
        return None

    def reset_activity(self) -> None:
        return None

    def state(self) -> dict[str, np.ndarray]:
        return {}

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        return None

    def close(self) -> None:
        return None
