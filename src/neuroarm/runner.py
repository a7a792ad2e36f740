"""One run of the paper's protocol from a composed config: set up, reach, record.

Everything that can be wrong with a config is found in :func:`prepare` before the first
simulation step and raised as one :class:`ConfigError` line. :func:`execute` then runs
the training and test phases and writes the run record task by task.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numba
import numpy as np
from omegaconf import DictConfig, OmegaConf

from neuroarm.adaptation import BACKENDS, DynamicsAdaptation, InterceptTriangle
from neuroarm.arm import Arm
from neuroarm.calibration import calibrate_scaling
from neuroarm.config_hash import NOT_HASHED
from neuroarm.control import OSC
from neuroarm.loads import LOADS, NoLoad, make_load
from neuroarm.loop import Adapter, ClosedLoop
from neuroarm.progress import PROGRESS_MODES, RunProgress, wants_bar
from neuroarm.results import (
    CONFIG_FILE,
    STATUS_COMPLETE,
    RunRecorder,
    TaskRecord,
    git_commit,
    package_versions,
    read_metadata,
)
from neuroarm.run_plots import write_run_plots
from neuroarm.scaling import InputScaling
from neuroarm.task import TEST, TRAIN, ScheduledTask, TargetRegion, sample_targets, schedule
from neuroarm.trajectories import TrajectoryRecorder, chosen_tasks
from neuroarm.trajectories import load as load_trajectories

log = logging.getLogger(__name__)

MAX_THREADS = numba.config.NUMBA_NUM_THREADS
SCALING_MODES = ("calibrate", "fixed")
CALIBRATION_LOADS = ("none", "run")


class ConfigError(ValueError):
    """A config value that cannot run; the message is one line naming key, value, rule."""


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
    stored = OmegaConf.load(run_dir / CONFIG_FILE)
    ours = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    for key in NOT_HASHED:
        stored.pop(key, None)
        ours.pop(key, None)
    if stored != ours:
        if cfg.force:
            return None
        raise ConfigError(
            f"run_name: {run_dir} holds a run of a different config; "
            "choose another run_name or results_root, or set force=true to replace it"
        )
    complete = read_metadata(run_dir).get("status") == STATUS_COMPLETE
    return run_dir if complete and not cfg.force else None


def _require(ok: bool, key: str, value: Any, rule: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value!r} is not allowed: {rule}")


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def validate(cfg: DictConfig) -> None:
    """Check every value that does not need the arm model; raise one ConfigError line."""
    _require(
        _is_int(cfg.n_neurons) and cfg.n_neurons >= 1, "n_neurons", cfg.n_neurons, "an integer >= 1"
    )
    _require(
        _is_number(cfg.learning_rate) and cfg.learning_rate >= 0,
        "learning_rate",
        cfg.learning_rate,
        "a number >= 0",
    )
    _require(
        _is_int(cfg.n_targets) and cfg.n_targets >= 1, "n_targets", cfg.n_targets, "an integer >= 1"
    )
    _require(_is_int(cfg.seed) and cfg.seed >= 0, "seed", cfg.seed, "an integer >= 0")
    a = cfg.adaptation
    _require(
        _is_int(a.n_ensembles) and a.n_ensembles >= 1,
        "adaptation.n_ensembles",
        a.n_ensembles,
        "an integer >= 1",
    )
    _require(a.backend in BACKENDS, "adaptation.backend", a.backend, f"one of {BACKENDS}")
    _require(
        a.threads is None or (_is_int(a.threads) and 1 <= a.threads <= MAX_THREADS),
        "adaptation.threads",
        a.threads,
        f"null (all cores) or an integer from 1 to {MAX_THREADS}",
    )
    _require(
        a.radius is None or (_is_number(a.radius) and a.radius > 0),
        "adaptation.radius",
        a.radius,
        "null (sqrt of the dimensions) or a number > 0",
    )
    for key in ("tau_input", "tau_output", "tau_training", "pes_pre_synapse", "tau_rc"):
        _require(_is_number(a[key]) and a[key] > 0, f"adaptation.{key}", a[key], "seconds > 0")
    _require(
        _is_number(a.tau_ref) and a.tau_ref >= 0, "adaptation.tau_ref", a.tau_ref, "seconds >= 0"
    )
    t = cfg.task
    for key in ("train_cycles", "n_test_tasks"):
        _require(_is_int(t[key]) and t[key] >= 0, f"task.{key}", t[key], "an integer >= 0")
    _require(isinstance(t.train_phase, bool), "task.train_phase", t.train_phase, "true or false")
    _require(
        training_cycles(cfg) + t.n_test_tasks > 0,
        "task.n_test_tasks",
        t.n_test_tasks,
        "a run needs tasks: no training cycles and task.n_test_tasks is 0",
    )
    _require(
        t.n_test_tasks == 0 or cfg.n_targets >= 2,
        "n_targets",
        cfg.n_targets,
        "a test phase needs >= 2 targets (a test task never repeats the current one)",
    )
    _require(
        _is_int(t.max_steps) and t.max_steps >= 1, "task.max_steps", t.max_steps, "an integer >= 1"
    )
    _require(
        _is_number(t.threshold) and t.threshold > 0, "task.threshold", t.threshold, "metres > 0"
    )
    for key in ("train_learning_rate", "test_learning_rate"):
        _require(_is_number(t[key]) and t[key] >= 0, f"task.{key}", t[key], "a number >= 0")
    _require(cfg.load.name in LOADS, "load", cfg.load.name, f"one of {tuple(LOADS)}")
    c = cfg.controller
    _require(_is_number(c.kp) and c.kp > 0, "controller.kp", c.kp, "a number > 0")
    _require(
        c.kv is None or (_is_number(c.kv) and c.kv > 0),
        "controller.kv",
        c.kv,
        "null (sqrt(2 kp)) or a number > 0",
    )
    _require(_is_number(c.vmax) and c.vmax > 0, "controller.vmax", c.vmax, "m/s > 0")
    _require(
        _is_number(c.null_kd) and c.null_kd >= 0, "controller.null_kd", c.null_kd, "a number >= 0"
    )
    _require(cfg.progress in PROGRESS_MODES, "progress", cfg.progress, f"one of {PROGRESS_MODES}")
    for key in ("first", "last"):
        value = cfg.record.trajectories[key]
        _require(
            _is_int(value) and value >= 0,
            f"record.trajectories.{key}",
            value,
            "an integer >= 0 (tasks per phase)",
        )
    s = cfg.arm.input_scaling
    _require(s.mode in SCALING_MODES, "arm.input_scaling.mode", s.mode, f"one of {SCALING_MODES}")
    _require(
        s.calibration_load in CALIBRATION_LOADS,
        "arm.input_scaling.calibration_load",
        s.calibration_load,
        f"one of {CALIBRATION_LOADS}",
    )


def _validate_against_arm(cfg: DictConfig, arm: Arm) -> np.ndarray:
    joints = list(cfg.arm.adapted_joints)
    _require(
        len(joints) >= 1
        and len(set(joints)) == len(joints)
        and all(_is_int(j) and 0 <= j < arm.n_joints for j in joints),
        "arm.adapted_joints",
        joints,
        f"distinct joint indices in 0..{arm.n_joints - 1}",
    )
    perturbed = list(cfg.arm.targets.perturbed_joints)
    _require(
        all(_is_int(j) and 0 <= j < arm.n_joints for j in perturbed),
        "arm.targets.perturbed_joints",
        perturbed,
        f"joint indices in 0..{arm.n_joints - 1}",
    )
    s = cfg.arm.input_scaling
    if s.mode == "fixed":
        for key in ("means", "variances"):
            values = None if s[key] is None else list(s[key])
            _require(
                values is not None and len(values) == 2 * len(joints),
                f"arm.input_scaling.{key}",
                values,
                f"{2 * len(joints)} numbers ([q..., dq...] of the adapted joints) with mode=fixed",
            )
        _require(
            all(v > 0 for v in s.variances),
            "arm.input_scaling.variances",
            list(s.variances),
            "all > 0",
        )
    return np.array(joints, dtype=int)


def training_cycles(cfg: DictConfig) -> int:
    """Training cycles the run does: 0 when the training phase is off (Fig 5 C)."""
    return int(cfg.task.train_cycles) if cfg.task.train_phase else 0


def _phase_learning_rates(cfg: DictConfig) -> dict[str, float]:
    return {TRAIN: float(cfg.task.train_learning_rate), TEST: float(cfg.task.test_learning_rate)}


def prepare(cfg: DictConfig) -> PreparedRun:
    """Validate, then build arm, targets, scaling, network and schedule. No run yet."""
    validate(cfg)
    try:
        return _prepare_checked(cfg)
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(str(error)) from error


def _prepare_checked(cfg: DictConfig) -> PreparedRun:
    arm = Arm.load(cfg.arm.model, cfg.arm.ee_body, cfg.arm.home_keyframe)
    joints = _validate_against_arm(cfg, arm)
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
    numba.set_num_threads(MAX_THREADS if a.threads is None else a.threads)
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
    loop = ClosedLoop(arm, make_osc(arm), load, Adapter(network, joints, scaling))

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


def execute(run: PreparedRun, multirun: bool = False) -> Path:
    """Run every scheduled task, writing each to the run record as it finishes."""
    cfg = run.cfg
    recorder = RunRecorder(
        run.run_dir,
        OmegaConf.to_yaml(cfg, resolve=True),
        {**run.metadata, "started_at": datetime.now(UTC).isoformat()},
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
    progress = RunProgress(len(run.tasks), wants_bar(cfg.progress, multirun))
    started = time.perf_counter()
    total_steps = 0
    phase = None
    with progress.logging():
        for scheduled in run.tasks:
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
                    final_error=reach.final_error,
                    wall_s=time.perf_counter() - task_started,
                )
            )
    progress.close()
    wall_s = time.perf_counter() - started
    ms_per_step = 1000.0 * wall_s / max(total_steps, 1)
    warnings = run.loop.arm.warnings()
    tasks = recorder.finish(
        wall_s=wall_s,
        total_steps=total_steps,
        ms_per_step=ms_per_step,
        finished_at=datetime.now(UTC).isoformat(),
        mujoco_warnings=warnings,
    )
    if warnings:
        log.warning("MuJoCo warnings during the run: %s", warnings)
    log.info(
        "done: %d tasks, %.1f%% reached, mean %.1f steps, %.1f s (%.3f ms/step)",
        len(tasks),
        100.0 * tasks.reached.mean(),
        tasks.steps.mean(),
        wall_s,
        ms_per_step,
    )
    run.network.close()
    if cfg.record.plots:
        write_run_plots(run.run_dir, tasks, load_trajectories(run.run_dir), run.targets)
    return run.run_dir


def run(cfg: DictConfig, multirun: bool = False) -> Path:
    """Run ``cfg`` unless a complete record of it exists; return its run directory.

    ``multirun``: one of several runs of a sweep (no progress bar, a line per run).
    """
    validate(cfg)
    done = completed_record(cfg)
    if done is not None:
        log.info("%s already holds a complete run of this config (force=true reruns it)", done)
        return done
    return execute(prepare(cfg), multirun)
