"""The closed loop's control step as one compiled call between MuJoCo's own C calls.

:meth:`ClosedLoop.step <neuroarm.task.loop.ClosedLoop.step>` calls the OSC, the input
map, the network, the load and MuJoCo one Python call at a time, and at 5 x 5000
neurons that calling costs about as much as the work of everything but the network
(``benchmarks/results/loop_profile.md``). :class:`CompiledStep` does the same step as

    mj_jac, mj_fullM                       MuJoCo (C)
    control_step                          one compiled call: the OSC law, the adapted
                                           joints' training signal (clipped if set), the
                                           unit cube and nengo's sct map, the fused
                                           network kernel, u[adapted] += u_adapt, the
                                           extra-gravity load, ctrl = u
    mj_step2, mj_step1                     MuJoCo (C)

calling the very compiled functions the Python step calls (``osc_law``, ``fill_unit_cube``,
``sct_map``, ``fused_step``) on the same arrays, and doing the few operations between them
(indexing, negation, the clip, the sums) element by element in the order numpy does
them. So every number is the Python step's, bit for bit (``tests/task/test_compiled_step.py``
compares both over whole reaches, at 64 and 32 bits, with each load and with the
clip); only the time differs.

It applies where that equality is tested: the OSC, the fused backend with the sct map, and a
load that is none, extra gravity or a point mass, with no per-step observer.
Everything else (the nengo backend, the tfww map, the integral term, PD only, another
load, recording trajectories) takes the Python step.
"""

from __future__ import annotations

import time

import mujoco
import numba
import numpy as np

from neuroarm.adaptation.dynamics import DynamicsAdaptation
from neuroarm.adaptation.fused_kernel import fused_step
from neuroarm.adaptation.scaling import fill_unit_cube
from neuroarm.adaptation.sphere_maps import BETAINCINV, SCT, sct_map
from neuroarm.control.osc import OSC, osc_law
from neuroarm.plant.loads import ExtraGravity, NoLoad, PointMass

NO_CLIP = -1.0  # the clip argument when the loop clips nothing


@numba.njit(cache=True)
def control_step(
    jac, mass, qpos, qvel, ee_position, target, qfrc_bias, kp, kv, vmax, null_kd,
    torque, training_signal, joints, clip, means, variances, periodic, cube, clips, sphere,
    betaincinv, enc, bias, voltage, refractory, pre, weights, alpha_error, input_state,
    spikes, rare, partial_weighted, lif, synapses, error_state, output_state, x,
    minus_training, gain, alpha, output, spike_count, extra_gravity, load_factor, ctrl,
):  # fmt: skip
    """One control step up to MuJoCo's: writes the torques [N m] into ``ctrl``.

    ``extra_gravity``: whether the load adds ``load_factor`` * g to the torques;
    ``clip``: the training signal's clip [N m], :data:`NO_CLIP` for none; ``clips``: the
    input's clipping counters (:func:`~neuroarm.adaptation.scaling.fill_unit_cube`);
    ``betaincinv``: scipy's, passed on to ``sct_map``
    (:data:`~neuroarm.adaptation.sphere_maps.BETAINCINV`), so this is cached on disk too.
    """
    osc_law(
        jac, mass, qvel, ee_position - target, qfrc_bias, kp, kv, vmax, null_kd,
        torque, training_signal,
    )  # fmt: skip
    n = len(joints)
    q = np.empty(n)
    dq = np.empty(n)
    for i in range(n):
        q[i] = qpos[joints[i]]
        dq[i] = qvel[joints[i]]
        train = training_signal[joints[i]]
        if clip != NO_CLIP:  # np.clip's result, NaN kept
            if train > clip:
                train = clip
            elif train < -clip:
                train = -clip
        minus_training[i] = -train  # cast to the network's precision, as numpy's copy
    fill_unit_cube(q, dq, means, variances, periodic, cube, clips)
    sct_map(cube, sphere, betaincinv)
    for i in range(len(sphere)):
        x[i] = sphere[i]
    fused_step(
        enc, bias, voltage, refractory, pre, weights, alpha_error, input_state, spikes,
        rare, partial_weighted, lif, synapses, error_state, output_state, x,
        minus_training, gain, alpha, output, spike_count,
    )  # fmt: skip
    for i in range(n):
        torque[joints[i]] += output[i]
    if extra_gravity:
        for i in range(len(torque)):
            torque[i] += load_factor * -qfrc_bias[i]
    for i in range(len(torque)):
        ctrl[i] = torque[i]


class CompiledStep:
    """Steps one closed loop with :func:`control_step` (see the module docstring)."""

    def __init__(self, loop) -> None:
        if not self.applies(loop):
            raise ValueError("CompiledStep: this loop takes the Python step (see applies)")
        self.loop = loop
        arm, adapter = loop.arm, loop.adapter
        self.network: DynamicsAdaptation = adapter.network
        self.simulator = self.network.simulator
        nv = arm.model.nv
        self._jac = np.zeros((3, nv))
        self._mass = np.zeros((nv, nv))
        self._torque = np.empty(nv)
        self._cube = np.empty(adapter.scaling.n_input)
        self._sphere = np.empty(adapter.scaling.n_input + 1)
        self._joints = np.ascontiguousarray(adapter.joints, dtype=np.int64)
        scaling = adapter.scaling
        self._means, self._variances, self._periodic = (
            scaling.means,
            scaling.variances,
            scaling.periodic,
        )
        clip = loop.training_signal_clip
        self._clip = NO_CLIP if clip is None else float(clip)
        self._extra_gravity = isinstance(loop.load, ExtraGravity)
        self._load_factor = loop.load.factor if self._extra_gravity else 0.0
        self._timed_before = False  # the first step compiles control_step

    @staticmethod
    def applies(loop) -> bool:
        """Whether this loop's step is one :func:`control_step` computes exactly."""
        adapter = loop.adapter
        return (
            type(loop.controller) is OSC
            and adapter is not None
            and isinstance(adapter.network, DynamicsAdaptation)
            and adapter.network.backend == "fused"
            and adapter.scaling is not None
            and adapter.scaling.input_map == SCT
            and type(loop.load) in (NoLoad, ExtraGravity, PointMass)
        )

    def compile(self) -> float:
        """Compile :func:`control_step` for this loop's argument types by one call on
        copies of every array (the loop's state is not touched); return the seconds it
        took (one step's time once compiled in this process)."""
        started = time.perf_counter()
        arm = self.loop.arm
        ee_position = arm.data.xpos[arm.ee_body_id]
        jac, mass = np.zeros_like(self._jac), np.zeros_like(self._mass)
        mujoco.mj_jac(arm.model, arm.data, jac, None, ee_position, arm.ee_body_id)  # reads
        mujoco.mj_fullM(arm.model, arm.data, mass)  # only reads the state
        copies = [a.copy() if isinstance(a, np.ndarray) else a
                  for a in self._arguments(ee_position.copy())]  # fmt: skip
        control_step(jac, mass, *copies)
        self._timed_before = True  # the compile is done: every later call is a step
        return time.perf_counter() - started

    def _arguments(self, target: np.ndarray) -> tuple:
        """The arguments of :func:`control_step` after the Jacobian and mass matrix."""
        arm, osc, sim = self.loop.arm, self.loop.controller, self.simulator
        data = arm.data
        ee_position = data.xpos[arm.ee_body_id]
        gain = sim.dtype.type(sim.io.learning_gain)
        return (
            data.qpos, data.qvel, ee_position, target, data.qfrc_bias,
            osc.kp, osc.kv, osc.vmax, osc.null_kd, self._torque, osc.training_signal,
            self._joints, self._clip, self._means, self._variances, self._periodic,
            self._cube, self.loop.input_clips, self._sphere, BETAINCINV,
            sim.enc, sim.bias, sim.voltage, sim.refractory, sim.pre, sim.decoders,
            sim.alpha_error, sim.input_state, sim.spiked, sim.rare, sim.partial_weighted,
            sim.lif, sim.synapses, sim.error_state, sim.output_state, sim.kernel_x,
            sim.kernel_minus_training, gain, sim.alpha, sim.io.output, sim.spike_count,
            self._extra_gravity, self._load_factor, data.ctrl,
        )  # fmt: skip

    def reach_steps(self, target: np.ndarray):
        """A generator: each ``next`` advances the arm one step towards ``target``.

        The arguments that change only between reaches (the learning gate's gain) are
        read when it starts, so a phase's learning rate is set before the reach.
        """
        arm, sim = self.loop.arm, self.simulator
        model, data = arm.model, arm.data
        ee_id = arm.ee_body_id
        ee_position = data.xpos[ee_id]
        chooser = sim.chooser
        jac, mass = self._jac, self._mass
        arguments = self._arguments(target)
        while True:
            mujoco.mj_jac(model, data, jac, None, ee_position, ee_id)
            mujoco.mj_fullM(model, data, mass)
            if chooser is None:
                control_step(jac, mass, *arguments)
            elif not self._timed_before:  # the first call compiles (seconds): not a step time
                control_step(jac, mass, *arguments)
                chooser.count_untimed()
                self._timed_before = True
            else:
                started = time.perf_counter()
                control_step(jac, mass, *arguments)
                chooser.record(time.perf_counter() - started)
            mujoco.mj_step2(model, data)
            mujoco.mj_step1(model, data)
            yield

    def finish(self, steps: int) -> None:
        """After a reach of ``steps`` steps: the network's counters and the loop's last
        u_adapt, as the Python step leaves them."""
        self.network.count_steps(steps)
        self.loop.last_adapt = self.simulator.io.output.copy()
