"""Each pass of the fused network step timed against its own share of the bound.

``benchmarks/kernel_passes.py`` times them and writes ``benchmarks/results/kernel_passes.md``.

The roofline (``benchmarks/roofline.py``) gives the whole kernel's achieved fraction of
its bound. This splits it. The kernel's parallel loop does four passes per block of
neurons, in order (``neuroarm.adaptation.fused_kernel``): the encoding ``encode``, the PES
update ``pes_update``, the LIF update of the common neurons with the pre-synapse
``lif_common``, and the rare neurons (spikes, the end of refractoriness mid-step)
``lif_rare``; around the loop, a serial head (output, gate, error synapse) and tail
(output and input synapses). A parallel loop over the same blocks runs the first k
passes (the very functions the kernel inlines), k = 1 .. 4, and the whole kernel is
timed beside them; each pass's time is the difference between consecutive prefixes,
the serial part the whole kernel less all four passes. Every timing starts from the same
saved network state (5 x 5000 neurons after a warm-up on the roofline's input stream),
restored before each prefix, because a prefix without the rare pass leaves spiking
neurons unreset; the first three passes do the same work whatever the state (the PES
update as long as learning is on), and the rare pass and the whole kernel run from a
state the network reached itself.

The bound of a pass is the bytes its part streams (``roofline.network_parts``: the
encoding reads the encoders and biases, the PES update reads and writes the learned
weights, the common pass reads and writes voltages, refractory times and pre-synapses
and writes two flag arrays, the rare pass reads a cache line per spike and output)
divided by the triad's bandwidth at the network's whole footprint with the same threads.
"""

from __future__ import annotations

import statistics
import time

import numba
import numpy as np

from neuroarm.adaptation.fused_kernel import (
    SPLIT,
    block_bounds,
    encode,
    fused_step,
    lif_common,
    lif_rare,
    pes_update,
)

PASSES = ("encoding", "PES update", "LIF, common neurons", "LIF, rare neurons")
# each pass's parts in roofline.network_parts
PARTS_OF = {
    "encoding": ("encoding",),
    "PES update": ("PES",),
    "LIF, common neurons": ("neuron update", "filters"),
    "LIF, rare neurons": ("decoding",),
}


def _first_passes_kernel(passes: int):
    """A compiled copy of the kernel's parallel loop doing only its first ``passes``
    passes per block (its blocks, slices and calls as ``fused_step`` makes them).
    ``passes`` is a compile-time constant of each copy, so that no copy tests it at run
    time (a branch on an argument made the four-pass loop slower than the kernel)."""

    @numba.njit(fastmath=False, parallel=True)
    def first_passes(
        enc, bias, voltage, refractory, pre, weights, alpha_error, input_state, spikes,
        rare, partial_weighted, lif, spike_count,
    ):  # fmt: skip
        n_ensembles, _, n_neurons = enc.shape
        dt, tau_rc, tau_ref, min_voltage, spike_height, full_factor, a_pre, b_pre, _, pre_tiny = lif
        for block in numba.prange(n_ensembles * SPLIT):
            e, start, stop = block_bounds(block, n_neurons)
            J = np.empty(stop - start, dtype=enc.dtype)
            v_b = voltage[e, start:stop]
            rt_b = refractory[e, start:stop]
            p_b = pre[e, start:stop]
            s_b = spikes[e, start:stop]
            r_b = rare[e, start:stop]
            encode(J, enc, bias, input_state, e, start)
            if passes >= 2:
                pes_update(weights, alpha_error, p_b, e, start)
            if passes >= 3:
                lif_common(J, v_b, rt_b, p_b, s_b, r_b, dt, min_voltage, full_factor, a_pre,
                            pre_tiny)  # fmt: skip
            if passes >= 4:
                lif_rare(
                    J, v_b, rt_b, p_b, s_b, r_b, spike_count[e, start:stop], weights, e, start,
                    partial_weighted[block], dt, tau_rc, tau_ref, min_voltage, spike_height,
                    b_pre,
                )  # fmt: skip

    return first_passes


FIRST_PASSES = {k: _first_passes_kernel(k) for k in range(1, len(PASSES) + 1)}


def prefix_arguments(simulator) -> tuple:
    """The arguments of a :data:`FIRST_PASSES` loop: the kernel's up to the LIF
    parameters (``FusedSimulator.kernel_arguments``), and the spike counts."""
    return (*simulator.kernel_arguments()[:12], simulator.spike_count)


def pass_times(simulator, threads: int, calls: int, repeats: int) -> dict[str, float]:
    """Median us per call of each prefix of passes and of the whole kernel, every timing
    from the same saved state; the ways take turns ``repeats`` times."""
    state = simulator.state()
    count = simulator.spike_count.copy()
    kernel_arguments = simulator.kernel_arguments()
    prefix = prefix_arguments(simulator)
    ways = {k: (lambda k=k: FIRST_PASSES[k](*prefix)) for k in FIRST_PASSES}
    ways["kernel"] = lambda: fused_step(*kernel_arguments)
    numba.set_num_threads(threads)
    times: dict = {name: [] for name in ways}
    for run in ways.values():  # compile or load, untimed
        run()
    for _ in range(repeats):
        for name, run in ways.items():
            simulator.set_state(state)
            started = time.perf_counter()
            for _ in range(calls):
                run()
            times[name].append((time.perf_counter() - started) / calls * 1e6)
    simulator.set_state(state)
    simulator.spike_count[:] = count
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return {name: statistics.median(values) for name, values in times.items()}


def split(prefixes: dict) -> dict[str, float]:
    """Each pass's time [us] from the prefixes' times, and the serial rest."""
    found = {PASSES[0]: prefixes[1]}
    for k in range(2, len(PASSES) + 1):
        found[PASSES[k - 1]] = prefixes[k] - prefixes[k - 1]
    found["serial head and tail"] = prefixes["kernel"] - prefixes[len(PASSES)]
    found["whole kernel"] = prefixes["kernel"]
    return found
