"""The shipped Jaco2 model against the numbers of REPRODUCTION.md §9, and Arm's quantities."""

import mujoco
import numpy as np
import pytest

from neuroarm.plant.arm import Arm

# body: (pos in parent, inertial pos, mass, diag inertia, joint axis, joint ref, range)
JACO2_TABLE = {
    "link1": ((0, 0, 0.157), (-0.000042, -0.001285, 0.112784), 0.754, 0.3, (0, 0, -1), 0.0, None),
    "link2": (
        (0, 0.0016, 0.1186),
        (0.000014, 0.009353, 0.329006),
        1.010,
        0.3,
        (0, -1, 0),
        3.14,
        (0.872665, 5.41052),
    ),
    "link3": (
        (0, 0, 0.410),
        (-0.000039, -0.018069, 0.15327),
        0.559,
        0.275,
        (0, 1, 0),
        3.14,
        (0.331613, 5.95157),
    ),
    "link4": ((0, -0.0115, 0.2072), (0, 0.032302, 0.059705), 0.417, 0.175, (0, 0, -1), 0.0, None),
    "link5": (
        (0, 0.037, 0.0641),
        (0, 0.035545, 0.057833),
        0.417,
        0.175,
        (0, -1.9, -1.1),
        0.0,
        None,
    ),
    "link6": (
        (0, 0.037, 0.0641),
        (0.00003, -0.00684, 0.08222),
        0.727,
        0.025,
        (0, 0, -1),
        0.0,
        None,
    ),
}
BASE_POS = (0, 0, 0)
EE_POS = (0, 0, 0.12)
START = np.array([2.0, 3.14, 1.57, 4.71, 0.0, 3.04])


def rotation(axis, angle):
    """Rodrigues' rotation matrix about a (not necessarily unit) axis."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * cross + (1 - np.cos(angle)) * cross @ cross


def table_forward_kinematics(q):
    """End-effector position from the spec table alone: a chain of hinges."""
    rot, pos = np.eye(3), np.asarray(BASE_POS, float)
    for (offset, _, _, _, axis, ref, _), angle in zip(JACO2_TABLE.values(), q, strict=True):
        pos = pos + rot @ np.asarray(offset, float)
        rot = rot @ rotation(axis, angle - ref)
    return pos + rot @ np.asarray(EE_POS, float)


@pytest.fixture
def jaco2():
    return Arm.load("jaco2")


def test_masses_inertials_and_joints_match_the_spec_table(jaco2):
    model = jaco2.model
    assert model.body("base_link").mass[0] == pytest.approx(1.226)
    assert model.body("EE").mass[0] == 0.0
    for index, (name, (offset, ipos, mass, inertia, axis, ref, limits)) in enumerate(
        JACO2_TABLE.items()
    ):
        body = model.body(name)
        np.testing.assert_allclose(body.pos, offset, atol=1e-12)
        np.testing.assert_allclose(body.ipos, ipos, atol=1e-12)
        assert body.mass[0] == pytest.approx(mass)
        np.testing.assert_allclose(body.inertia, [inertia] * 3, rtol=1e-12)
        joint = model.joint(f"joint{index}")
        np.testing.assert_allclose(joint.axis, np.array(axis) / np.linalg.norm(axis), atol=1e-12)
        assert joint.qpos0[0] == pytest.approx(ref)
        if limits is None:
            assert not joint.limited[0]
        else:
            assert joint.limited[0]
            np.testing.assert_allclose(joint.range, limits)
    assert model.nu == 6
    np.testing.assert_array_equal(model.actuator_trnid[:, 0], np.arange(6))
    assert model.opt.timestep == 0.001


def test_start_pose_and_end_effector_follow_the_table(jaco2):
    np.testing.assert_allclose(jaco2.data.qpos, START)
    np.testing.assert_array_equal(jaco2.data.qvel, np.zeros(6))
    np.testing.assert_allclose(jaco2.ee_position, table_forward_kinematics(START), atol=1e-12)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = START + rng.uniform(-1, 1, 6)
        np.testing.assert_allclose(
            jaco2.forward_kinematics(q), table_forward_kinematics(q), atol=1e-12
        )


def test_jacobian_is_the_derivative_of_the_end_effector_position(jaco2):
    rng = np.random.default_rng(2)
    q = START + rng.uniform(-0.5, 0.5, 6)
    jaco2.set_state(q, np.zeros(6))
    eps = 1e-6
    numeric = np.column_stack(
        [
            (jaco2.forward_kinematics(q + eps * e) - jaco2.forward_kinematics(q - eps * e))
            / (2 * eps)
            for e in np.eye(6)
        ]
    )
    np.testing.assert_allclose(jaco2.jacobian(), numeric, atol=1e-8)


def test_inertia_and_gravity_are_mujocos(jaco2):
    rng = np.random.default_rng(3)
    jaco2.set_state(START + rng.uniform(-0.5, 0.5, 6), rng.normal(size=6))
    mass = jaco2.inertia()
    np.testing.assert_allclose(mass, mass.T, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(mass) > 0)
    # at rest, g(q) = sum over bodies of J_com^T m g_world (independently of qfrc_bias)
    jaco2.set_state(jaco2.data.qpos.copy(), np.zeros(6))
    expected = np.zeros(6)
    jacp = np.zeros((3, jaco2.model.nv))
    for body in range(1, jaco2.model.nbody):
        mujoco.mj_jacBodyCom(jaco2.model, jaco2.data, jacp, None, body)
        expected += jaco2.model.body_mass[body] * jacp.T @ jaco2.model.opt.gravity
    np.testing.assert_allclose(jaco2.gravity(), expected, rtol=1e-12, atol=1e-12)


def test_split_step_equals_mj_step(jaco2):
    reference = mujoco.MjData(jaco2.model)
    mujoco.mj_resetDataKeyframe(jaco2.model, reference, jaco2.home_key_id)
    rng = np.random.default_rng(4)
    for _ in range(200):
        torque = rng.normal(scale=2.0, size=6)
        reference.ctrl[:] = torque
        mujoco.mj_step(jaco2.model, reference)
        jaco2.step(torque)
    np.testing.assert_array_equal(jaco2.data.qpos, reference.qpos)
    np.testing.assert_array_equal(jaco2.data.qvel, reference.qvel)


def test_twolink_is_a_second_arm_with_two_joints():
    arm = Arm.load("twolink")
    assert arm.n_joints == 2
    assert arm.jacobian().shape == (3, 2)
    np.testing.assert_allclose(arm.data.qpos, [0.4, 0.8])
    # planar in x-z: no motion along y
    np.testing.assert_allclose(arm.jacobian()[1], 0.0, atol=1e-15)


def test_unknown_model_names_the_shipped_ones():
    with pytest.raises(ValueError, match="shipped models: jaco2, twolink"):
        Arm.load("ur5")


def test_mujoco_warnings_are_reported(jaco2):
    assert jaco2.warnings() == {}
    jaco2.step(np.full(6, np.nan))
    assert "BADCTRL" in jaco2.warnings()
