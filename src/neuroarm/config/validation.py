"""Every rule a config must follow, checked before the first simulation step.

The schemas of :mod:`neuroarm.config.schema` give each key its type while Hydra composes;
this module checks what types cannot: ranges, known names, keys that must agree. Each
broken rule is one :class:`ConfigError` whose message is one line naming the key, the
value and what is allowed.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numba
import numpy as np
from omegaconf import DictConfig, OmegaConf

from neuroarm.adaptation import BACKENDS
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import LOADS
from neuroarm.runs.progress import PROGRESS_MODES

MAX_THREADS = numba.config.NUMBA_NUM_THREADS
SCALING_MODES = ("calibrate", "fixed")
CALIBRATION_LOADS = ("none", "run")
PROFILES = ("paper", "quick")
ON_DIVERGENCE = ("stop", "reset")


class ConfigError(ValueError):
    """A config value that cannot run; the message is one line naming key, value, rule."""


def training_cycles(cfg: DictConfig) -> int:
    """Training cycles the run does: 0 when the training phase is off (Fig 5 C)."""
    return int(cfg.task.train_cycles) if cfg.task.train_phase else 0


def _require(ok: bool, key: str, value: Any, rule: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value!r} is not allowed: {rule}")


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _unknown_keys(node: DictConfig, prefix: str = "") -> None:
    """Keys added with ``+key=...`` that no schema declares (a typo would go unnoticed)."""
    schema = OmegaConf.get_type(node)
    if dataclasses.is_dataclass(schema):
        declared = {f.name for f in dataclasses.fields(schema)}
        for key in node:
            if key == "hydra" and not prefix:
                continue  # Hydra's own config, present when composed with it
            _require(
                key in declared,
                f"{prefix}{key}",
                node[key],
                f"not a key of this config; allowed keys here: {', '.join(sorted(declared))}",
            )
    for key in node:
        child = node._get_node(key)
        if isinstance(child, DictConfig):
            _unknown_keys(child, f"{prefix}{key}.")


def validate(cfg: DictConfig) -> None:
    """Check every value that does not need the arm model; raise one ConfigError line."""
    _unknown_keys(cfg)
    _require(cfg.profile in PROFILES, "profile", cfg.profile, f"one of {PROFILES}")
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
    _require(
        _is_int(cfg.checkpoint.every_tasks) and cfg.checkpoint.every_tasks >= 1,
        "checkpoint.every_tasks",
        cfg.checkpoint.every_tasks,
        "an integer >= 1",
    )
    d = cfg.divergence
    _require(
        _is_number(d.max_joint_speed) and d.max_joint_speed > 0,
        "divergence.max_joint_speed",
        d.max_joint_speed,
        "rad/s > 0",
    )
    _require(
        d.on_divergence in ON_DIVERGENCE,
        "divergence.on_divergence",
        d.on_divergence,
        f"one of {ON_DIVERGENCE}",
    )
    clip = cfg.guards.training_signal_clip
    _require(
        clip is None or (_is_number(clip) and clip > 0),
        "guards.training_signal_clip",
        clip,
        "null (off) or N m > 0",
    )
    s = cfg.arm.input_scaling
    _require(s.mode in SCALING_MODES, "arm.input_scaling.mode", s.mode, f"one of {SCALING_MODES}")
    _require(
        s.calibration_load in CALIBRATION_LOADS,
        "arm.input_scaling.calibration_load",
        s.calibration_load,
        f"one of {CALIBRATION_LOADS}",
    )


def validate_against_arm(cfg: DictConfig, arm: Arm) -> np.ndarray:
    """Check the keys that depend on the arm model; return the adapted joint indices."""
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
    if cfg.guards.torque_limits:
        limits = None if cfg.arm.torque_limits is None else list(cfg.arm.torque_limits)
        _require(
            limits is not None and len(limits) == arm.n_joints and all(v > 0 for v in limits),
            "arm.torque_limits",
            limits,
            f"{arm.n_joints} torques > 0 [N m], one per joint, with guards.torque_limits=true",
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


def checked_arm(cfg: DictConfig) -> tuple[Arm, np.ndarray]:
    """Every rule a run can be held to without simulating: :func:`validate`, then the
    rules that need the arm model (loaded, not simulated). Returns the arm and the
    indices of its adapted joints."""
    validate(cfg)
    try:
        arm = Arm.load(cfg.arm.model, cfg.arm.ee_body, cfg.arm.home_keyframe)
    except ValueError as error:
        raise ConfigError(f"arm.model={cfg.arm.model!r} is not allowed: {error}") from error
    return arm, validate_against_arm(cfg, arm)
