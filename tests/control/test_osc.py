"""The OSC against an independent computation of the formulas of REPRODUCTION.md §3."""

import numpy as np
import pytest

from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm


def reference_osc(jac, mass, g, dq, x, target, kp, kv, vmax, kd):
    """The same law written differently: solves instead of inverses, explicit projector."""
    lam_inv = jac @ np.linalg.solve(mass, jac.T)
    if abs(np.linalg.det(lam_inv)) < 1e-3:
        w, v = np.linalg.eigh(lam_inv)
        keep = w > 1e-4 * w.max()
        mx = (v[:, keep] / w[keep]) @ v[:, keep].T
    else:
        mx = np.linalg.solve(lam_inv, np.eye(3))
    e = x - target
    if np.linalg.norm(e) > vmax * kv / kp:
        u_task = kv * vmax * e / np.linalg.norm(e)
    else:
        u_task = kp * e
    train = -kv * mass @ dq - jac.T @ mx @ u_task
    jbar = np.linalg.solve(mass, jac.T) @ mx
    projector = np.eye(len(dq)) - jac.T @ jbar.T
    return train - g + projector @ (mass @ (-kd * dq)), train


def random_state(arm, rng, speed=1.0):
    q = arm.home_q + rng.uniform(-0.6, 0.6, arm.n_joints)
    dq = rng.normal(scale=speed, size=arm.n_joints)
    arm.set_state(q, dq)


@pytest.mark.parametrize("offset", [0.01, 0.3], ids=["linear", "velocity-limited"])
def test_osc_matches_the_formulas_on_random_jaco2_states(offset):
    arm = Arm.load("jaco2")
    osc = OSC(arm)
    assert osc.kv == pytest.approx(20.0)
    rng = np.random.default_rng(0)
    saturated = 0
    for _ in range(50):
        random_state(arm, rng)
        direction = rng.normal(size=3)
        target = arm.ee_position + offset * direction / np.linalg.norm(direction)
        saturated += offset > osc.vmax * osc.kv / osc.kp
        u = osc.generate(arm.q, arm.dq, target)
        expected_u, expected_train = reference_osc(
            arm.jacobian(),
            arm.inertia(),
            arm.gravity(),
            arm.data.qvel,
            arm.ee_position,
            target,
            200.0,
            20.0,
            0.5,
            10.0,
        )
        np.testing.assert_allclose(u, expected_u, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(osc.training_signal, expected_train, rtol=1e-9, atol=1e-9)
    # 0.3 m is beyond vmax * kv / kp = 0.05 m, 0.01 m within it
    assert saturated == (50 if offset > 0.05 else 0)


def test_velocity_limit_caps_the_task_force():
    """Far from the target the task-space error is clipped to vmax / (kp / kv)."""
    arm = Arm.load("jaco2")
    osc = OSC(arm)
    near = osc.generate(arm.q, arm.dq, arm.ee_position + np.array([0.1, 0, 0]))
    far = osc.generate(arm.q, arm.dq, arm.ee_position + np.array([1.0, 0, 0]))
    np.testing.assert_allclose(near, far, rtol=1e-12)


def test_pinv_fallback_on_the_planar_arm():
    """The planar arm's 3x3 J M^-1 J^T has rank 2: the pinv branch must be taken."""
    arm = Arm.load("twolink")
    osc = OSC(arm, kp=50.0, kv=7.0, vmax=0.3, null_kd=2.0)
    rng = np.random.default_rng(1)
    for _ in range(20):
        random_state(arm, rng)
        jac, mass = arm.jacobian(), arm.inertia()
        assert abs(np.linalg.det(jac @ np.linalg.solve(mass, jac.T))) < 1e-3
        target = arm.ee_position + np.array([0.03, 0.0, -0.02])
        expected_u, expected_train = reference_osc(
            jac, mass, arm.gravity(), arm.data.qvel, arm.ee_position, target, 50.0, 7.0, 0.3, 2.0
        )
        np.testing.assert_allclose(
            osc.generate(arm.q, arm.dq, target), expected_u, rtol=1e-9, atol=1e-9
        )
        np.testing.assert_allclose(osc.training_signal, expected_train, rtol=1e-9, atol=1e-9)


def test_at_rest_on_target_the_osc_only_compensates_gravity():
    arm = Arm.load("jaco2")
    u = OSC(arm).generate(arm.q, arm.dq, arm.ee_position)
    np.testing.assert_allclose(u, -arm.gravity(), atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"kp": 0.0}, "OSC: kp=0.0 is not allowed: a number > 0"),
        ({"vmax": -1.0}, "vmax=-1.0"),
        ({"null_kd": -1.0}, "null_kd=-1.0"),
        ({"kp": float("nan")}, "kp=nan is not allowed"),
    ],
)
def test_bad_gains_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        OSC(Arm.load("jaco2"), **kwargs)


def test_a_state_given_is_the_state_set_bit_for_bit():
    """generate(q, dq, target) at a state the arm is not in equals setting the arm to it
    and asking at its own state, to the last bit; and it leaves the arm as it was."""
    rng = np.random.default_rng(7)
    given, moved = Arm.load("jaco2"), Arm.load("jaco2")
    given_osc, moved_osc = OSC(given), OSC(moved)
    for _ in range(20):
        q = given.home_q + rng.uniform(-0.5, 0.5, given.n_joints)
        dq = rng.uniform(-1.0, 1.0, given.n_joints)
        target = given.forward_kinematics(q) + rng.uniform(-0.2, 0.2, 3)
        before = given.get_state()["physics"].copy()
        u = given_osc.generate(q, dq, target)
        assert np.array_equal(given.get_state()["physics"], before), "the arm was touched"
        moved.set_state(q, dq)
        np.testing.assert_array_equal(u, moved_osc.generate(moved.q, moved.dq, target))
        np.testing.assert_array_equal(given_osc.training_signal, moved_osc.training_signal)
