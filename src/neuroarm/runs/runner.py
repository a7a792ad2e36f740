"""One run of the paper's protocol from a composed config: set up, reach, record.

Everything that can be wrong with a config is found in :func:`prepare` before the first
simulation step and raised as one :class:`ConfigError` line. :func:`execute` then runs
the training and test phases, writes the run record task by task and checkpoints the
simulation state, so that a killed run continues where its last checkpoint left it.
"""

from __future__ import annotations

import logging
import os
import platform
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numba
import numpy as np
from omegaconf import DictConfig, OmegaConf

from neuroarm.adaptation import DynamicsAdaptation, InterceptTriangle
from neuroarm.adaptation.scaling import InputScaling
from neuroarm.config.digest import run_defining
from neuroarm.config.validation import (
    MAX_THREADS,
    ConfigError,
    checked_arm,
    training_cycles,
    validate,
)
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import NoLoad, make_load
from neuroarm.runs import checkpoint
from neuroarm.runs.checkpoint import Checkpoint
from neuroarm.runs.progress import RunProgress, wants_bar
from neuroarm.runs.records import (
    CONFIG_FILE,
    FINAL_STATUSES,
    STATUS_COMPLETE,
    STATUS_DIVERGED,
    RunRecorder,
    TaskRecord,
    git_commit,
    package_versions,
    read_metadata,
    run_lock,
)
from neuroarm.runs.trajectories import TrajectoryRecorder, chosen_tasks
from neuroarm.runs.trajectories import load as load_trajectories
from neuroarm.task.calibration import calibrate_scaling
from neuroarm.task.loop import Adapter, ClosedLoop
from neuroarm.task.targets import TEST, TRAIN, ScheduledTask, TargetRegion, sample_targets, schedule
from neuroarm.viz.run_plots import write_run_plots

log = logging.getLogger(__name__)


@dataclass
class PreparedRun:
    """Everything a run needs, built and checked, before its first simulation step."""

    cfg: DictConfig
    run_dir: Path
    loop: ClosedLoop
    network: DynamicsAdaptation
    targets: np.ndarray
    tasks: list[ScheduledTask]
    phase_learning_rates: dict[str, float]
    metadata: dict[str, Any]


def run_dir_of(cfg: DictConfig) -> Path:
    return Path(cfg.results_root) / cfg.experiment_name / cfg.run_name


def completed_record(cfg: DictConfig) -> Path | None:
    """The run directory if it already holds a complete record of exactly this config.

    Raises ConfigError if the directory holds a record of a different config, so two
    configs that share a run name never overwrite each other silently.
    """
    run_dir = run_dir_of(cfg)
    if not (run_dir / CONFIG_FILE).exists():
        return None
    if run_defining(OmegaConf.load(run_dir / CONFIG_FILE)) != run_defining(cfg):
        if cfg.force:
            return None
        raise ConfigError(
            f"run_name: {run_dir} holds a run of a different config; "
            "choose another run_name or results_root, or set force=true to replace it"
        )
    finished = read_metadata(run_dir).get("status") in FINAL_STATUSES
    return run_dir if finished and not cfg.force else None


def _phase_learning_rates(cfg: DictConfig) -> dict[str, float]:
    return {TRAIN: float(cfg.task.train_learning_rate), TEST: float(cfg.task.test_learning_rate)}


def numba_threads(threads: int | None) -> int:
    """Threads of the fused kernel: ``threads``, or every core this process may use.

    "May use" is the CPU affinity (what SLURM allocated the job) capped by numba's
    thread limit, which joblib's workers set to their share of the cores.
    """
    if threads is not None:
        return threads
    return min(len(os.sched_getaffinity(0)), MAX_THREADS)


def prepare(cfg: DictConfig) -> PreparedRun:
    """Validate, then build arm, targets, scaling, network and schedule. No run yet."""
    arm, joints = checked_arm(cfg)
    try:
        return _prepare_checked(cfg, arm, joints)
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(str(error)) from error


def _prepare_checked(cfg: DictConfig, arm: Arm, joints: np.ndarray) -> PreparedRun:
    if cfg.guards.torque_limits:
        arm.limit_torques(np.array(cfg.arm.torque_limits))
    target_seed, schedule_seed = np.random.SeedSequence(cfg.seed).spawn(2)
    region_cfg = OmegaConf.to_container(cfg.arm.targets, resolve=True)
    region = TargetRegion(
        **{**region_cfg, "perturbed_joints": tuple(region_cfg["perturbed_joints"])}
    )
    try:
        targets = sample_targets(arm, cfg.n_targets, region, np.random.default_rng(target_seed))
    except RuntimeError as error:
        raise ConfigError(str(error)) from error
    tasks = schedule(
        cfg.n_targets,
        training_cycles(cfg),
        cfg.task.n_test_tasks,
        np.random.default_rng(schedule_seed),
    )

    load_params = {k: v for k, v in cfg.load.items() if k != "name"}
    load = make_load(cfg.load.name, **load_params)
    controller = OmegaConf.to_container(cfg.controller, resolve=True)

    def make_osc(for_arm: Arm) -> OSC:
        return OSC(for_arm, **controller)

    scaling_cfg = cfg.arm.input_scaling
    calibration: dict[str, Any] = {"mode": scaling_cfg.mode}
    if scaling_cfg.mode == "fixed":
        scaling = InputScaling(np.array(scaling_cfg.means), np.array(scaling_cfg.variances))
    else:
        started = time.perf_counter()
        calibration_load = load if scaling_cfg.calibration_load == "run" else NoLoad()
        scaling, n_states = calibrate_scaling(
            arm,
            make_osc,
            calibration_load,
            targets,
            joints,
            cycles=scaling_cfg.calibration_cycles,
            max_steps=cfg.task.max_steps,
            threshold=cfg.task.threshold,
            n_std=scaling_cfg.n_std,
            min_variance=scaling_cfg.min_variance,
        )
        calibration.update(n_states=n_states, wall_s=time.perf_counter() - started)
    calibration.update(scaling.as_dict())

    phase_rates = _phase_learning_rates(cfg)
    used_phases = {task.phase for task in tasks}
    built_rate = max(rate for phase, rate in phase_rates.items() if phase in used_phases)
    a = cfg.adaptation
    numba.set_num_threads(numba_threads(a.threads))
    started = time.perf_counter()
    network = DynamicsAdaptation(
        n_input=2 * len(joints),
        n_output=len(joints),
        n_neurons=cfg.n_neurons,
        n_ensembles=a.n_ensembles,
        learning_rate=built_rate,
        seed=cfg.seed,
        dt=arm.dt,
        radius=a.radius,
        intercept_triangle=InterceptTriangle(**a.intercepts),
        tau_input=a.tau_input,
        tau_output=a.tau_output,
        tau_training=a.tau_training,
        pes_pre_synapse=a.pes_pre_synapse,
        tau_rc=a.tau_rc,
        tau_ref=a.tau_ref,
        backend=a.backend,
    )
    build_s = time.perf_counter() - started
    loop = ClosedLoop(
        arm,
        make_osc(arm),
        load,
        Adapter(network, joints, scaling),
        max_joint_speed=cfg.divergence.max_joint_speed,
        training_signal_clip=cfg.guards.training_signal_clip,
    )

    metadata = {
        "experiment_name": cfg.experiment_name,
        "profile": cfg.profile,
        "run_name": cfg.run_name,
        "seed": cfg.seed,
        "arm": cfg.arm.name,
        "load": cfg.load.name,
        "task_name": cfg.task.name,
        "backend": a.backend,
        "threads": numba.get_num_threads(),
        "host": platform.node(),
        "pid": os.getpid(),
        "n_neurons": cfg.n_neurons,
        "n_ensembles": a.n_ensembles,
        "learning_rate": cfg.learning_rate,
        "train_learning_rate": phase_rates[TRAIN],
        "test_learning_rate": phase_rates[TEST],
        "built_learning_rate": built_rate,
        "n_targets": cfg.n_targets,
        "targets_xyz": targets.tolist(),
        "radius": network.radius,
        "calibration": calibration,
        "network_build_s": build_s,
        "versions": package_versions(),
        "git_commit": git_commit(Path(__file__).parent),
    }
    return PreparedRun(cfg, run_dir_of(cfg), loop, network, targets, tasks, phase_rates, metadata)


def _resume_point(run: PreparedRun) -> Checkpoint | None:
    """The checkpoint this run continues from, restored into arm and network; or None."""
    cfg = run.cfg
    if not cfg.checkpoint.resume or cfg.force:
        checkpoint.remove(run.run_dir)
        return None
    saved = checkpoint.load(run.run_dir)
    if saved is None:
        return None
    run.loop.arm.set_state_from(saved.arm)
    run.network.set_state(saved.network)
    log.info("resuming %s after task %d of %d", run.run_dir, saved.tasks_done, len(run.tasks))
    return saved


def _metadata_at_start(run: PreparedRun, resumed: Checkpoint | None) -> dict[str, Any]:
    now = datetime.now(UTC).isoformat()
    if resumed is None:
        return {**run.metadata, "started_at": now, "resumed": []}
    previous = read_metadata(run.run_dir)
    resume = {"at": now, "after_task": resumed.tasks_done, "git_commit": run.metadata["git_commit"]}
    resumes = [*previous.get("resumed", []), resume]
    return {**run.metadata, "started_at": previous.get("started_at", now), "resumed": resumes}


def _wants_checkpoint(run: PreparedRun, done: int) -> bool:
    """After ``done`` tasks: every checkpoint.every_tasks tasks and at phase boundaries."""
    if done >= len(run.tasks):
        return False
    boundary = run.tasks[done].phase != run.tasks[done - 1].phase
    return boundary or done % run.cfg.checkpoint.every_tasks == 0


def execute(run: PreparedRun, multirun: bool = False) -> Path:
    """Run every scheduled task, writing each to the run record as it finishes.

    Continues from the run directory's checkpoint if there is one (and
    ``checkpoint.resume``); stops at a diverged task if ``divergence.on_divergence`` is
    ``stop``, else puts the arm back home and goes on.
    """
    cfg = run.cfg
    resumed = _resume_point(run)
    start = resumed.tasks_done if resumed else 0
    recorder = RunRecorder(
        run.run_dir,
        OmegaConf.to_yaml(cfg, resolve=True),
        _metadata_at_start(run, resumed),
        keep_tasks=start,
    )
    log.info(
        "run %s: %d tasks, %s x %d neurons, seed %d, backend %s, load %s",
        run.run_dir,
        len(run.tasks),
        run.network.n_ensembles,
        cfg.n_neurons,
        cfg.seed,
        cfg.adaptation.backend,
        cfg.load.name,
    )
    calibration = run.metadata["calibration"]
    log.info(
        "input scaling (%s): means %s, variances %s",
        calibration["mode"],
        np.round(calibration["means"], 3).tolist(),
        np.round(calibration["variances"], 3).tolist(),
    )
    chosen = chosen_tasks(run.tasks, cfg.record.trajectories.first, cfg.record.trajectories.last)
    trajectories = TrajectoryRecorder(run.run_dir, run.loop.arm.n_joints) if chosen else None
    progress = RunProgress(len(run.tasks), wants_bar(cfg.progress, multirun), done=start)
    started = time.perf_counter()
    earlier_wall_s = resumed.wall_s if resumed else 0.0
    total_steps = resumed.total_steps if resumed else 0
    status = STATUS_COMPLETE
    phase = None
    with progress.logging():
        for index in range(start, len(run.tasks)):
            scheduled = run.tasks[index]
            if scheduled.phase != phase:
                phase = scheduled.phase
                run.network.set_learning_rate(run.phase_learning_rates[phase])
                log.info("phase %s (learning rate %g)", phase, run.phase_learning_rates[phase])
            target = run.targets[scheduled.target]
            task_started = time.perf_counter()
            observe = None
            if trajectories is not None and (scheduled.phase, scheduled.task) in chosen:
                trajectories.start(target)

                def observe(arm: Arm, recorder: TrajectoryRecorder = trajectories) -> None:
                    recorder.observe(arm, run.loop.last_adapt)

            reach = run.loop.reach(target, cfg.task.max_steps, cfg.task.threshold, observe)
            if observe is not None:
                trajectories.write(scheduled.phase, scheduled.task, reach.reached)
            progress.update(scheduled.phase, reach.steps, reach.reached)
            total_steps += reach.steps
            recorder.append(
                TaskRecord(
                    phase=scheduled.phase,
                    task=scheduled.task,
                    cycle=scheduled.cycle,
                    target=scheduled.target,
                    target_xyz=target.tolist(),
                    steps=reach.steps,
                    reached=reach.reached,
                    diverged=reach.diverged,
                    final_error=reach.final_error,
                    wall_s=time.perf_counter() - task_started,
                )
            )
            if reach.diverged:
                log.warning(
                    "%s task %d diverged at step %d (%s)",
                    scheduled.phase,
                    scheduled.task,
                    reach.steps,
                    cfg.divergence.on_divergence,
                )
                if cfg.divergence.on_divergence == "stop":
                    status = STATUS_DIVERGED
                    break
                run.loop.reset_arm()
            if _wants_checkpoint(run, index + 1):
                checkpoint.save(
                    run.run_dir,
                    Checkpoint(
                        tasks_done=index + 1,
                        total_steps=total_steps,
                        wall_s=earlier_wall_s + time.perf_counter() - started,
                        arm=run.loop.arm.get_state(),
                        network=run.network.state(),
                    ),
                )
    progress.close()
    wall_s = earlier_wall_s + time.perf_counter() - started
    ms_per_step = 1000.0 * wall_s / max(total_steps, 1)
    warnings = run.loop.arm.warnings()
    tasks = recorder.finish(
        status=status,
        wall_s=wall_s,
        total_steps=total_steps,
        ms_per_step=ms_per_step,
        finished_at=datetime.now(UTC).isoformat(),
        mujoco_warnings=warnings,
    )
    checkpoint.remove(run.run_dir)
    if warnings:
        log.warning("MuJoCo warnings during the run: %s", warnings)
    log.info(
        "done: %d tasks (%s), %.1f%% reached, %d diverged, mean %.1f steps, %.1f s (%.3f ms/step)",
        len(tasks),
        status,
        100.0 * tasks.reached.mean(),
        tasks.diverged.sum(),
        tasks.steps.mean(),
        wall_s,
        ms_per_step,
    )
    run.network.close()
    if cfg.record.plots:
        write_run_plots(run.run_dir, tasks, load_trajectories(run.run_dir), run.targets)
    return run.run_dir


def run(cfg: DictConfig, multirun: bool = False) -> Path:
    """Run ``cfg`` unless a finished record of it exists; return its run directory.

    An unfinished record (a killed run) is continued from its last checkpoint. Raises
    :class:`RunInProgress` if another process is running the same run.
    ``multirun``: one of several runs of a sweep (no progress bar, a line per run).
    """
    validate(cfg)
    with run_lock(run_dir_of(cfg)):
        done = completed_record(cfg)
        if done is not None:
            log.info("%s already holds a finished run of this config (force=true reruns it)", done)
            return done
        return execute(prepare(cfg), multirun)
