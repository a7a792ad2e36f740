"""The loads of REPRODUCTION.md §5, acting as MuJoCo sees them and unseen by the OSC."""

import mujoco
import numpy as np
import pytest

from neuroarm.plant.arm import Arm, model_path
from neuroarm.plant.loads import ExtraGravity, NoLoad, PointMass, make_load


@pytest.fixture
def arm():
    arm = Arm.load("jaco2")
    rng = np.random.default_rng(0)
    arm.set_state(arm.home_q + rng.uniform(-0.5, 0.5, 6), rng.normal(size=6))
    return arm


def test_extra_gravity_is_the_arm_under_five_times_gravity(arm):
    """At rest, adding 4 g(q) is MuJoCo's arm under gravity x5: M qacc + 5 b = u equals
    M qacc + b = u - 4 b, so the load's torque is -(b under 5 g - b under g)."""
    arm.set_state(arm.data.qpos.copy(), np.zeros(6))
    heavier = mujoco.MjModel.from_xml_path(str(model_path("jaco2")))
    heavier.opt.gravity[:] = 5 * arm.model.opt.gravity
    data = mujoco.MjData(heavier)
    data.qpos[:] = arm.data.qpos
    mujoco.mj_forward(heavier, data)
    expected = -(data.qfrc_bias - arm.data.qfrc_bias)
    np.testing.assert_allclose(ExtraGravity(4.0).torque(arm), expected, rtol=1e-12, atol=1e-12)
    assert np.abs(expected).max() > 1.0, "the state carries a real gravity torque"


def test_point_mass_is_the_weight_at_the_end_effector_and_not_in_g(arm):
    bias_before = arm.data.qfrc_bias.copy()
    mujoco.mj_forward(arm.model, arm.data)
    free_qacc = arm.data.qacc.copy()
    PointMass(1.0).attach(arm)
    mujoco.mj_forward(arm.model, arm.data)
    np.testing.assert_array_equal(arm.data.qfrc_bias, bias_before)
    generalised = arm.inertia() @ (arm.data.qacc - free_qacc)
    weight = np.array([0.0, 0.0, -9.81])
    np.testing.assert_allclose(generalised, arm.jacobian().T @ weight, atol=1e-9)


def test_no_load_does_nothing(arm):
    assert NoLoad().torque(arm) is None


def test_loads_are_made_by_config_name():
    assert make_load("extra_gravity", factor=2.0).factor == 2.0
    assert make_load("point_mass", mass_kg=0.5).mass_kg == 0.5
    with pytest.raises(
        ValueError, match="load='anvil' is not allowed: one of \\('none', 'extra_gravity'"
    ):
        make_load("anvil")
