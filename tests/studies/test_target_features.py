"""The target-set features (target_sets_rule.md), by hand on small sets."""

import mujoco
import numpy as np
import pytest

from neuroarm.config.arm_checks import checked_arm
from neuroarm.plant.arm import Arm
from neuroarm.studies.target_sets.features import drawn_targets, features, load_torques

# a 1 x 1 square in the plane z = 0.5 (m): cycle edges 1, 1, 1, 1; pairs: 8 edges of 1 and
# 4 diagonals of sqrt(2) over 12 ordered pairs
SQUARE = np.array([[0, 0, 0.5], [1, 0, 0.5], [1, 1, 0.5], [0, 1, 0.5]], dtype=float)


@pytest.fixture(scope="module")
def arm():
    return Arm.load("jaco2")


def test_the_distance_features_of_a_square(arm):
    angles = np.tile(arm.home_q, (4, 1))
    got = features(SQUARE, angles, arm, load_factor=4.0)
    pair = (8 * 1 + 4 * np.sqrt(2)) / 12
    assert got["cycle_distance"] == pytest.approx(1.0)
    assert got["pair_distance"] == pytest.approx(pair)
    assert got["distance_ratio"] == pytest.approx(1.0 / pair)
    assert got["height_range"] == pytest.approx(0.0)
    assert got["spread"] == pytest.approx(0.0, abs=1e-12), "a flat set has no volume"
    assert got["load_torque_range"] == pytest.approx(0.0), "the same pose four times"


def test_the_load_torque_is_the_gravity_torque_times_the_factor(arm):
    """Against sum_b J_com,b^T m_b g at rest, computed here from MuJoCo's body Jacobians."""
    q = arm.home_q + 0.3
    data = mujoco.MjData(arm.model)
    data.qpos[:] = q
    mujoco.mj_forward(arm.model, data)
    gravity = np.zeros(arm.model.nv)
    jacp = np.zeros((3, arm.model.nv))
    for body in range(1, arm.model.nbody):
        mujoco.mj_jacBodyCom(arm.model, data, jacp, None, body)
        gravity += arm.model.body_mass[body] * jacp.T @ arm.model.opt.gravity
    [got] = load_torques(arm, q[None], factor=4.0)
    assert got == pytest.approx(4.0 * np.linalg.norm(gravity), rel=1e-10)


def test_the_limit_margin_is_the_closest_approach_to_a_limit(arm):
    limits = arm.joint_limits
    joint = int(np.flatnonzero(~np.isnan(limits[:, 0]))[0])
    q = arm.home_q.copy()
    q[joint] = limits[joint, 0] + 0.05
    got = features(SQUARE[:2], np.stack([arm.home_q, q]), arm, 4.0)["limit_margin"]
    assert got == pytest.approx(0.05)


def test_the_targets_are_the_runs_own(tiny_config):
    cfg = tiny_config("task.target_seed=5")
    xyz, angles = drawn_targets(cfg, Arm.load("jaco2"))
    np.testing.assert_array_equal(xyz, checked_arm(cfg).targets)
    assert angles.shape == (len(xyz), 6)
