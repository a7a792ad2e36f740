"""Execute a built run: every scheduled task in turn, each written to the record as it ends.

The loop body is one call per task (:func:`perform`), which returns the task's record.
Around it: the learning rate follows the phase, a diverged task stops the run (or puts
the arm back home, ``divergence.on_divergence=reset``), and the full simulation state
is checkpointed every ``checkpoint.every_tasks`` tasks and at each phase boundary, so a
killed run continues from its last checkpoint (:func:`resume_point`).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from neuroarm.adaptation.activity import NO_NETWORK
from neuroarm.recording import checkpoint, provenance
from neuroarm.recording.build import Run
from neuroarm.recording.checkpoint import Checkpoint
from neuroarm.recording.progress import RunProgress, sweep_place, wants_bar
from neuroarm.recording.recorder import RunRecorder
from neuroarm.recording.records import (
    STATUS_COMPLETE,
    STATUS_DIVERGED,
    TASKS_LOG,
    DamagedRecord,
    TaskRecord,
    read_metadata,
    task_lines,
)
from neuroarm.recording.saturation import saturation_words
from neuroarm.recording.trajectories import TrajectoryRecorder, chosen_tasks
from neuroarm.recording.trajectories import remove_stored as remove_stored_trajectories
from neuroarm.recording.version_lock import lock_line
from neuroarm.task.schedule import ScheduledTask

log = logging.getLogger(__name__)
PROVENANCE_KEYS = ("git_commit", "git_dirty", "source_digest", "versions")


def resume_point(run: Run) -> Checkpoint | None:
    """The checkpoint this run continues from, restored into arm and network; or None."""
    cfg = run.cfg
    if not cfg.checkpoint.resume or cfg.force:
        checkpoint.remove(run.run_dir)
        return None
    saved = checkpoint.load(run.run_dir)
    if saved is None:
        _refuse_a_lost_checkpoint(run)
        return None
    run.loop.arm.set_state_from(saved.arm)
    run.network.set_state(saved.network)
    log.info("resuming %s after task %d of %d", run.run_dir, saved.tasks_done, len(run.tasks))
    return saved


def _refuse_a_lost_checkpoint(run: Run) -> None:
    """Raise :class:`DamagedRecord` if the task log holds a task after which a checkpoint
    was written (every ``checkpoint.every_tasks`` tasks and at phase boundaries) but
    there is none: it was deleted, and starting over would silently drop those tasks. A
    run killed before its first checkpoint starts over, as it must."""
    log_file = run.run_dir / TASKS_LOG
    done = len(task_lines(log_file)) if log_file.exists() else 0
    written = [k for k in range(1, min(done, len(run.tasks)) + 1) if wants_checkpoint(run, k)]
    if written:
        raise DamagedRecord(
            f"{run.run_dir}: {done} finished tasks but no checkpoint (one was written after "
            f"task {written[-1]}); rerun with checkpoint.resume=false to start this run over"
        )


def metadata_at_start(run: Run, resumed: Checkpoint | None) -> dict[str, Any]:
    """The run's metadata, with when it started and the code of every segment so far.

    ``segments`` lists, per start or resume, the first task it computes and the commit,
    dirty flag, source digest and package versions it ran with; the top-level
    ``git_commit``, ``git_dirty``, ``source_digest`` and ``versions`` are the first
    segment's (the code that started the run)."""
    now = datetime.now(UTC).isoformat()
    started = resumed.tasks_done if resumed else 0
    current = provenance.segment(started, now)
    if resumed is None:
        segments = [current]
        first_started = now
    else:
        previous = read_metadata(run.run_dir)
        earlier = previous.get("segments") or [
            {"at": previous.get("started_at"), "first_task": 0, **provenance.last_segment(previous)}
        ]
        segments = [*earlier, current]
        first_started = previous.get("started_at", now)
    identity = {key: segments[0][key] for key in PROVENANCE_KEYS}
    return {**run.metadata, **identity, "started_at": first_started, "segments": segments}


def wants_checkpoint(run: Run, done: int) -> bool:
    """After ``done`` tasks: every checkpoint.every_tasks tasks and at phase boundaries."""
    if done >= len(run.tasks):
        return False
    boundary = run.tasks[done].phase != run.tasks[done - 1].phase
    return boundary or done % run.cfg.checkpoint.every_tasks == 0


def perform(
    run: Run, scheduled: ScheduledTask, trajectories: TrajectoryRecorder | None
) -> TaskRecord:
    """One reach to the scheduled target; stores its trajectory if ``trajectories``."""
    target = run.targets[scheduled.target]
    started = time.perf_counter()
    observe = None
    if trajectories is not None:
        trajectories.start(target)

        def observe(arm: Any) -> None:
            trajectories.observe(arm, run.loop.last_adapt)

    run.network.reset_activity()
    task = run.cfg.task
    reach = run.loop.reach(target, task.max_steps, task.threshold, observe, task.dwell_steps)
    if trajectories is not None:
        trajectories.write(scheduled.phase, scheduled.task, reach.reached)
    activity = run.network.activity()
    columns = NO_NETWORK if activity is None else activity.columns()
    return TaskRecord.of(scheduled, target, reach, time.perf_counter() - started, columns)


def _log_start(run: Run) -> None:
    cfg = run.cfg
    if cfg.adaptation.name == "network":
        term = (
            f"{run.network.n_ensembles} x {cfg.n_neurons} neurons, backend {cfg.adaptation.backend}"
        )
    elif cfg.adaptation.name == "integral":
        gains = cfg.adaptation.integral
        term = f"integral term ki {gains.ki}/s, limit {gains.limit} N m"
    else:
        term = "PD only (no adaptive term)"
    log.info(
        "run%s %s: %d tasks, %s, seed %d, load %s",
        sweep_place(),
        run.run_dir,
        len(run.tasks),
        term,
        cfg.seed,
        cfg.load.name,
    )
    calibration = run.metadata["calibration"]
    if "means" not in calibration:
        return
    log.info(
        "input scaling (%s): means %s, variances %s",
        calibration["mode"],
        np.round(calibration["means"], 3).tolist(),
        np.round(calibration["variances"], 3).tolist(),
    )


class _Clock:
    """Wall time and steps of the whole run, across resumes."""

    def __init__(self, resumed: Checkpoint | None) -> None:
        self.started = time.perf_counter()
        self.earlier_s = resumed.wall_s if resumed else 0.0
        self.steps = resumed.total_steps if resumed else 0

    @property
    def wall_s(self) -> float:
        return self.earlier_s + time.perf_counter() - self.started


# called once a run has finished with ``record.plots``: (run dir, its tasks, its targets)
AfterRun = Callable[[Path, pd.DataFrame, np.ndarray], object]


def execute(run: Run, multirun: bool = False, after_run: AfterRun | None = None) -> Path:
    """Run every scheduled task from the resume point on; return the run directory.
    ``after_run`` (the entry script's run plots) is called on a finished run whose
    config asks for plots."""
    cfg = run.cfg
    resumed = resume_point(run)
    start = resumed.tasks_done if resumed else 0
    config_yaml = OmegaConf.to_yaml(cfg, resolve=True)
    recorder = RunRecorder(run.run_dir, config_yaml, metadata_at_start(run, resumed), start)
    if resumed is None:  # starting over: no earlier run's trajectory outlives it
        remove_stored_trajectories(run.run_dir)
    _log_start(run)
    differs = lock_line(recorder.metadata["segments"][-1]["lock"])
    if differs:
        log.warning(differs)
    chosen = chosen_tasks(run.tasks, cfg.record.trajectories.first, cfg.record.trajectories.last)
    trajectories = TrajectoryRecorder(run.run_dir, run.loop.arm.n_joints) if chosen else None
    progress = RunProgress(len(run.tasks), wants_bar(cfg.progress, multirun), done=start)
    compiled = run.loop.compiled_step
    segments = recorder.metadata["segments"]
    segments[-1]["compile_s"] = compiled.compile() if compiled is not None else 0.0
    recorder.update_metadata(segments=segments)
    clock = _Clock(resumed)  # after the compile: wall_s and ms_per_step time the tasks
    status = STATUS_COMPLETE
    phase = None
    with progress.logging():
        for index in range(start, len(run.tasks)):
            scheduled = run.tasks[index]
            if scheduled.phase != phase:
                phase = scheduled.phase
                run.network.set_learning_rate(run.phase_learning_rates[phase])
                log.info("phase %s (learning rate %g)", phase, run.phase_learning_rates[phase])
            stored = trajectories if (scheduled.phase, scheduled.task) in chosen else None
            record = perform(run, scheduled, stored)
            progress.update(record.phase, record.steps, record.reached)
            clock.steps += record.steps
            recorder.append(record)
            if record.diverged:
                log.warning(
                    "%s task %d diverged at step %d (%s)",
                    record.phase,
                    record.task,
                    record.steps,
                    cfg.divergence.on_divergence,
                )
                if cfg.divergence.on_divergence == "stop":
                    status = STATUS_DIVERGED
                    break
                run.loop.reset_arm()
            if wants_checkpoint(run, index + 1):
                checkpoint.save(run.run_dir, _checkpoint(run, index + 1, clock))
    progress.close()
    _finish(run, recorder, status, clock, after_run)
    return run.run_dir


def _checkpoint(run: Run, tasks_done: int, clock: _Clock) -> Checkpoint:
    return Checkpoint(
        tasks_done=tasks_done,
        total_steps=clock.steps,
        wall_s=clock.wall_s,
        arm=run.loop.arm.get_state(),
        network=run.network.state(),
    )


def _finish(
    run: Run, recorder: RunRecorder, status: str, clock: _Clock, after_run: AfterRun | None
) -> None:
    """Write the final record, drop the checkpoint, log the outcome, call ``after_run``."""
    wall_s = clock.wall_s
    ms_per_step = 1000.0 * wall_s / max(clock.steps, 1)
    warnings = run.loop.arm.warnings()
    simulator = getattr(run.network, "simulator", None)  # the network's, if it is one
    chooser = getattr(simulator, "chooser", None)  # adaptive threads (fused)
    tasks = recorder.finish(
        network_steps_at_threads=None if chooser is None else dict(chooser.steps_at),
        status=status,
        wall_s=wall_s,
        total_steps=clock.steps,
        ms_per_step=ms_per_step,
        finished_at=datetime.now(UTC).isoformat(),
        mujoco_warnings=warnings,
    )
    checkpoint.remove(run.run_dir)
    if warnings:
        log.warning("MuJoCo warnings during the run: %s", warnings)
    log.info(
        "done%s: %d tasks (%s), %.1f%% reached, %d diverged, mean %.1f steps, %.1f s "
        "(%.3f ms/step)%s",
        sweep_place(),
        len(tasks),
        status,
        100.0 * tasks.reached.mean(),
        tasks.diverged.sum(),
        tasks.steps.mean(),
        wall_s,
        ms_per_step,
        saturation_words(recorder.metadata["input_saturation"]),
    )
    run.network.close()
    if run.cfg.record.plots and after_run is not None:
        after_run(run.run_dir, tasks, run.targets)
