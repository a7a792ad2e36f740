"""The nine features of a target set (``target_sets_rule.md``), from the
targets and the arm model alone, no run data.

For targets x_1 ... x_N [m] drawn from joint angles q_1 ... q_N [rad] (the run's draw,
:func:`neuroarm.task.targets.sample_targets_with_joints`):

- ``cycle_distance``: mean |x_(i+1) - x_i| round the cycle 1..N, 1 [m];
- ``pair_distance``: mean |x_i - x_j| over ordered pairs i != j [m];
- ``distance_ratio``: cycle_distance / pair_distance;
- ``spread``: sqrt(det(cov(x))) [m^3];
- ``height_range``: max z - min z [m];
- ``load_torque_mean`` and ``load_torque_range``: |factor g(q_i)| (MuJoCo's bias forces at
  rest at q_i, times the extra-gravity factor; Euclidean norm over the joints) [N m],
  their mean and max - min over the set;
- ``start_distance``: mean |x_i - x_home| from the end-effector's home position [m];
- ``limit_margin``: the smallest distance of any q_i to a limit of a limited joint [rad].
"""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from neuroarm.config.arm_checks import seed_streams, target_region, targets_seed_of
from neuroarm.plant.arm import Arm
from neuroarm.task import targets as target_sampling

FEATURES = ("cycle_distance", "pair_distance", "distance_ratio", "spread", "height_range",
            "load_torque_mean", "load_torque_range", "start_distance", "limit_margin")  # fmt: skip
# each feature in words, with its unit, for a figure's axis
FEATURE_LABELS = {
    "cycle_distance": "mean distance round the cycle [m]",
    "pair_distance": "mean distance between targets [m]",
    "distance_ratio": "cycle / pair distance [1]",
    "spread": "spread sqrt(det cov) [m^3]",
    "height_range": "height range [m]",
    "load_torque_mean": "mean load torque [N m]",
    "load_torque_range": "load torque range [N m]",
    "start_distance": "mean distance from home [m]",
    "limit_margin": "smallest joint-limit margin [rad]",
}


def drawn_targets(cfg: DictConfig, arm: Arm) -> tuple[np.ndarray, np.ndarray]:
    """The run's targets [m] and the joint angles they were drawn from [rad], as the run
    draws them (the same stream of ``task.target_seed``)."""
    rng = np.random.default_rng(seed_streams(targets_seed_of(cfg))[0])
    return target_sampling.sample_targets_with_joints(arm, cfg.n_targets, target_region(cfg), rng)


def load_torques(arm: Arm, angles: np.ndarray, factor: float) -> np.ndarray:
    """|factor g(q)| [N m] at rest at each row of ``angles`` (on a copy of the arm)."""
    probe = arm.copy()
    torques = []
    for q in angles:
        probe.set_state(q, np.zeros_like(q))
        torques.append(float(np.linalg.norm(factor * probe.data.qfrc_bias)))
    return np.array(torques)


def features(xyz: np.ndarray, angles: np.ndarray, arm: Arm, load_factor: float) -> dict[str, float]:
    """The nine features of one target set (module docstring)."""
    xyz = np.asarray(xyz, dtype=float)
    n = len(xyz)
    cycle = float(np.mean(np.linalg.norm(np.roll(xyz, -1, axis=0) - xyz, axis=1)))
    pairs = [np.linalg.norm(xyz[i] - xyz[j]) for i in range(n) for j in range(n) if i != j]
    pair = float(np.mean(pairs))
    torques = load_torques(arm, angles, load_factor)
    home = arm.copy()
    home.reset()
    limits = arm.joint_limits
    limited = ~np.isnan(limits[:, 0])
    margins = np.minimum(
        angles[:, limited] - limits[limited, 0], limits[limited, 1] - angles[:, limited]
    )
    return {
        "cycle_distance": cycle,
        "pair_distance": pair,
        "distance_ratio": cycle / pair,
        "spread": float(np.sqrt(max(np.linalg.det(np.cov(xyz.T)), 0.0))),
        "height_range": float(np.ptp(xyz[:, 2])),
        "load_torque_mean": float(torques.mean()),
        "load_torque_range": float(np.ptp(torques)),
        "start_distance": float(np.mean(np.linalg.norm(xyz - home.ee_position, axis=1))),
        "limit_margin": float(margins.min()),
    }
