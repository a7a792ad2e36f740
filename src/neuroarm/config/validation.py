"""Every rule a config must follow, checked before the first simulation step.

The schemas of :mod:`neuroarm.config.schema` give each key its type while Hydra composes;
this module checks what types cannot: ranges, known names, keys that must agree. A rule
about an object's parameter is the object's own (``OSC``'s ``RULES``, the loads',
the network's, the target region's, ...): :data:`KEYED_RULES` only says which config
key feeds which of them, so each rule is stated once. The rules only a config has
(profile, seed, record, checkpoint, ...) are stated here. Each broken rule is one
:class:`ConfigError` whose message is one line naming the key, the value and what is
allowed. :func:`checked_arm` adds the rules that need the arm model (loaded, not
simulated); the sweep check runs it for every point of a sweep.
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

import numba
import numpy as np
from omegaconf import DictConfig, ListConfig, OmegaConf

from neuroarm.adaptation import dynamics, integral
from neuroarm.adaptation.network import InterceptTriangle
from neuroarm.adaptation.scaling import (
    FIT_RULES,
    INPUT_MAP,
    MEANS,
    RANGE_MARGIN,
    VARIANCES,
    VELOCITY_BOUNDS,
)
from neuroarm.checks import (
    Rule,
    boolean,
    integer_at_least,
    integer_in,
    is_int,
    number_above,
    one_of,
    optional,
)
from neuroarm.control import osc
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import LOAD_NAME, LOADS
from neuroarm.task import loop, targets
from neuroarm.task.schedule import TEST_PHASE_TARGETS, TRAIN_ORDERS

PROGRESS_MODES = ("auto", "bar", "off")  # runs.progress: a bar, none, or a bar on a terminal
PROGRESS_MODE = one_of(PROGRESS_MODES)

MAX_THREADS = numba.config.NUMBA_NUM_THREADS
SCALING_MODES = ("joint_range", "calibrate", "fixed")
CALIBRATION_LOADS = ("none", "run")
PROFILES = ("paper", "quick")
ON_DIVERGENCE = ("stop", "reset")
ADAPTIVE_TERMS = ("network", "integral", "none")  # conf/adaptation/: default, integral, none
_NET = dynamics.RULES
SEED_MAX = 2**32 - 1  # numpy's SeedSequence and nengo take seeds up to this

# config key -> the rule its value must follow (objects' rules by reference)
KEYED_RULES: dict[str, Rule] = {
    "profile": one_of(PROFILES),
    "n_neurons": _NET["n_neurons"],
    "learning_rate": _NET["learning_rate"],
    "n_targets": integer_at_least(1),
    "seed": integer_in(0, SEED_MAX),
    "task.target_seed": optional(integer_in(0, SEED_MAX), "the run's seed"),
    "task.train_order": one_of(TRAIN_ORDERS),
    "adaptation.name": one_of(ADAPTIVE_TERMS),
    "adaptation.n_ensembles": _NET["n_ensembles"],
    "adaptation.backend": _NET["backend"],
    "adaptation.precision": _NET["precision"],
    "adaptation.input_map": INPUT_MAP,
    "adaptation.threads": optional(integer_in(1, MAX_THREADS), "all cores"),
    "adaptation.radius": _NET["radius"],
    **{f"adaptation.{k}": _NET[k] for k in ("tau_input", "tau_output", "tau_training")},
    **{f"adaptation.{k}": _NET[k] for k in ("pes_pre_synapse", "tau_rc", "tau_ref")},
    "task.train_cycles": integer_at_least(0),
    "task.n_test_tasks": integer_at_least(0),
    "task.train_phase": boolean(),
    "task.max_steps": integer_at_least(1),
    "task.threshold": number_above(0, "metres"),
    "task.dwell_steps": integer_at_least(0),
    "task.train_learning_rate": _NET["learning_rate"],
    "task.test_learning_rate": _NET["learning_rate"],
    "load": LOAD_NAME,
    **{f"controller.{k}": rule for k, rule in osc.RULES.items()},
    "progress": PROGRESS_MODE,
    "results_root": Rule(
        lambda v: isinstance(v, str) and v.strip() != "", "a non-empty path (where runs go)"
    ),
    "record.trajectories.first": integer_at_least(0),
    "record.trajectories.last": integer_at_least(0),
    "checkpoint.every_tasks": integer_at_least(1),
    "divergence.max_joint_speed": loop.RULES["max_joint_speed"],
    "divergence.on_divergence": one_of(ON_DIVERGENCE),
    "guards.training_signal_clip": loop.RULES["training_signal_clip"],
    **{f"arm.targets.{k}": rule for k, rule in targets.RULES.items()},
    "arm.input_scaling.mode": one_of(SCALING_MODES),
    "arm.input_scaling.calibration_load": one_of(CALIBRATION_LOADS),
    "arm.input_scaling.range_margin": RANGE_MARGIN,
    "arm.input_scaling.calibration_cycles": integer_at_least(1),
    **{f"arm.input_scaling.{k}": rule for k, rule in FIT_RULES.items()},
}
KEY_OF_VALUE = {"load": "load.name"}  # where a rule's value lives, if not at its key
# a name that becomes one directory of a run's path
DIRECTORY_NAME = Rule(
    lambda v: (
        isinstance(v, str)
        and v not in ("", ".", "..")
        and "/" not in v
        and "\0" not in v
        and len(v.encode()) <= 255
    ),
    "one directory name: not empty, no '/', at most 255 bytes",
)
# bytes per neuron of a built network (nengo's signals and build-time copies: encoders,
# scaled encoders, decoders, LIF and filter state). Measured here: the peak resident
# memory of building and stepping a fused network grows by 0.79 kB per neuron from
# 5 x 2000 to 5 x 10000 neurons; rounded up, so only networks that surely do not fit
# are refused.
BYTES_PER_NEURON = 1024


class ConfigError(ValueError):
    """A config value that cannot run; the message is one line naming key, value, rule."""


def training_cycles(cfg: DictConfig) -> int:
    """Training cycles the run does: 0 when the training phase is off (Fig 5 C)."""
    return int(cfg.task.train_cycles) if cfg.task.train_phase else 0


def _plain(value: Any) -> Any:
    if isinstance(value, DictConfig | ListConfig):
        return OmegaConf.to_container(value, resolve=True)
    return value


def _require(ok: bool, key: str, value: Any, rule: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={_plain(value)!r} is not allowed: {rule}")


def check_key(key: str, value: Any, rule: Rule) -> None:
    _require(rule.holds(_plain(value)), key, value, rule.allowed)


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
    for key, rule in KEYED_RULES.items():
        check_key(key, OmegaConf.select(cfg, KEY_OF_VALUE.get(key, key)), rule)
    for name, rule in LOADS[cfg.load.name].RULES.items():
        check_key(f"load.{name}", cfg.load[name], rule)
    try:
        InterceptTriangle(**cfg.adaptation.intercepts)
    except (TypeError, ValueError) as error:
        raise ConfigError(f"adaptation.intercepts: {error}") from error
    for key in ("experiment_name", "run_name"):
        check_key(key, cfg[key], DIRECTORY_NAME)
    _check_integral(cfg)
    if cfg.adaptation.name == "network":
        _check_memory(cfg)
    t = cfg.task
    _require(
        training_cycles(cfg) + t.n_test_tasks > 0,
        "task.n_test_tasks",
        t.n_test_tasks,
        "a run needs tasks: no training cycles and task.n_test_tasks is 0",
    )
    if t.n_test_tasks > 0:
        check_key("n_targets", cfg.n_targets, TEST_PHASE_TARGETS)
    test_targets = t.get("test_targets")
    if test_targets is not None:
        _require(
            is_int(test_targets) and 2 <= test_targets <= cfg.n_targets,
            "task.test_targets",
            test_targets,
            f"null or an integer from 2 to n_targets ({cfg.n_targets})",
        )
    _require(
        cfg.n_targets <= cfg.arm.targets.max_draws,
        "n_targets",
        cfg.n_targets,
        f"at most arm.targets.max_draws ({cfg.arm.targets.max_draws}): every target is one "
        "accepted draw",
    )


def _check_integral(cfg: DictConfig) -> None:
    """The integral term's gains exist exactly when it runs, and follow its rules."""
    gains = cfg.adaptation.integral
    if cfg.adaptation.name != "integral":
        _require(
            gains is None,
            "adaptation.integral",
            gains,
            "only with adaptation=integral (null otherwise)",
        )
        return
    _require(gains is not None, "adaptation.integral", gains, "ki and limit (adaptation=integral)")
    for key in ("ki", "limit"):
        check_key(f"adaptation.integral.{key}", gains[key], integral.RULES[key])


def _check_memory(cfg: DictConfig) -> None:
    """Refuse a network that cannot fit in this machine's memory, before building it."""
    needed = cfg.n_neurons * cfg.adaptation.n_ensembles * BYTES_PER_NEURON
    total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    _require(
        needed < total,
        "n_neurons",
        cfg.n_neurons,
        f"{cfg.adaptation.n_ensembles} ensembles of it need about {needed / 2**30:.0f} GiB, "
        f"more than this machine's {total / 2**30:.0f} GiB",
    )


def validate_against_arm(cfg: DictConfig, arm: Arm) -> np.ndarray:
    """Check the keys that depend on the arm model; return the adapted joint indices."""
    joints = list(cfg.arm.adapted_joints)
    _require(
        len(joints) >= 1
        and len(set(joints)) == len(joints)
        and all(is_int(j) and 0 <= j < arm.n_joints for j in joints),
        "arm.adapted_joints",
        joints,
        f"distinct joint indices in 0..{arm.n_joints - 1}",
    )
    perturbed = list(cfg.arm.targets.perturbed_joints)
    _require(
        all(is_int(j) and 0 <= j < arm.n_joints for j in perturbed),
        "arm.targets.perturbed_joints",
        perturbed,
        f"joint indices in 0..{arm.n_joints - 1}",
    )
    if cfg.guards.torque_limits:
        limits = None if cfg.arm.torque_limits is None else list(cfg.arm.torque_limits)
        _require(
            limits is not None
            and len(limits) == arm.n_joints
            and all(number_above(0).holds(v) for v in limits),
            "arm.torque_limits",
            limits,
            f"{arm.n_joints} torques > 0 [N m], one per joint, with guards.torque_limits=true",
        )
    s = cfg.arm.input_scaling
    if s.mode == "joint_range":
        bounds = None if s.velocity_bounds is None else list(s.velocity_bounds)
        _require(
            bounds is not None and len(bounds) == len(joints),
            "arm.input_scaling.velocity_bounds",
            bounds,
            f"{len(joints)} bounds [rad/s], one per adapted joint, with mode=joint_range",
        )
        check_key("arm.input_scaling.velocity_bounds", bounds, VELOCITY_BOUNDS)
    if s.mode == "fixed":
        for key, rule in (("means", MEANS), ("variances", VARIANCES)):
            values = None if s[key] is None else list(s[key])
            _require(
                values is not None and len(values) == 2 * len(joints),
                f"arm.input_scaling.{key}",
                values,
                f"{2 * len(joints)} numbers ([q..., dq...] of the adapted joints) with mode=fixed",
            )
            check_key(f"arm.input_scaling.{key}", values, rule)
    return np.array(joints, dtype=int)


@dataclasses.dataclass(frozen=True)
class CheckedRun:
    """What the pre-check loaded or drew to check a config: the arm, its adapted
    joints, and the run's targets [m] (drawn from the run's seed, so the run uses them)."""

    arm: Arm
    joints: np.ndarray
    targets: np.ndarray


def checked_arm(cfg: DictConfig) -> CheckedRun:
    """Every rule a run can be held to without simulating: :func:`validate`, then the
    rules that need the arm model (loaded, not simulated), then whether the target region
    holds ``n_targets`` targets (drawn as the run draws them)."""
    validate(cfg)
    try:
        arm = Arm.load(cfg.arm.model, cfg.arm.ee_body, cfg.arm.home_keyframe)
    except ValueError as error:
        raise ConfigError(f"arm.model={cfg.arm.model!r} is not allowed: {error}") from error
    joints = validate_against_arm(cfg, arm)
    return CheckedRun(arm, joints, targets_of(cfg, arm))


def seed_streams(seed: int) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
    """A run's two independent random streams from its seed: (targets, schedule)."""
    targets_stream, schedule_stream = np.random.SeedSequence(seed).spawn(2)
    return targets_stream, schedule_stream


def targets_seed_of(cfg: DictConfig) -> int:
    """The seed of a run's targets: ``task.target_seed``, or the run's ``seed`` if null."""
    chosen = cfg.task.get("target_seed")
    return int(cfg.seed if chosen is None else chosen)


def targets_of(cfg: DictConfig, arm: Arm) -> np.ndarray:
    """(n_targets, 3) targets [m] in the arm's target region, from ``targets_seed_of``."""
    region = OmegaConf.to_container(cfg.arm.targets, resolve=True)
    region["perturbed_joints"] = tuple(region["perturbed_joints"])
    target_seed = seed_streams(targets_seed_of(cfg))[0]
    try:
        return targets.sample_targets(
            arm, cfg.n_targets, targets.TargetRegion(**region), np.random.default_rng(target_seed)
        )
    except RuntimeError as error:
        raise ConfigError(f"n_targets={cfg.n_targets} is not allowed: {error}") from error
