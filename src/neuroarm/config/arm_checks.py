"""The rules a config can be held to only with its arm model (loaded, not simulated), and
the targets a run draws from its seed, checked and kept for the run.

:func:`checked_arm` is the whole pre-check: :func:`~neuroarm.config.validation.validate`,
then the keys that depend on the arm (adapted and perturbed joints, torque limits, the
input scaling's per-joint lists), then whether the target region holds ``n_targets``
targets. The sweep check runs it for every point of a sweep.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from omegaconf import DictConfig, OmegaConf

from neuroarm.adaptation.scaling import MEANS, VARIANCES, VELOCITY_BOUNDS
from neuroarm.checks import is_int, number_above
from neuroarm.config.digest import ADDED_AT_DEFAULT
from neuroarm.config.validation import ConfigError, check_key, require, validate
from neuroarm.plant.arm import Arm, NoSuchName
from neuroarm.task import targets


def validate_against_arm(cfg: DictConfig, arm: Arm) -> np.ndarray:
    """Check the keys that depend on the arm model; return the adapted joint indices."""
    joints = list(cfg.arm.adapted_joints)
    require(
        len(joints) >= 1
        and len(set(joints)) == len(joints)
        and all(is_int(j) and 0 <= j < arm.n_joints for j in joints),
        "arm.adapted_joints",
        joints,
        f"distinct joint indices in 0..{arm.n_joints - 1}",
    )
    perturbed = list(cfg.arm.targets.perturbed_joints)
    require(
        all(is_int(j) and 0 <= j < arm.n_joints for j in perturbed),
        "arm.targets.perturbed_joints",
        perturbed,
        f"joint indices in 0..{arm.n_joints - 1}",
    )
    if cfg.guards.torque_limits:
        limits = None if cfg.arm.torque_limits is None else list(cfg.arm.torque_limits)
        require(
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
        require(
            bounds is not None and len(bounds) == len(joints),
            "arm.input_scaling.velocity_bounds",
            bounds,
            f"{len(joints)} bounds [rad/s], one per adapted joint, with mode=joint_range",
        )
        check_key("arm.input_scaling.velocity_bounds", bounds, VELOCITY_BOUNDS)
    if s.mode == "fixed":
        for key, rule in (("means", MEANS), ("variances", VARIANCES)):
            values = None if s[key] is None else list(s[key])
            require(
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
        key = error.parameter if isinstance(error, NoSuchName) else "model"
        raise ConfigError(f"arm.{key}={cfg.arm[key]!r} is not allowed: {error}") from error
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


TARGETS_KEY = "arm.targets."


def target_region(cfg: DictConfig) -> targets.TargetRegion:
    """The target region ``cfg.arm.targets`` names (a key a stored config predates takes
    the value every earlier run had, :data:`~neuroarm.config.digest.ADDED_AT_DEFAULT`)."""
    earlier = {
        dotted.removeprefix(TARGETS_KEY): value
        for dotted, value in ADDED_AT_DEFAULT.items()
        if dotted.startswith(TARGETS_KEY)
    }
    region = {**earlier, **OmegaConf.to_container(cfg.arm.targets, resolve=True)}
    region["perturbed_joints"] = tuple(region["perturbed_joints"])
    return targets.TargetRegion(**region)


def targets_of(cfg: DictConfig, arm: Arm) -> np.ndarray:
    """(n_targets, 3) targets [m] in the arm's target region, from ``targets_seed_of``."""
    target_seed = seed_streams(targets_seed_of(cfg))[0]
    try:
        return targets.sample_targets(
            arm, cfg.n_targets, target_region(cfg), np.random.default_rng(target_seed)
        )
    except RuntimeError as error:
        raise ConfigError(f"n_targets={cfg.n_targets} is not allowed: {error}") from error
