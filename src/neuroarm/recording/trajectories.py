"""Per-step trajectories of a chosen subset of tasks, stored beside tasks.parquet.

For the first and last N tasks of each phase (``record.trajectories.first/last``) every
step's joint angles q [rad], end-effector position and target [m], distance [m] and
adaptive torque norm |u_adapt| [N m] go to ``trajectories/<phase>_<task>.parquet``
(float32, one file per task, written when the task ends, so a crash keeps those
already written). ``reproduce/render.py`` replays the joint angles.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from neuroarm.plant.arm import Arm
from neuroarm.recording.atomic_files import write_parquet
from neuroarm.task.schedule import ScheduledTask

DIRECTORY = "trajectories"


def chosen_tasks(tasks: list[ScheduledTask], first: int, last: int) -> set[tuple[str, int]]:
    """(phase, task) of the first ``first`` and last ``last`` tasks of each phase."""
    chosen: set[tuple[str, int]] = set()
    for phase in dict.fromkeys(t.phase for t in tasks):
        indices = [t.task for t in tasks if t.phase == phase]
        chosen.update((phase, i) for i in indices[: max(first, 0)])
        chosen.update((phase, i) for i in indices[len(indices) - max(last, 0) :])
    return chosen


def remove_stored(run_dir: Path) -> None:
    """Delete the trajectories an earlier run of this directory stored (a run that
    starts over, ``force=true`` or ``checkpoint.resume=false``, writes its own)."""
    directory = Path(run_dir) / DIRECTORY
    if directory.is_dir():
        for path in directory.glob("*.parquet"):
            path.unlink()


class TrajectoryRecorder:
    """Collects one task's steps (``observe`` after each step), then writes them."""

    def __init__(self, run_dir: Path, joints: int) -> None:
        self.directory = Path(run_dir) / DIRECTORY
        self.directory.mkdir(parents=True, exist_ok=True)
        self.joints = joints
        self._rows: list[np.ndarray] = []
        self._target = np.zeros(3)

    def start(self, target: np.ndarray) -> None:
        self._rows = []
        self._target = np.asarray(target, float)

    def observe(self, arm: Arm, adapt_torque: np.ndarray | None) -> None:
        ee = arm.data.xpos[arm.ee_body_id]
        adapt = 0.0 if adapt_torque is None else float(np.linalg.norm(adapt_torque))
        distance = float(np.linalg.norm(ee - self._target))
        self._rows.append(np.concatenate([arm.data.qpos, ee, self._target, [distance, adapt]]))

    def write(self, phase: str, task: int, reached: bool) -> Path:
        names = [f"q{j}" for j in range(self.joints)]
        names += ["ee_x", "ee_y", "ee_z", "target_x", "target_y", "target_z"]
        names += ["distance", "adapt_torque_norm"]
        frame = pd.DataFrame(np.array(self._rows, dtype=np.float32), columns=names)
        frame.insert(0, "step", np.arange(1, len(frame) + 1, dtype=np.int32))
        path = self.directory / f"{phase}_{task:05d}.parquet"
        write_parquet(frame.assign(reached=reached), path)
        return path


def load(run_dir: Path) -> dict[tuple[str, int], pd.DataFrame]:
    """Every stored trajectory of a run, by (phase, task)."""
    stored = {}
    for path in sorted((Path(run_dir) / DIRECTORY).glob("*.parquet")):
        phase, task = path.stem.rsplit("_", 1)
        stored[(phase, int(task))] = pd.read_parquet(path)
    return stored
