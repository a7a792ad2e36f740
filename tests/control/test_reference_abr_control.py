"""neuroarm against abr_control, the paper's controller library, on numbers it computed.

``tests/data/abr_control/`` holds inputs and abr_control's outputs (no code; its README
says where they come from). Each test rebuilds the same object in neuroarm from those
inputs alone and compares:

- the adaptive network (abr_control's ``DynamicsAdaptation``, one ensemble of 400 LIF
  neurons) on a 3000-step learning stream and a 2000-step forward stream, with both
  backends: outputs, final weights, spikes per neuron, and nengo's built gains and biases;
- the OSC with its null-space damping on 200 states of neuroarm's Jaco2: torque and
  training signal;
- the Jaco2 model on 100 states: M, bias forces, gravity, EE position and Jacobian.

The tolerances are the worst differences measured when the fixtures were made, rounded
up to the next power of ten, so a change of any constant, gain or body fails here.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from neuroarm.adaptation import DynamicsAdaptation, InterceptTriangle
from neuroarm.control.osc import OSC
from neuroarm.plant.arm import Arm

DATA = Path(__file__).parents[1] / "data" / "abr_control"
NETWORK = np.load(DATA / "network.npz")


def reference_network(backend: str, stream: str) -> DynamicsAdaptation:
    """abr_control's ensemble of network.npz, built by neuroarm from the file alone."""
    f = NETWORK
    forward = stream == "forward"
    return DynamicsAdaptation(
        n_input=f["n_input"].item() - 1,  # neuroarm counts the inputs before the sphere map
        n_output=f["n_output"].item(),
        n_neurons=f["n_neurons"].item(),
        n_ensembles=1,
        learning_rate=f["forward_pes_learning_rate" if forward else "pes_learning_rate"].item(),
        seed=f["seed"].item(),
        dt=f["dt"].item(),
        radius=f["radius"].item(),
        intercepts=[f["intercepts"]],
        encoders=[f["encoders"]],
        intercept_triangle=InterceptTriangle(*f["intercept_triangle"]),
        max_rates=[f["max_rates"]],
        initial_voltage=[f["initial_voltage"]],
        initial_refractory_time=[f["initial_refractory_time"]],
        initial_weights=[f["forward_weights"]] if forward else None,
        tau_input=f["tau_input"].item(),
        tau_output=f["tau_output"].item(),
        tau_training=f["tau_training"].item(),
        pes_pre_synapse=f["pes_pre_synapse"].item(),
        tau_rc=f["tau_rc"].item(),
        tau_ref=f["tau_ref"].item(),
        backend=backend,
    )


def test_the_fixtures_name_their_provenance():
    meta = json.loads(str(NETWORK["meta"]))
    assert meta["abr_control_commit"] == "0f6e47641d9299422fc24e09ee1445877c235cdc"
    assert meta["versions"]["nengo"] == "4.1.0"


@pytest.mark.parametrize("backend", ["nengo", "fused"])
@pytest.mark.parametrize("stream", ["learn", "forward"])
def test_the_network_equals_abr_controls_dynamics_adaptation(backend, stream):
    f = NETWORK
    network = reference_network(backend, stream)
    outputs = np.array(
        [
            network.step(x, training)
            for x, training in zip(f[f"{stream}_x"], f[f"{stream}_training"], strict=True)
        ]
    )
    expected = f[f"{stream}_output"]
    scale = np.abs(expected).max()
    # measured: nengo 0; fused 2.4e-16 (learn) and 4.8e-16 (forward) of max |output|
    tolerance = 0.0 if backend == "nengo" else 1e-15
    assert np.abs(outputs - expected).max() <= tolerance * scale
    spikes = network.activity().spikes_per_neuron
    np.testing.assert_array_equal(spikes, f[f"{stream}_spike_count"])
    final = f["learn_final_weights"] if stream == "learn" else f["forward_weights"]
    np.testing.assert_allclose(network.weights[0], final, rtol=0, atol=1e-15 * np.abs(final).max())
    assert spikes.sum() > 10_000, "the streams drive the ensemble"


def test_nengo_builds_the_references_gains_and_biases():
    network = reference_network("nengo", "learn")
    built = network.simulator.simulator.data[network.net.ensembles[0]]
    # LIF.gain_bias calls np.exp, whose SIMD kernels depend on the CPU (numpy dispatches
    # AVX512F and AVX2 versions that differ in the last bit for some arguments): equal
    # where the reference's numbers were made, 13 of 400 gains off by 4.4e-15 relative
    # on an AVX2 machine (AMD EPYC, numpy 2.4.6), and 3 biases (1 - gain * intercept,
    # which cancels) by up to 3.3e-15 absolute. A gain built another way (the rates or
    # intercepts not the reference's) is off by far more.
    np.testing.assert_allclose(built.gain, NETWORK["built_gain"], rtol=1e-14, atol=0)
    bias = NETWORK["built_bias"]
    np.testing.assert_allclose(built.bias, bias, rtol=0, atol=1e-14 * np.abs(bias).max())


def test_without_the_references_ensemble_the_output_differs():
    """The test above can fail: the default max rates and voltages (drawn from the seed)
    give another output on the same stream."""
    f = NETWORK
    network = DynamicsAdaptation(
        10, 5, 400, n_ensembles=1, learning_rate=f["pes_learning_rate"].item(),
        seed=f["seed"].item(), radius=f["radius"].item(), intercepts=[f["intercepts"]],
        encoders=[f["encoders"]], backend="nengo",
    )  # fmt: skip
    outputs = np.array(
        [network.step(x, t) for x, t in zip(f["learn_x"], f["learn_training"], strict=True)]
    )
    assert np.abs(outputs - f["learn_output"]).max() > 1e-3


OSC_DATA = np.load(DATA / "osc.npz")


@pytest.fixture(scope="module")
def osc_outputs() -> tuple[np.ndarray, np.ndarray]:
    f = OSC_DATA
    arm = Arm.load("jaco2")
    osc = OSC(arm, kp=f["kp"].item(), kv=f["kv"].item(), vmax=f["vmax_xyz"].item(),
              null_kd=f["null_kv"].item())  # fmt: skip
    torques, signals = [], []
    for q, dq, target in zip(f["q"], f["dq"], f["target"], strict=True):
        # as abr_control's generate(q, dq, target): the state given, the arm left at home
        torques.append(osc.generate(q, dq, target))
        signals.append(osc.training_signal.copy())
    return np.array(torques), np.array(signals)


@pytest.mark.parametrize(("ours", "name"), [(0, "u"), (1, "training_signal")])
def test_the_osc_equals_abr_controls_on_every_state(osc_outputs, ours, name):
    """Measured: 2.1e-14 N m, 1.2e-15 of 1 + max |value| of the state."""
    expected = OSC_DATA[name]
    scale = 1.0 + np.abs(expected).max(axis=1, keepdims=True)
    assert (np.abs(osc_outputs[ours] - expected) / scale).max() <= 1e-14


def test_the_osc_states_cover_both_branches_of_the_velocity_limit():
    far = OSC_DATA["far"]
    assert 50 <= far.sum() <= 150


JACO2 = np.load(DATA / "jaco2_dynamics.npz")


def test_the_jaco2_model_equals_the_references():
    f = JACO2
    arm = Arm.load("jaco2")
    for i, (q, dq) in enumerate(zip(f["q"], f["dq"], strict=True)):
        arm.set_state(q, dq)
        np.testing.assert_array_equal(arm.inertia(), f["M"][i])
        np.testing.assert_array_equal(arm.data.qfrc_bias, f["qfrc_bias"][i])
        np.testing.assert_array_equal(arm.ee_position, f["ee"][i])
        np.testing.assert_array_equal(arm.jacobian(), f["ee_jacobian"][i])
        arm.set_state(q, np.zeros(6))
        np.testing.assert_array_equal(arm.data.qfrc_bias, f["gravity_bias"][i])
