"""Checkpoints: the full simulation state of a run after a finished task, on disk.

A checkpoint (``checkpoint.npz`` in the run directory) holds what the rest of a run
depends on and a rebuild from the config does not recreate:

- ``tasks_done``: tasks finished when it was taken (the run continues with the next),
- the arm: MuJoCo's integration state and warning counters (:meth:`Arm.get_state`),
- the network: its simulator's full state, learned weights included
  (:meth:`DynamicsAdaptation.state`),
- bookkeeping: steps simulated and wall time [s] so far.

Everything else is rebuilt from the config and the seed: targets, schedule, input
scaling and the network's construction are deterministic, and nothing draws random
numbers while a run steps, so there is no RNG state to keep. The learning rate follows
the phase of the next task.

A checkpoint is written to a temporary file, flushed to disk and renamed over the old
one, so a kill at any instant leaves either the old or the new checkpoint, whole.
"""

from __future__ import annotations

import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from neuroarm.recording.records import DamagedRecord

CHECKPOINT_FILE = "checkpoint.npz"
_ARM = "arm/"
_NETWORK = "network/"


@dataclass
class Checkpoint:
    tasks_done: int
    total_steps: int
    wall_s: float
    arm: dict[str, np.ndarray]
    network: dict[str, np.ndarray]


def save(run_dir: Path, checkpoint: Checkpoint) -> None:
    """Write ``checkpoint`` into ``run_dir``, replacing the previous one atomically."""
    arrays = {
        "tasks_done": np.int64(checkpoint.tasks_done),
        "total_steps": np.int64(checkpoint.total_steps),
        "wall_s": np.float64(checkpoint.wall_s),
        **{_ARM + key: value for key, value in checkpoint.arm.items()},
        **{_NETWORK + key: value for key, value in checkpoint.network.items()},
    }
    final = Path(run_dir) / CHECKPOINT_FILE
    partial = final.with_name(final.name + ".tmp")
    with open(partial, "wb") as file:
        np.savez(file, **arrays)
        file.flush()
        os.fsync(file.fileno())
    partial.replace(final)


def load(run_dir: Path) -> Checkpoint | None:
    """The run's last checkpoint, or None if it has none.

    Raises :class:`DamagedRecord` (with the remedy) if the file cannot be read as written.
    """
    path = Path(run_dir) / CHECKPOINT_FILE
    if not path.exists():
        return None
    try:
        with np.load(path) as arrays:
            return Checkpoint(
                tasks_done=int(arrays["tasks_done"]),
                total_steps=int(arrays["total_steps"]),
                wall_s=float(arrays["wall_s"]),
                arm=_with_prefix(arrays, _ARM),
                network=_with_prefix(arrays, _NETWORK),
            )
    except (zipfile.BadZipFile, EOFError, KeyError, ValueError, OSError) as error:
        raise DamagedRecord(
            f"{path}: not a readable checkpoint ({type(error).__name__}); rerun with "
            "checkpoint.resume=false to start this run over"
        ) from None


def remove(run_dir: Path) -> None:
    for name in (CHECKPOINT_FILE, CHECKPOINT_FILE + ".tmp"):
        (Path(run_dir) / name).unlink(missing_ok=True)


def _with_prefix(arrays: np.lib.npyio.NpzFile, prefix: str) -> dict[str, np.ndarray]:
    return {key.removeprefix(prefix): arrays[key] for key in arrays.files if key.startswith(prefix)}
