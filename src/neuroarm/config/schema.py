"""Typed schemas of every config group, registered in Hydra's ConfigStore.

Each YAML file in ``conf/`` names its schema first in its defaults list (``config.yaml``
names ``neuroarm_schema``, ``conf/arm/jaco2.yaml`` names ``base_arm``, ...), so Hydra
type-checks every value and rejects unknown keys while it composes, before any code of
ours runs. The schemas hold types only; every value, with its comment, is in the YAML.
What a type cannot say (ranges, known names, keys that must agree) is checked by
:func:`neuroarm.config.validation.validate`, also before any simulation.

Units: lengths [m], angles [rad], times [s], torques [N m].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING


@dataclass
class TargetRegionConfig:
    """Where random targets are drawn (the-paper.md#task); see :class:`TargetRegion`."""

    perturbed_joints: list[int] = MISSING
    perturbation: float = MISSING
    limit_margin: float = MISSING
    z_min: float = MISSING
    radius_min: float = MISSING
    min_separation: float = MISSING
    max_draws: int = MISSING
    box_half_width: float | None = MISSING


@dataclass
class InputScalingConfig:
    """How joint states are scaled to the network's input (the-paper.md#network)."""

    mode: str = MISSING
    velocity_bounds: list[float] | None = MISSING
    range_margin: float = MISSING
    means: list[float] | None = MISSING
    variances: list[float] | None = MISSING
    calibration_cycles: int = MISSING
    calibration_load: str = MISSING
    n_std: float = MISSING
    min_variance: float = MISSING


@dataclass
class ArmConfig:
    name: str = MISSING
    model: str = MISSING
    ee_body: str = MISSING
    home_keyframe: str = MISSING
    adapted_joints: list[int] = MISSING
    torque_limits: list[float] | None = MISSING
    targets: TargetRegionConfig = MISSING
    input_scaling: InputScalingConfig = MISSING


@dataclass
class NoLoadConfig:
    name: str = MISSING


@dataclass
class ExtraGravityConfig:
    name: str = MISSING
    factor: float = MISSING


@dataclass
class PointMassConfig:
    name: str = MISSING
    mass_kg: float = MISSING


@dataclass
class ControllerConfig:
    """Operational space control gains (the-paper.md#osc)."""

    kp: float = MISSING
    kv: float | None = MISSING
    vmax: float = MISSING
    null_kd: float = MISSING


@dataclass
class InterceptsConfig:
    left: float = MISSING
    mode: float = MISSING
    right: float = MISSING


@dataclass
class IntegralConfig:
    """The classical integral term ``adaptation=integral`` (:mod:`neuroarm.adaptation.integral`)."""

    ki: float = MISSING
    limit: float = MISSING


@dataclass
class AdaptationConfig:
    """What adds the integral branch: the spiking network of the-paper.md#network (its
    simulator and parameters), a classical integral term, or nothing (PD only)."""

    name: str = MISSING
    integral: IntegralConfig | None = MISSING
    backend: str = MISSING
    precision: int = MISSING
    input_map: str = MISSING
    threads: int | None = MISSING
    n_ensembles: int = MISSING
    radius: float | None = MISSING
    intercepts: InterceptsConfig = MISSING
    tau_input: float = MISSING
    tau_output: float = MISSING
    tau_training: float = MISSING
    pes_pre_synapse: float = MISSING
    pes_reference_neurons: int | None = MISSING
    tau_rc: float = MISSING
    tau_ref: float = MISSING


@dataclass
class TaskConfig:
    """The protocol (the-paper.md#task): phases, timeout, reach criterion."""

    name: str = MISSING
    train_phase: bool = MISSING
    train_cycles: int = MISSING
    n_test_tasks: int = MISSING
    max_steps: int = MISSING
    threshold: float = MISSING
    dwell_steps: int = MISSING
    train_learning_rate: float = MISSING
    test_learning_rate: float = MISSING
    target_seed: int | None = MISSING
    train_order: str = MISSING
    test_targets: int | None = MISSING


@dataclass
class TrajectoriesConfig:
    first: int = MISSING
    last: int = MISSING


@dataclass
class RecordConfig:
    trajectories: TrajectoriesConfig = MISSING
    plots: bool = MISSING


@dataclass
class CheckpointConfig:
    """Full-state checkpoints a killed run resumes from."""

    every_tasks: int = MISSING
    resume: bool = MISSING
    allow_code_change: bool = MISSING


@dataclass
class DivergenceConfig:
    """When a task counts as diverged, and what the run does then."""

    max_joint_speed: float = MISSING
    on_divergence: str = MISSING


@dataclass
class GuardsConfig:
    """Optional limits that change the dynamics; all off by default."""

    torque_limits: bool = MISSING
    training_signal_clip: float | None = MISSING


@dataclass
class RunConfig:
    """The root of ``conf/config.yaml``: one run of the paper's protocol."""

    arm: ArmConfig = MISSING
    load: Any = MISSING
    controller: ControllerConfig = MISSING
    adaptation: AdaptationConfig = MISSING
    task: TaskConfig = MISSING
    n_neurons: int = MISSING
    learning_rate: float = MISSING
    n_targets: int = MISSING
    seed: int = MISSING
    profile: str = MISSING
    experiment_name: str = MISSING
    results_root: str = MISSING
    run_name: str = MISSING
    force: bool = MISSING
    reuse: bool = MISSING
    allow_huge: bool = MISSING
    progress: str = MISSING
    record: RecordConfig = MISSING
    checkpoint: CheckpointConfig = MISSING
    divergence: DivergenceConfig = MISSING
    guards: GuardsConfig = MISSING


SCHEMAS: dict[tuple[str | None, str], type] = {
    (None, "neuroarm_schema"): RunConfig,
    ("arm", "base_arm"): ArmConfig,
    ("load", "base_none"): NoLoadConfig,
    ("load", "base_extra_gravity"): ExtraGravityConfig,
    ("load", "base_point_mass"): PointMassConfig,
    ("controller", "base_controller"): ControllerConfig,
    ("adaptation", "base_adaptation"): AdaptationConfig,
    ("task", "base_task"): TaskConfig,
}


def register() -> None:
    """Store every schema in Hydra's ConfigStore (idempotent)."""
    store = ConfigStore.instance()
    for (group, name), node in SCHEMAS.items():
        store.store(group=group, name=name, node=node)


# conf/config.yaml and every group file start from these schemas: importing this module
# (the runner, the sweep check and the tests do) makes them available to Hydra.
register()
