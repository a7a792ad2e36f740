"""neuroarm.benchmarking.rare_pass splits the kernel's rare pass: its loops must do the kernel's
passes, and the arguments it times expm1 and log1p on must be the calls the pass makes."""

import numpy as np
import pytest
from stand_ins import inputs

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.benchmarking.kernel_passes import FIRST_PASSES, prefix_arguments
from neuroarm.benchmarking.rare_pass import first_three_passes, function_arguments, rare_blocks

LOOP_STATE = ("voltage", "refractory", "pre", "decoders", "spiked", "spike_count")


@pytest.mark.parametrize("precision", [64, 32])
def test_its_passes_are_the_kernels_and_its_arguments_the_calls_made(precision):
    network = DynamicsAdaptation(10, 5, 101, 3, learning_rate=1e-4, seed=3, backend="fused",
                                 precision=precision)  # fmt: skip
    for x, training in inputs(300, seed=2):
        network.step(x, training)
    simulator = network.simulator
    spikes = mid_step_ends = 0
    for _ in range(50):
        saved, count = simulator.state(), simulator.spike_count.copy()
        simulator.partial_weighted[:] = 0.0
        FIRST_PASSES[4](*prefix_arguments(simulator))  # the kernel's parallel loop
        expected = {key: getattr(simulator, key).copy() for key in LOOP_STATE}
        weighted = simulator.partial_weighted.copy()
        simulator.set_state(saved)
        simulator.spike_count[:] = count
        simulator.partial_weighted[:] = 0.0

        currents = first_three_passes(simulator)
        refractory = simulator.refractory.copy()
        voltage = simulator.voltage.copy()
        expm1_args, log1p_args = function_arguments(simulator, currents)
        rare_blocks(
            currents, simulator.voltage, simulator.refractory, simulator.pre, simulator.spiked,
            simulator.rare, simulator.spike_count, simulator.decoders,
            simulator.partial_weighted, simulator.lif,
        )  # fmt: skip
        for key in LOOP_STATE:
            np.testing.assert_array_equal(getattr(simulator, key), expected[key], key)
        np.testing.assert_array_equal(simulator.partial_weighted, weighted)
        # one log1p per spike; one expm1 per neuron whose refractoriness ends mid-step
        # (worked from the refractory times alone: 0 < rt < dt after the decrement)
        dt, tau_rc, tau_ref, min_voltage = simulator.lif[:4]
        ended = (refractory > 0) & (refractory < dt)  # mid-step ends (all flagged)
        assert len(log1p_args) == simulator.spiked.sum()
        assert len(expm1_args) == ended.sum()
        # and the calls' arguments: the kernel's refractory times of the spikes are
        # tau_ref + dt + tau_rc * log1p(argument), and its voltages of the mid-step ends
        # that did not spike v - (J - v) * expm1(argument) (numpy's functions here, the C
        # library's in the kernel: equal to a few float steps)
        tolerance = 1e-5 if precision == 32 else 1e-12
        np.testing.assert_allclose(
            simulator.refractory[simulator.spiked],
            tau_ref + (dt + tau_rc * np.log1p(log1p_args)), rtol=tolerance,
        )  # fmt: skip
        quiet = ~simulator.spiked[ended]
        v, J = voltage[ended][quiet], currents[ended][quiet]
        np.testing.assert_allclose(
            simulator.voltage[ended][quiet],
            np.maximum(v - (J - v) * np.expm1(expm1_args[quiet]), min_voltage),
            rtol=tolerance, atol=tolerance,
        )  # fmt: skip
        spikes += len(log1p_args)
        mid_step_ends += len(expm1_args)
        simulator.set_state(saved)
        simulator.spike_count[:] = count
        network.simulator.step()  # the network goes on as the kernel takes it
    assert spikes > 100 and mid_step_ends > 100, "the test must exercise both calls"
