"""Typed schemas of every config group, registered in Hydra's ConfigStore, each key made
from its one declaration.

A key's declaration (:class:`neuroarm.checks.Param`: default, rule, doc) lives with the
object that takes it: the OSC's gains in :mod:`neuroarm.control.osc`, the network's in
:mod:`neuroarm.adaptation.dynamics`, the protocol's in :mod:`neuroarm.task.schedule` and
:mod:`neuroarm.task.loop`, and so on; the keys only a config has (the seed, where runs
go, checkpoints, ...) are declared here. :func:`declared` turns a declaration into the
schema's field (its default, and the declaration kept in the field's metadata), so that
the validation (:mod:`neuroarm.config.validation`), the configuration reference
(:mod:`neuroarm.config.reference`) and the objects' Python defaults all read the same
declaration. A YAML file in ``conf/`` names its schema first in its defaults list and
holds a key only where its value differs from the declared default (or the key has
none: an arm's model, joints and region floor are each arm's own).

Hydra type-checks every value and rejects unknown keys while it composes, before any
code of ours runs. Units: lengths [m], angles [rad], times [s], torques [N m].
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from neuroarm.adaptation import integral, network, network_params, scaling
from neuroarm.adaptation.sphere_maps import INPUT_MAP_PARAM
from neuroarm.checks import REQUIRED, Param
from neuroarm.config.own_params import OWN
from neuroarm.control import osc
from neuroarm.plant.loads import ExtraGravity, PointMass
from neuroarm.task import loop, schedule, targets

PARAM = "param"  # the metadata key of a field's declaration
_NET, _TASK = network_params.PARAMS, schedule.PARAMS
assert REQUIRED == MISSING, "a required parameter is OmegaConf's missing value"


def declared(param: Param) -> Any:
    """The schema field of ``param``: its default (a fresh copy of a list per config) and
    the declaration itself in the field's metadata under :data:`PARAM`."""
    if isinstance(param.default, list | dict):
        return field(default_factory=lambda: copy.deepcopy(param.default),
                     metadata={PARAM: param})  # fmt: skip
    return field(default=param.default, metadata={PARAM: param})


def declarations(cls: type, prefix: str = "") -> dict[str, Param]:
    """Dotted key -> declaration, of every declared leaf of a schema dataclass."""
    found: dict[str, Param] = {}
    for f in dataclasses.fields(cls):
        if PARAM in f.metadata:
            found[f"{prefix}{f.name}"] = f.metadata[PARAM]
        target = globals().get(str(f.type).split(" |")[0])
        if dataclasses.is_dataclass(target):
            found |= declarations(target, f"{prefix}{f.name}.")
    return found


@dataclass
class TargetRegionConfig:
    """Where random targets are drawn (the-paper.md#task); see :class:`TargetRegion`."""

    perturbed_joints: list[int] = declared(targets.PARAMS["perturbed_joints"])
    perturbation: float = declared(targets.PARAMS["perturbation"])
    limit_margin: float = declared(targets.PARAMS["limit_margin"])
    z_min: float | None = declared(targets.PARAMS["z_min"])
    radius_min: float | None = declared(targets.PARAMS["radius_min"])
    min_separation: float = declared(targets.PARAMS["min_separation"])
    max_draws: int = declared(targets.PARAMS["max_draws"])
    box_half_width: float | None = declared(targets.PARAMS["box_half_width"])


@dataclass
class InputScalingConfig:
    """How joint states are scaled to the network's input (the-paper.md#network)."""

    mode: str = declared(scaling.PARAMS["mode"])
    velocity_bounds: list[float] | None = declared(scaling.PARAMS["velocity_bounds"])
    range_margin: float = declared(scaling.PARAMS["range_margin"])
    means: list[float] | None = declared(scaling.PARAMS["means"])
    variances: list[float] | None = declared(scaling.PARAMS["variances"])
    calibration_cycles: int = declared(scaling.PARAMS["calibration_cycles"])
    calibration_load: str = declared(scaling.PARAMS["calibration_load"])
    n_std: float = declared(scaling.PARAMS["n_std"])
    min_variance: float = declared(scaling.PARAMS["min_variance"])


@dataclass
class ArmConfig:
    """One arm: its model and the choices that are its own (conf/arm/)."""

    name: str = declared(OWN["arm.name"])
    model: str = declared(OWN["arm.model"])
    ee_body: str = declared(OWN["arm.ee_body"])
    home_keyframe: str = declared(OWN["arm.home_keyframe"])
    adapted_joints: list[int] = declared(OWN["arm.adapted_joints"])
    torque_limits: list[float] | None = declared(OWN["arm.torque_limits"])
    targets: TargetRegionConfig = field(default_factory=TargetRegionConfig)
    input_scaling: InputScalingConfig = field(default_factory=InputScalingConfig)


@dataclass
class NoLoadConfig:
    name: str = MISSING


@dataclass
class ExtraGravityConfig:
    name: str = MISSING
    factor: float = declared(ExtraGravity.PARAMS["factor"])


@dataclass
class PointMassConfig:
    name: str = MISSING
    mass_kg: float = declared(PointMass.PARAMS["mass_kg"])


@dataclass
class ControllerConfig:
    """Operational space control gains (the-paper.md#osc)."""

    kp: float = declared(osc.PARAMS["kp"])
    kv: float | None = declared(osc.PARAMS["kv"])
    vmax: float = declared(osc.PARAMS["vmax"])
    null_kd: float = declared(osc.PARAMS["null_kd"])


@dataclass
class InterceptsConfig:
    left: float = declared(network.INTERCEPT_PARAMS["left"])
    mode: float = declared(network.INTERCEPT_PARAMS["mode"])
    right: float = declared(network.INTERCEPT_PARAMS["right"])


@dataclass
class IntegralConfig:
    """The classical integral term ``adaptation=integral`` (:mod:`neuroarm.adaptation.integral`)."""

    ki: float = declared(integral.PARAMS["ki"])
    limit: float = declared(integral.PARAMS["limit"])


@dataclass
class AdaptationConfig:
    """What adds the integral branch: the spiking network of the-paper.md#network (its
    simulator and parameters), a classical integral term, or nothing (PD only)."""

    name: str = declared(OWN["adaptation.name"])
    integral: IntegralConfig | None = declared(OWN["adaptation.integral"])
    backend: str = declared(_NET["backend"])
    precision: int = declared(_NET["precision"])
    input_map: str = declared(INPUT_MAP_PARAM)
    threads: int | None = declared(OWN["adaptation.threads"])
    n_ensembles: int = declared(_NET["n_ensembles"])
    radius: float | None = declared(_NET["radius"])
    intercepts: InterceptsConfig = field(default_factory=InterceptsConfig)
    tau_input: float = declared(_NET["tau_input"])
    tau_output: float = declared(_NET["tau_output"])
    tau_training: float = declared(_NET["tau_training"])
    pes_pre_synapse: float = declared(_NET["pes_pre_synapse"])
    pes_reference_neurons: int | None = declared(_NET["pes_reference_neurons"])
    tau_rc: float = declared(_NET["tau_rc"])
    tau_ref: float = declared(_NET["tau_ref"])


@dataclass
class TaskConfig:
    """The protocol (the-paper.md#task): phases, timeout, reach criterion."""

    name: str = declared(OWN["task.name"])
    train_phase: bool = declared(_TASK["train_phase"])
    train_cycles: int = declared(_TASK["train_cycles"])
    n_test_tasks: int = declared(_TASK["n_test_tasks"])
    max_steps: int = declared(loop.REACH_PARAMS["max_steps"])
    threshold: float = declared(loop.REACH_PARAMS["threshold"])
    dwell_steps: int = declared(loop.REACH_PARAMS["dwell_steps"])
    train_learning_rate: float = declared(OWN["task.train_learning_rate"])
    test_learning_rate: float = declared(OWN["task.test_learning_rate"])
    target_seed: int | None = declared(OWN["task.target_seed"])
    train_order: str = declared(_TASK["train_order"])
    test_targets: int | None = declared(_TASK["test_targets"])


@dataclass
class TrajectoriesConfig:
    first: int = declared(OWN["record.trajectories.first"])
    last: int = declared(OWN["record.trajectories.last"])


@dataclass
class RecordConfig:
    trajectories: TrajectoriesConfig = field(default_factory=TrajectoriesConfig)
    plots: bool = declared(OWN["record.plots"])


@dataclass
class CheckpointConfig:
    """Full-state checkpoints a killed run resumes from."""

    every_tasks: int = declared(OWN["checkpoint.every_tasks"])
    resume: bool = declared(OWN["checkpoint.resume"])
    allow_code_change: bool = declared(OWN["checkpoint.allow_code_change"])


@dataclass
class DivergenceConfig:
    """When a task counts as diverged, and what the run does then."""

    max_joint_speed: float = declared(loop.PARAMS["max_joint_speed"])
    on_divergence: str = declared(OWN["divergence.on_divergence"])


@dataclass
class GuardsConfig:
    """Optional limits that change the dynamics; all off by default."""

    torque_limits: bool = declared(OWN["guards.torque_limits"])
    training_signal_clip: float | None = declared(loop.PARAMS["training_signal_clip"])


@dataclass
class RunConfig:
    """The root of ``conf/config.yaml``: one run of the paper's protocol."""

    arm: ArmConfig = MISSING
    load: Any = MISSING
    controller: ControllerConfig = MISSING
    adaptation: AdaptationConfig = MISSING
    task: TaskConfig = MISSING
    n_neurons: int = declared(_NET["n_neurons"])
    learning_rate: float = declared(_NET["learning_rate"])
    n_targets: int = declared(_TASK["n_targets"])
    seed: int = declared(OWN["seed"])
    profile: str = declared(OWN["profile"])
    experiment_name: str = declared(OWN["experiment_name"])
    results_root: str = declared(OWN["results_root"])
    run_name: str = declared(OWN["run_name"])
    force: bool = declared(OWN["force"])
    reuse: bool = declared(OWN["reuse"])
    allow_huge: bool = declared(OWN["allow_huge"])
    progress: str = declared(OWN["progress"])
    record: RecordConfig = field(default_factory=RecordConfig)
    checkpoint: CheckpointConfig = field(default_factory=CheckpointConfig)
    divergence: DivergenceConfig = field(default_factory=DivergenceConfig)
    guards: GuardsConfig = field(default_factory=GuardsConfig)


LOAD_PARAM = OWN["load"]  # the load's name: checked at load.name, chosen by load=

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
