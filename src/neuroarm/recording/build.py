"""Build a run from its config: one small factory per config group, then the whole run.

:func:`build` checks the config, then makes, in this order, the arm, the targets and
schedule (from the run's seed), the load, the controller, the input scaling (from the
joints' ranges, fitted by a PD-only visit of the targets, or fixed), the network and
the closed loop. Any rule a value breaks is raised as one :class:`ConfigError` line
before the first step.
Nothing here draws random numbers after it returns, so a rebuilt run is the same run.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numba
import numpy as np
from omegaconf import DictConfig, OmegaConf

from neuroarm.adaptation import DynamicsAdaptation, InterceptTriangle
from neuroarm.adaptation.adapter import Adapter
from neuroarm.adaptation.integral import IntegralTerm
from neuroarm.adaptation.none import NoAdaptiveTerm
from neuroarm.adaptation.scaling import InputScaling, joint_range_scaling
from neuroarm.config.arm_checks import CheckedRun, checked_arm, seed_streams
from neuroarm.config.digest import outcome_digest
from neuroarm.config.own_params import MAX_THREADS
from neuroarm.config.validation import ConfigError, training_cycles
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import Load, NoLoad, make_load
from neuroarm.task.calibration import calibrate_scaling
from neuroarm.task.loop import ClosedLoop
from neuroarm.task.schedule import TEST, TRAIN, ScheduledTask, schedule

AdaptiveTerm = DynamicsAdaptation | IntegralTerm | NoAdaptiveTerm
# what a builder of the integral branch returns: the term, the loop's adapter for it, the
# input scaling's record (only the network has an input to scale), the build time [s]
BuiltTerm = tuple[AdaptiveTerm, Adapter | None, dict[str, Any], float]
TermBuilder = Callable[[DictConfig, Arm, Load, np.ndarray, np.ndarray, float], BuiltTerm]


@dataclass
class Run:
    """Everything a run needs, built and checked, before its first simulation step."""

    cfg: DictConfig
    run_dir: Path
    loop: ClosedLoop
    network: AdaptiveTerm  # adaptation.name
    targets: np.ndarray
    tasks: list[ScheduledTask]
    phase_learning_rates: dict[str, float]
    metadata: dict[str, Any]


def run_dir_of(cfg: DictConfig) -> Path:
    return Path(cfg.results_root) / cfg.experiment_name / cfg.run_name


def numba_threads(threads: int | None) -> int:
    """Threads of the fused kernel: ``threads``, or every core this process may use.

    "May use" is the CPU affinity (what SLURM allocated the job) capped by numba's
    thread limit, which joblib's workers set to their share of the cores.
    """
    if threads is not None:
        return threads
    return min(len(os.sched_getaffinity(0)), MAX_THREADS)


def schedule_of(cfg: DictConfig, rng: np.random.Generator) -> list[ScheduledTask]:
    task = cfg.task
    return schedule(
        cfg.n_targets, training_cycles(cfg), task.n_test_tasks, rng,
        train_order=task.train_order, test_targets=task.test_targets,
    )  # fmt: skip


def load_of(cfg: DictConfig) -> Load:
    return make_load(cfg.load.name, **{k: v for k, v in cfg.load.items() if k != "name"})


def controller_factory(cfg: DictConfig) -> Callable[[Arm], OSC]:
    gains = OmegaConf.to_container(cfg.controller, resolve=True)
    return lambda arm: OSC(arm, **gains)


def scaling_of(
    cfg: DictConfig, arm: Arm, load: Load, targets: np.ndarray, joints: np.ndarray
) -> tuple[InputScaling, dict[str, Any]]:
    """The network's input scaling and what to record of it (fitted or fixed)."""
    s = cfg.arm.input_scaling
    input_map = cfg.adaptation.input_map
    record: dict[str, Any] = {"mode": s.mode}
    if s.mode == "joint_range":
        scaling = joint_range_scaling(
            arm.home_q[joints], arm.joint_limits[joints], np.array(s.velocity_bounds),
            input_map, s.range_margin,
        )  # fmt: skip
    elif s.mode == "fixed":
        scaling = InputScaling(np.array(s.means), np.array(s.variances), input_map)
    else:
        started = time.perf_counter()
        scaling, n_states = calibrate_scaling(
            arm,
            controller_factory(cfg),
            load if s.calibration_load == "run" else NoLoad(),
            targets,
            joints,
            cycles=s.calibration_cycles,
            max_steps=cfg.task.max_steps,
            threshold=cfg.task.threshold,
            n_std=s.n_std,
            min_variance=s.min_variance,
            input_map=input_map,
        )
        record.update(n_states=n_states, wall_s=time.perf_counter() - started)
    return scaling, {**record, **scaling.as_dict()}


def phase_learning_rates(cfg: DictConfig) -> dict[str, float]:
    return {TRAIN: float(cfg.task.train_learning_rate), TEST: float(cfg.task.test_learning_rate)}


def built_learning_rate(rates: dict[str, float], tasks: list[ScheduledTask]) -> float:
    """The rate the network is built with: the largest any phase of the run uses."""
    used = {task.phase for task in tasks}
    return max(rate for phase, rate in rates.items() if phase in used)


def network_of(cfg: DictConfig, n_joints: int, dt: float, learning_rate: float):
    a = cfg.adaptation
    numba.set_num_threads(numba_threads(a.threads))
    return DynamicsAdaptation(
        n_input=2 * n_joints,
        n_output=n_joints,
        n_neurons=cfg.n_neurons,
        n_ensembles=a.n_ensembles,
        learning_rate=learning_rate,
        seed=cfg.seed,
        pes_reference_neurons=a.pes_reference_neurons,
        dt=dt,
        radius=a.radius,
        intercept_triangle=InterceptTriangle(**a.intercepts),
        tau_input=a.tau_input,
        tau_output=a.tau_output,
        tau_training=a.tau_training,
        pes_pre_synapse=a.pes_pre_synapse,
        tau_rc=a.tau_rc,
        tau_ref=a.tau_ref,
        backend=a.backend,
        adaptive_threads=a.threads is None,
        precision=a.precision,
    )


def pd_only(
    cfg: DictConfig, arm: Arm, load: Load, targets: np.ndarray, joints: np.ndarray, rate: float
) -> BuiltTerm:
    """``adaptation.name=none``: no integral branch, the OSC alone."""
    return NoAdaptiveTerm(), None, {"mode": "none"}, 0.0


def integral_term(
    cfg: DictConfig, arm: Arm, load: Load, targets: np.ndarray, joints: np.ndarray, rate: float
) -> BuiltTerm:
    """``adaptation.name=integral``: a classical integral term on the training signal."""
    gains = cfg.adaptation.integral
    term = IntegralTerm(len(joints), gains.ki, gains.limit, arm.dt, learning_rate=rate)
    return term, Adapter(term, joints, None), {"mode": "none"}, 0.0


def spiking_network(
    cfg: DictConfig, arm: Arm, load: Load, targets: np.ndarray, joints: np.ndarray, rate: float
) -> BuiltTerm:
    """``adaptation.name=network``: the paper's network on the scaled joint state."""
    scaling, calibration = scaling_of(cfg, arm, load, targets, joints)
    started = time.perf_counter()
    network = network_of(cfg, len(joints), arm.dt, rate)
    build_s = time.perf_counter() - started
    return network, Adapter(network, joints, scaling), calibration, build_s


# adaptation.name -> the builder of its integral branch (the names
# config.own_params.ADAPTIVE_TERMS allows; a test keeps the two equal)
TERM_BUILDERS: dict[str, TermBuilder] = {
    "network": spiking_network,
    "integral": integral_term,
    "none": pd_only,
}


def adaptive_term_of(
    cfg: DictConfig, arm: Arm, load: Load, targets: np.ndarray, joints: np.ndarray, rate: float
) -> BuiltTerm:
    """The integral branch ``adaptation.name`` names, built by its :data:`TERM_BUILDERS`."""
    return TERM_BUILDERS[cfg.adaptation.name](cfg, arm, load, targets, joints, rate)


def build(cfg: DictConfig) -> Run:
    """Check ``cfg``, then build its run; every broken rule is one ConfigError."""
    checked = checked_arm(cfg)
    try:
        return _build_checked(cfg, checked)
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(str(error)) from error


def _build_checked(cfg: DictConfig, checked: CheckedRun) -> Run:
    arm, joints, targets = checked.arm, checked.joints, checked.targets
    if cfg.guards.torque_limits:
        arm.limit_torques(np.array(cfg.arm.torque_limits))
    schedule_seed = seed_streams(cfg.seed)[1]  # [0]: the targets', drawn in the pre-check
    tasks = schedule_of(cfg, np.random.default_rng(schedule_seed))
    load = load_of(cfg)
    rates = phase_learning_rates(cfg)
    built_rate = built_learning_rate(rates, tasks)
    term, adapter, calibration, build_s = adaptive_term_of(
        cfg, arm, load, targets, joints, built_rate
    )
    loop = ClosedLoop(
        arm,
        controller_factory(cfg)(arm),
        load,
        adapter,
        max_joint_speed=cfg.divergence.max_joint_speed,
        training_signal_clip=cfg.guards.training_signal_clip,
    )
    metadata = run_metadata(cfg, rates, built_rate, targets, term)
    metadata.update(calibration=calibration, network_build_s=build_s)
    return Run(cfg, run_dir_of(cfg), loop, term, targets, tasks, rates, metadata)


def run_metadata(
    cfg: DictConfig,
    rates: dict[str, float],
    built_rate: float,
    targets: np.ndarray,
    network: AdaptiveTerm,
) -> dict[str, Any]:
    """What ``metadata.json`` records of a run's config and build; the code that ran it
    (its provenance) is added per segment when it starts (:mod:`neuroarm.recording.execute`)."""
    return {
        "experiment_name": cfg.experiment_name,
        "outcome_digest": outcome_digest(cfg),
        "profile": cfg.profile,
        "run_name": cfg.run_name,
        "seed": cfg.seed,
        "arm": cfg.arm.name,
        "load": cfg.load.name,
        "task_name": cfg.task.name,
        "adaptation": cfg.adaptation.name,
        "backend": cfg.adaptation.backend,
        "precision": cfg.adaptation.precision,
        "input_map": cfg.adaptation.input_map if cfg.adaptation.name == "network" else None,
        "threads": numba.get_num_threads(),  # at most, with adaptive_threads
        "adaptive_threads": cfg.adaptation.threads is None,
        "host": platform.node(),
        "pid": os.getpid(),
        "n_neurons": cfg.n_neurons,
        "n_ensembles": cfg.adaptation.n_ensembles,
        "learning_rate": cfg.learning_rate,
        "train_learning_rate": rates[TRAIN],
        "test_learning_rate": rates[TEST],
        "built_learning_rate": built_rate,
        "n_targets": cfg.n_targets,
        "targets_xyz": targets.tolist(),
        "radius": getattr(network, "radius", None),
    }
