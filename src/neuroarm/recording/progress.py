"""Progress of a run: a tqdm bar in a terminal, one line per finished run elsewhere.

The bar shows the phase, tasks done of all, the mean steps and reach rate of the last
``window`` tasks, and tqdm's ETA. It is off when stdout is not a terminal (CI logs,
files) and in Hydra multiruns, where a summary line per run is logged instead, with the
run's place in its sweep (:func:`sweep_place`).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections import deque

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from tqdm import tqdm
from tqdm.contrib.logging import logging_redirect_tqdm

from neuroarm.config.own_params import OWN

# the number of runs of the sweep this process's run belongs to, set for the sweep's jobs
# by neuroarm.sweep.CheckSweep before Hydra launches them
SWEEP_SIZE = "NEUROARM_SWEEP_SIZE"


def sweep_place() -> str:
    """``" (3 of 8)"`` for the third run of an eight-run sweep (Hydra's job number, from
    0, and :data:`SWEEP_SIZE`), ``" (3)"`` where the size is not known, ``""`` outside a
    sweep."""
    if not HydraConfig.initialized() or HydraConfig.get().mode != RunMode.MULTIRUN:
        return ""
    number = HydraConfig.get().job.num + 1
    size = os.environ.get(SWEEP_SIZE)
    return f" ({number} of {size})" if size else f" ({number})"


def wants_bar(mode: str, multirun: bool) -> bool:
    OWN["progress"].rule.check("progress", mode)
    if mode == "auto":
        return sys.stdout.isatty() and not multirun
    return mode == "bar"


class RunProgress:
    """A bar over a run's tasks (or nothing); ``update`` after every finished task.

    ``done``: tasks finished before this process started (a resumed run).
    """

    def __init__(self, total: int, enabled: bool, window: int = 20, done: int = 0) -> None:
        self._steps: deque[int] = deque(maxlen=window)
        self._reached: deque[bool] = deque(maxlen=window)
        self._bar = (
            tqdm(total=total, initial=done, unit="task", dynamic_ncols=True) if enabled else None
        )

    def update(self, phase: str, steps: int, reached: bool) -> None:
        if self._bar is None:
            return
        self._steps.append(steps)
        self._reached.append(reached)
        n = len(self._steps)
        self._bar.set_description(phase, refresh=False)
        self._bar.set_postfix(
            steps=f"{sum(self._steps) / n:.0f}",
            reached=f"{100 * sum(self._reached) / n:.0f}%",
            refresh=False,
        )
        self._bar.update(1)

    def logging(self) -> contextlib.AbstractContextManager:
        """Route log lines around the bar (through tqdm) while it is shown."""
        return logging_redirect_tqdm() if self._bar is not None else contextlib.nullcontext()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
