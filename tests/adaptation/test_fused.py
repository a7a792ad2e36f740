"""The fused backend against nengo's reference simulator on the same built network."""

import numba
import numpy as np
import pytest
from nengo.builder.learning_rules import SimPES
from stand_ins import inputs, twins

from neuroarm.adaptation import DynamicsAdaptation

# The backends are compared on one fixed stream of sphere points. At 32 bits nengo and
# the fused kernel sum W @ s in different orders, so a neuron within float32 rounding of
# its threshold can spike in one and not the other; this stream (through the tfww map) is
# the one measured without such a flip over 3000 steps, and the 32-bit tests
# (test_precision.py) compare spike trains exactly. Through sct the same walk flips one
# spike at step 1920 or 2521 of two of the three 32-bit cases.


def assert_equivalent_over(reference, fused, steps, seed=0, jump_at=None, switch=None):
    spikes_compared = 0
    for step, (x, training) in enumerate(inputs(steps, seed, jump_at)):
        if switch and step in switch:
            reference.set_learning_rate(switch[step])
            fused.set_learning_rate(switch[step])
        out_ref = reference.step(x, training)
        out_fused = fused.step(x, training)
        ref_spikes = np.concatenate(reference.simulator.spikes)
        np.testing.assert_array_equal(np.concatenate(fused.simulator.spikes), ref_spikes)
        spikes_compared += int(np.count_nonzero(ref_spikes))
        scale = max(np.abs(out_ref).max(), 1e-12)
        np.testing.assert_allclose(out_fused, out_ref, rtol=0, atol=1e-12 * scale)
    for w_fused, w_ref in zip(fused.weights, reference.weights, strict=True):
        scale = max(np.abs(w_ref).max(), 1e-30)
        np.testing.assert_allclose(w_fused, w_ref, rtol=0, atol=1e-12 * scale)
    for v_fused, v_ref in zip(fused.simulator.voltages, reference.simulator.voltages, strict=True):
        np.testing.assert_allclose(v_fused, v_ref, rtol=0, atol=1e-12)
    assert spikes_compared > 1000, "the test must exercise spiking neurons"


@pytest.mark.parametrize(
    ("kwargs", "steps"),
    [
        ({"learning_rate": 1e-3, "seed": 0}, 2000),
        ({"learning_rate": 5e-5, "seed": 1, "n_ensembles": 5, "n_neurons": 80}, 2000),
        ({"learning_rate": 0.0, "seed": 2, "n_ensembles": 1, "n_neurons": 300}, 2000),
        ({"learning_rate": 1e-4, "seed": 3, "n_ensembles": 2, "n_neurons": 101}, 2000),
    ],
    ids=["lr1e-3", "lr5e-5-5ens", "lr0-1ens", "lr1e-4-odd-size"],
)
def test_spikes_identical_and_outputs_weights_equal(kwargs, steps):
    reference, fused = twins(**kwargs)
    assert_equivalent_over(reference, fused, steps, seed=kwargs["seed"])


def test_equal_across_learning_rate_phases():
    reference, fused = twins(learning_rate=2e-4)
    assert_equivalent_over(reference, fused, 1500, switch={500: 5e-5, 1000: 0.0})


def test_silent_neurons_subnormals_are_the_only_difference():
    """After 3.5 s of silence nengo's pre-synapse states are subnormal; ours are zero."""
    reference, fused = twins(learning_rate=1e-3, n_neurons=100, n_ensembles=2)
    assert_equivalent_over(reference, fused, 5000, jump_at=500)
    sim = reference.simulator.simulator
    pes_ops = [op for op in sim.model.operators if isinstance(op, SimPES)]
    ref_pre = np.concatenate([sim.signals[op.pre_filtered] for op in pes_ops])
    ours = fused.simulator.pre.ravel()
    tiny = np.finfo(float).tiny
    subnormal = (ref_pre != 0) & (np.abs(ref_pre) < tiny)
    assert subnormal.sum() > 10, "the scenario must produce subnormal states"
    assert np.all(ours[subnormal] == 0.0)
    np.testing.assert_array_equal(ours[~subnormal], ref_pre[~subnormal])
    assert np.abs(ours - ref_pre).max() < 1e-300


def test_deep_but_normal_pre_synapse_states_are_kept_exactly():
    """After 2.5 s of silence the pre-synapse states are ~1e-217: normal numbers, which the
    flush must leave as nengo has them (only subnormals go to zero)."""
    reference, fused = twins(learning_rate=1e-3, n_neurons=100, n_ensembles=2)
    assert_equivalent_over(reference, fused, 3000, jump_at=500)
    sim = reference.simulator.simulator
    pes_ops = [op for op in sim.model.operators if isinstance(op, SimPES)]
    ref_pre = np.concatenate([sim.signals[op.pre_filtered] for op in pes_ops])
    deep = (np.abs(ref_pre) >= np.finfo(float).tiny) & (np.abs(ref_pre) < 1e-200)
    assert deep.sum() > 10, "the scenario must produce deep normal states"
    np.testing.assert_array_equal(fused.simulator.pre.ravel(), ref_pre)


def test_result_does_not_depend_on_the_thread_count():
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has one thread here: one thread against one proves nothing")
    outputs = []
    before = numba.get_num_threads()
    try:
        for threads in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(threads)
            _, fused = twins(learning_rate=1e-3)
            outputs.append(np.array([fused.step(x, t) for x, t in inputs(500)]))
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(outputs[0], outputs[1])


@pytest.mark.parametrize("backend", ["nengo", "fused"])
def test_state_can_be_saved_and_restored(backend):
    network = DynamicsAdaptation(10, 5, 60, 2, learning_rate=1e-3, seed=4, backend=backend)
    stream = list(inputs(600, seed=4))
    for x, training in stream[:300]:
        network.step(x, training)
    saved = network.simulator.state()
    first = [network.step(x, t) for x, t in stream[300:]]
    network.simulator.set_state(saved)
    again = [network.step(x, t) for x, t in stream[300:]]
    np.testing.assert_array_equal(np.array(again), np.array(first))


def test_a_closed_loop_run_is_the_same_on_both_backends(tiny_config):
    from neuroarm.recording.records import load_tasks
    from neuroarm.recording.runner import run

    reference = load_tasks(run(tiny_config("adaptation.backend=nengo")))
    fused = load_tasks(run(tiny_config("adaptation.backend=fused")))
    columns = ["phase", "target", "steps", "reached"]
    assert reference[columns].equals(fused[columns])
    np.testing.assert_allclose(fused.final_error, reference.final_error, rtol=1e-9)


def test_filter_states_flush_below_the_smallest_normal_only():
    """A normal state however small decays as nengo's Lowpass does (x exp(-dt / tau)); a
    subnormal one becomes 0 (the module docstring). 2.2250738585072014e-308 is the
    smallest normal float64 (IEEE 754: 2**-1022)."""
    _, fused = twins()
    sim = fused.simulator
    kept = [1e-250, 1e-300, 3e-308]  # normal, each x exp(-dt / tau) stays above 2**-1022
    flushed = [1e-310, 2.2e-308]  # subnormal already
    sim.input_state[0, :5] = kept + flushed
    sim.output_state[0, :5] = kept + flushed
    sim.error_state[:] = kept + flushed
    fused.step(np.zeros(sim.input_state.shape[1]), np.zeros(5))
    dt = 0.001
    for state, tau in ((sim.input_state[0, :5], 0.012), (sim.output_state[0, :5], 0.2),
                       (sim.error_state, 0.012)):  # fmt: skip
        expected = np.array(kept) * np.exp(-dt / tau)
        assert np.all(expected >= 2.0**-1022)
        np.testing.assert_allclose(state[:3], expected, rtol=1e-12, atol=0)
        np.testing.assert_array_equal(state[3:], [0.0, 0.0])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("dimensions", [1, 3, 4, 5, 8, 11])
def test_the_encoding_is_the_sum_over_dimensions_in_order_bit_for_bit(dtype, dimensions):
    """J = bias + sum_k enc[k] x[k], added k = 0, 1, ... one at a time (numpy, one IEEE
    operation per element each), exactly, whatever the kernel groups per pass."""
    from neuroarm.adaptation.fused_kernel import encode

    rng = np.random.default_rng(dimensions)
    enc = rng.normal(size=(2, dimensions, 37)).astype(dtype)
    bias = rng.normal(size=(2, 37)).astype(dtype)
    state = rng.normal(size=(2, dimensions)).astype(dtype)
    J = np.empty(17, dtype)
    encode(J, enc, bias, state, 1, 20)
    expected = np.zeros(17, dtype)
    for k in range(dimensions):
        expected = expected + enc[1, k, 20:37] * state[1, k]
    np.testing.assert_array_equal(J, bias[1, 20:37] + expected)
