"""The compiled control step computes the Python step's numbers, bit for bit.

Two loops are built alike; one reaches with :class:`CompiledStep`, the other with
:meth:`ClosedLoop.step` (``compiled=False``). After the same reaches, everything that
changed must be equal: the reach outcomes, MuJoCo's state and controls, the network's
weights, voltages, filters and spike counts, its activity counters and the last u_adapt.
"""

import math

import numpy as np
import pytest
from stand_ins import StepLog

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.adaptation.integral import IntegralTerm
from neuroarm.adaptation.scaling import InputScaling, joint_range_scaling
from neuroarm.adaptation.sphere_maps import SCT, TFWW
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import ExtraGravity, NoLoad, PointMass
from neuroarm.task.compiled_step import CompiledStep, control_step
from neuroarm.task.loop import Adapter, ClosedLoop

JOINTS = np.arange(5)
# the home pose's angles and zero speeds at the cube's centre, as a calibration gives
MEANS = np.array([2.0, 3.1, 1.6, 4.7, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
VARIANCES = np.array([0.5, 0.5, 0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0])
OFFSETS = [np.array([0.08, -0.05, 0.06]), np.array([-0.1, 0.04, -0.03]), np.array([0.0, 0.1, 0.0])]


def make_loop(load, compiled, precision=64, clip=None, backend="fused", input_map=SCT):
    arm = Arm.load("jaco2")
    network = DynamicsAdaptation(
        10, 5, 200, 2, learning_rate=1e-3, seed=3, backend=backend, precision=precision
    )
    scaling = InputScaling(MEANS, VARIANCES, input_map)
    adapter = Adapter(network, JOINTS, scaling)
    return ClosedLoop(
        arm,
        OSC(arm),
        load,
        adapter,
        max_joint_speed=math.inf,
        training_signal_clip=clip,
        compiled=compiled,
    )


def reach_all(loop):
    home = loop.arm.ee_position
    return [loop.reach(home + offset, 400, 0.01) for offset in OFFSETS]


def assert_same(fast, slow):
    for name in ("qpos", "qvel", "ctrl", "qfrc_bias", "xpos"):
        np.testing.assert_array_equal(getattr(fast.arm.data, name), getattr(slow.arm.data, name))
    a, b = fast.adapter.network, slow.adapter.network
    for key, value in a.state().items():
        np.testing.assert_array_equal(value, b.state()[key], err_msg=key)
    np.testing.assert_array_equal(a.simulator.spike_count, b.simulator.spike_count)
    fast_activity, slow_activity = a.activity(), b.activity()
    assert fast_activity.steps == slow_activity.steps
    assert fast_activity.weight_updates == slow_activity.weight_updates
    np.testing.assert_array_equal(fast_activity.spikes_per_neuron, slow_activity.spikes_per_neuron)
    np.testing.assert_array_equal(fast.last_adapt, slow.last_adapt)
    np.testing.assert_array_equal(fast.controller.training_signal, slow.controller.training_signal)


@pytest.mark.parametrize(
    "load, precision, clip",
    [
        (ExtraGravity(4.0), 64, None),
        (ExtraGravity(4.0), 32, None),
        (ExtraGravity(4.0), 64, 0.5),  # the clip acts: the OSC's signal exceeds 0.5 here
        (PointMass(1.0), 64, None),
        (NoLoad(), 32, 0.5),
    ],
    ids=["gravity-64", "gravity-32", "gravity-clip", "point-mass", "none-32-clip"],
)
def test_compiled_reaches_equal_the_python_steps(load, precision, clip):
    fast = make_loop(load, True, precision, clip)
    slow = make_loop(type(load)(*vars(load).values()), False, precision, clip)
    assert fast.compiled_step is not None and slow.compiled_step is None
    fast_reaches, slow_reaches = reach_all(fast), reach_all(slow)
    assert fast_reaches == slow_reaches
    assert sum(r.steps for r in fast_reaches) > 300, "the reaches take steps"
    assert fast.adapter.network.activity().spikes_per_neuron.sum() > 0, "the network spikes"
    assert_same(fast, slow)


def test_a_learning_rate_set_between_reaches_reaches_the_compiled_kernel():
    """The gate's gain is read at each reach's start: after a reach at rate 0 the
    pending PES update (alpha * gain * error) is zero, and both paths agree."""
    fast, slow = make_loop(ExtraGravity(4.0), True), make_loop(ExtraGravity(4.0), False)
    for loop in (fast, slow):
        loop.reach(loop.arm.ee_position + OFFSETS[0], 200, 0.01)
    assert np.abs(fast.adapter.network.simulator.alpha_error).max() > 0, "it learns"
    for loop in (fast, slow):
        loop.adapter.network.set_learning_rate(0.0)
        loop.reach(loop.arm.ee_position + OFFSETS[1], 200, 0.01)
    assert np.abs(fast.adapter.network.simulator.alpha_error).max() == 0
    assert_same(fast, slow)


def test_a_broken_compiled_step_is_caught():
    """The comparison can fail: the compiled path with the load left out differs."""
    fast, slow = make_loop(ExtraGravity(4.0), True), make_loop(ExtraGravity(4.0), False)
    fast.compiled_step._extra_gravity = False
    assert reach_all(fast) != reach_all(slow) or not np.array_equal(
        fast.arm.data.qpos, slow.arm.data.qpos
    )


class Torque:
    name = "torque"

    def attach(self, arm):
        return None

    def torque(self, arm):
        return np.full(arm.n_joints, 0.1)


@pytest.mark.parametrize(
    "loop",
    [
        lambda: make_loop(ExtraGravity(4.0), True, backend="nengo"),
        lambda: make_loop(ExtraGravity(4.0), True, input_map=TFWW),
        lambda: make_loop(Torque(), True),
        lambda: ClosedLoop(
            arm := Arm.load("jaco2"),
            OSC(arm),
            NoLoad(),
            Adapter(IntegralTerm(5, 1.0, 10.0, arm.dt, learning_rate=1.0), JOINTS, None),
            max_joint_speed=math.inf,
        ),
        lambda: ClosedLoop(arm := Arm.load("jaco2"), OSC(arm), NoLoad(), max_joint_speed=math.inf),
    ],
    ids=["nengo-backend", "tfww-map", "other-load", "integral-term", "pd-only"],
)
def test_what_the_compiled_step_does_not_compute_takes_the_python_step(loop):
    assert loop().compiled_step is None


def test_an_observer_takes_the_python_step_and_sees_every_step():
    loop = make_loop(ExtraGravity(4.0), True)
    seen = []
    reach = loop.reach(loop.arm.ee_position + OFFSETS[0], 50, 0.0, observe=seen.append)
    assert reach.steps == 50 and len(seen) == 50


def test_applies_names_the_default_loop():
    assert CompiledStep.applies(make_loop(ExtraGravity(4.0), False))


def test_the_compiled_steps_first_call_is_not_timed():
    """It compiles control_step in the process (seconds): counted, not timed; every
    later step, in this reach and the next, is timed."""
    loop = make_loop(ExtraGravity(4.0), True)
    log = StepLog()
    loop.adapter.network.simulator.chooser = log
    first = loop.reach(loop.arm.ee_position + OFFSETS[0], 5, 0.0)
    second = loop.reach(loop.arm.ee_position + OFFSETS[1], 5, 0.0)
    assert first.steps == second.steps == 5
    assert log.calls == ["untimed"] + ["timed"] * 9


def joint_range_loop(compiled, bounds=(0.3, 0.3, 0.3, 0.3, 0.3)):
    """A loop under the joint_range scaling, with velocity bounds small enough to clip."""
    arm = Arm.load("jaco2")
    network = DynamicsAdaptation(10, 5, 200, 2, learning_rate=1e-3, seed=3, backend="fused")
    scaling = joint_range_scaling(
        arm.home_q[JOINTS], arm.joint_limits[JOINTS], np.array(bounds), SCT, range_margin=0.1
    )
    adapter = Adapter(network, JOINTS, scaling)
    return ClosedLoop(
        arm, OSC(arm), ExtraGravity(4.0), adapter, max_joint_speed=math.inf, compiled=compiled
    )


def test_compiled_reaches_equal_the_python_steps_under_joint_range():
    fast, slow = joint_range_loop(True), joint_range_loop(False)
    assert fast.compiled_step is not None and slow.compiled_step is None
    fast_reaches, slow_reaches = reach_all(fast), reach_all(slow)
    assert fast_reaches == slow_reaches  # the clipped-step counts too
    assert any(r.clipped_steps for r in fast_reaches), "the small bounds clip"
    assert all(r.angle_clipped_steps == 0 for r in fast_reaches)
    assert_same(fast, slow)


def test_compiling_first_changes_no_number_and_leaves_nothing_to_compile():
    warmed, cold = joint_range_loop(True), joint_range_loop(True)
    warmed.compiled_step.compile()
    signatures = len(control_step.signatures)
    assert warmed.compiled_step.compile() < 1.0, "compiled once per process"
    assert reach_all(warmed) == reach_all(cold)
    assert_same(warmed, cold)
    assert len(control_step.signatures) == signatures, "the reaches compiled nothing more"


WARM_START = """
import time, numpy as np
from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.adaptation.scaling import InputScaling
from neuroarm.adaptation.sphere_maps import SCT
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm
from neuroarm.plant.loads import ExtraGravity
from neuroarm.task.compiled_step import control_step
from neuroarm.task.loop import Adapter, ClosedLoop
arm = Arm.load("jaco2")
network = DynamicsAdaptation(10, 5, 200, 2, learning_rate=1e-3, seed=3, backend="fused")
scaling = InputScaling(np.full(10, 0.5), np.ones(10), SCT)
loop = ClosedLoop(arm, OSC(arm), ExtraGravity(4.0), Adapter(network, np.arange(5), scaling),
                  max_joint_speed=float("inf"), compiled=True)
loop.compiled_step.compile()
print(sum(control_step.stats.cache_misses.values()), sum(control_step.stats.cache_hits.values()))
"""


def test_a_second_process_loads_the_control_step_from_the_disk_cache(tmp_path):
    """The control step (with the sct map's betaincinv passed in, not named) is cached
    on disk: in a fresh cache directory the first process compiles it (one miss), the
    second loads it (one hit, no miss)."""
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    counts = []
    for _ in range(2):
        done = subprocess.run([sys.executable, "-c", WARM_START], env=env, check=True,
                              capture_output=True, text=True)  # fmt: skip
        counts.append(tuple(int(n) for n in done.stdout.split()[-2:]))
    assert counts == [(1, 0), (0, 1)]


class DelegatingController:
    """A Controller that is not an OSC: it delegates to one and counts its calls."""

    def __init__(self, osc: OSC) -> None:
        self.osc, self.calls = osc, 0

    @property
    def training_signal(self) -> np.ndarray:
        return self.osc.training_signal

    def generate(self, q: np.ndarray, dq: np.ndarray, target: np.ndarray) -> np.ndarray:
        self.calls += 1
        return self.osc.generate(q, dq, target)


def test_another_controller_drives_the_loop_through_the_python_step():
    osc_loop = make_loop(ExtraGravity(factor=2.0), compiled=True)
    arm = Arm.load("jaco2")
    network = DynamicsAdaptation(
        10, 5, 200, 2, learning_rate=1e-3, seed=3, backend="fused", precision=64
    )
    controller = DelegatingController(OSC(arm))
    adapter = Adapter(network, JOINTS, InputScaling(MEANS, VARIANCES, SCT))
    other = ClosedLoop(arm, controller, ExtraGravity(factor=2.0), adapter, max_joint_speed=math.inf)
    assert osc_loop.compiled_step is not None and other.compiled_step is None
    reaches = reach_all(other)
    assert reaches == reach_all(osc_loop)
    assert controller.calls == sum(r.steps for r in reaches), "one generate call per step"
    assert_same(other, osc_loop)
