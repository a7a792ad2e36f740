"""neuroarm.benchmarking.kernel_passes times the kernel's parallel loop pass by pass: its loop of
all four passes must be the kernel's loop, so that the passes' times add up to it."""

import numpy as np
import pytest
from stand_ins import inputs

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.adaptation.fused_kernel import fused_step
from neuroarm.benchmarking.kernel_passes import FIRST_PASSES, prefix_arguments, split

# what the parallel loop changes; the serial head and tail change the synapse states
LOOP_STATE = ("voltage", "refractory", "pre", "decoders", "spiked", "spike_count")


@pytest.mark.parametrize("precision", [64, 32])
def test_all_four_passes_are_the_kernels_parallel_loop(precision):
    network = DynamicsAdaptation(10, 5, 101, 3, learning_rate=1e-4, seed=3, backend="fused",
                                 precision=precision)  # fmt: skip
    for x, training in inputs(300, seed=2):
        network.step(x, training)
    simulator = network.simulator
    kernel = simulator.kernel_arguments()
    prefix = prefix_arguments(simulator)
    spiking = 0
    for _ in range(50):
        saved = simulator.state()
        count = simulator.spike_count.copy()
        fused_step(*kernel)
        after_kernel = {key: getattr(simulator, key).copy() for key in LOOP_STATE}
        weighted = simulator.partial_weighted.copy()
        simulator.set_state(saved)
        simulator.spike_count[:] = count
        simulator.partial_weighted[:] = 0.0  # as the kernel's serial head does
        FIRST_PASSES[4](*prefix)
        for key in LOOP_STATE:
            np.testing.assert_array_equal(getattr(simulator, key), after_kernel[key], key)
        np.testing.assert_array_equal(simulator.partial_weighted, weighted)
        spiking += int(simulator.spiked.sum())
        simulator.set_state(saved)
        simulator.spike_count[:] = count
        fused_step(*kernel)  # the network goes on as the kernel takes it
    assert spiking > 100, "the test must exercise the rare pass"


def test_each_pass_is_the_difference_of_consecutive_prefixes():
    found = split({1: 10.0, 2: 25.0, 3: 31.0, 4: 40.0, "kernel": 44.5})
    assert found == {
        "encoding": 10.0,
        "PES update": 15.0,
        "LIF, common neurons": 6.0,
        "LIF, rare neurons": 9.0,
        "serial head and tail": 4.5,
        "whole kernel": 44.5,
    }
