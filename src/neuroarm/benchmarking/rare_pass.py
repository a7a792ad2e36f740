"""The rare-neuron pass of the fused step, split: its gathering, its two functions, the rest.

``benchmarks/rare_pass.py`` times it and writes ``benchmarks/results/rare_pass.md``.

``kernel_passes.md`` finds the rare pass (``neuroarm.adaptation.fused_kernel.lif_rare``: the
neurons whose refractory period ends mid-step, and the spikes) the slowest pass against
its bytes: it reads a few cache lines per spike, yet takes as long as the encoding. This
says where its time goes. From one network state (5 x 5000 neurons after a warm-up on
the roofline's input stream), the first three passes are run once per block with the
kernel's own functions, keeping each block's input currents ``J``; that state (the
common pass's output: voltages, refractory times, pre-synapses, the rare flags) is
restored before every timed call. Timed, per call of a parallel loop over the kernel's
blocks, on one thread (the restore writes the state from the main thread, so a second
thread would first fetch its blocks from the other core's cache, which the kernel, its
blocks staying on their threads from pass to pass, does not):

- ``rare pass``: ``lif_rare`` on every block, as the kernel calls it;
- ``gathering alone``: the same, with every rare flag cleared (the branchless loop that
  gathers the flagged neurons' indices, none finished);
- ``expm1 and log1p alone``: the very calls the rare pass makes, on the arguments it
  makes them with (gathered from the state beforehand), in two tight loops;
- ``the rest``: the rare pass less the two above: the flagged neurons' branches (a
  mid-step end or a spike, mispredicted at random), the resets and bookkeeping, and
  each spike's learned weights added into the block's sum;
- ``fork and join``: a parallel loop over the same blocks doing nothing, subtracted from
  each of the three loops above (the kernel pays it once per step for all its passes).

Each time is the median of ``--repeats`` medians of ``--calls`` calls, each call timed
alone (the state is restored between calls, untimed).
"""

from __future__ import annotations

import math
import statistics
import time

import numba
import numpy as np

from neuroarm.adaptation.fused_kernel import (
    SPLIT,
    block_bounds,
    encode,
    lif_common,
    lif_rare,
    pes_update,
)

# what the rare pass changes, restored before every timed call
RESTORED = ("voltage", "refractory", "pre", "spiked", "rare", "spike_count", "partial_weighted")


@numba.njit(fastmath=False, parallel=True)
def _first_three_passes(
    currents, enc, bias, voltage, refractory, pre, weights, alpha_error, input_state, spikes,
    rare, lif,
):  # fmt: skip
    """The kernel's first three passes per block, keeping each block's J in ``currents``."""
    n_ensembles, _, n_neurons = enc.shape
    dt, _, _, min_voltage, _, full_factor, a_pre, _, _, pre_tiny = lif
    for block in numba.prange(n_ensembles * SPLIT):
        e, start, stop = block_bounds(block, n_neurons)
        J = currents[e, start:stop]
        v_b, rt_b, p_b = voltage[e, start:stop], refractory[e, start:stop], pre[e, start:stop]
        s_b, r_b = spikes[e, start:stop], rare[e, start:stop]
        encode(J, enc, bias, input_state, e, start)
        pes_update(weights, alpha_error, p_b, e, start)
        lif_common(J, v_b, rt_b, p_b, s_b, r_b, dt, min_voltage, full_factor, a_pre, pre_tiny)


@numba.njit(fastmath=False, parallel=True)
def rare_blocks(
    currents, voltage, refractory, pre, spikes, rare, spike_count, weights, partial_weighted,
    lif,
):  # fmt: skip
    """``lif_rare`` on every block, with the kernel's blocks, slices and arguments."""
    n_ensembles, n_neurons = voltage.shape
    dt, tau_rc, tau_ref, min_voltage, spike_height, _, _, b_pre, _, _ = lif
    for block in numba.prange(n_ensembles * SPLIT):
        e, start, stop = block_bounds(block, n_neurons)
        lif_rare(
            currents[e, start:stop], voltage[e, start:stop], refractory[e, start:stop],
            pre[e, start:stop], spikes[e, start:stop], rare[e, start:stop],
            spike_count[e, start:stop], weights, e, start, partial_weighted[block], dt,
            tau_rc, tau_ref, min_voltage, spike_height, b_pre,
        )  # fmt: skip


@numba.njit(fastmath=False, parallel=True)
def _functions_alone(expm1_args, log1p_args, sums):
    """math.expm1 and math.log1p of each argument (the rare pass's calls), the arguments
    split into ``len(sums)`` chunks in parallel; each chunk's results summed into
    ``sums`` so that no call is optimised away."""
    chunks = len(sums)
    for c in numba.prange(chunks):
        total = sums[c] - sums[c]
        lo, hi = c * len(expm1_args) // chunks, (c + 1) * len(expm1_args) // chunks
        for j in range(lo, hi):
            total = total + math.expm1(expm1_args[j])
        lo, hi = c * len(log1p_args) // chunks, (c + 1) * len(log1p_args) // chunks
        for j in range(lo, hi):
            total = total + math.log1p(log1p_args[j])
        sums[c] = total


@numba.njit(parallel=True)
def _empty_blocks(out):
    """A parallel loop over the kernel's blocks (one per element of ``out``) doing
    nothing but writing its index: the cost of starting and joining the threads."""
    for block in numba.prange(len(out)):
        out[block] = block


def first_three_passes(simulator) -> np.ndarray:
    """Run the kernel's first three passes on the simulator's state (it is left as the
    common pass leaves it, rare flags set) and return each neuron's J."""
    currents = np.empty_like(simulator.voltage)
    _first_three_passes(
        currents, simulator.enc, simulator.bias, simulator.voltage, simulator.refractory,
        simulator.pre, simulator.decoders, simulator.alpha_error, simulator.input_state,
        simulator.spiked, simulator.rare, simulator.lif,
    )  # fmt: skip
    return currents


def function_arguments(simulator, currents: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The arguments of the rare pass's expm1 and log1p calls from the state after the
    common pass, with ``lif_rare``'s own conditions and expressions (numpy, in the
    state's precision): expm1(-dlt / tau_rc) where refractoriness ends mid-step, then
    log1p(-(v - 1) / (J - 1)) where the updated voltage is above 1."""
    dt, tau_rc = simulator.lif[0], simulator.lif[1]
    min_voltage = simulator.lif[3]
    rare = simulator.rare
    rt, v, J = simulator.refractory[rare], simulator.voltage[rare].copy(), currents[rare]
    delta_t = np.minimum(np.maximum(dt - rt, dt - dt), dt)
    mid = (delta_t != dt) & (delta_t > dt - dt)
    expm1_args = -delta_t[mid] / tau_rc
    v[mid] = np.maximum(v[mid] - (J[mid] - v[mid]) * np.expm1(expm1_args), min_voltage)
    one = dt / dt
    spiking = v > one
    log1p_args = -(v[spiking] - one) / (J[spiking] - one)
    return expm1_args, log1p_args


def timed_calls(run, restore, calls: int, repeats: int) -> float:
    """Median over ``repeats`` of the median us of ``calls`` calls, each timed alone."""
    medians = []
    for _ in range(repeats):
        times = []
        for _ in range(calls):
            restore()
            started = time.perf_counter()
            run()
            times.append(time.perf_counter() - started)
        medians.append(statistics.median(times) * 1e6)
    return statistics.median(medians)


def rare_pass_times(simulator, calls: int, repeats: int) -> dict[str, float]:
    """us per call, on one thread, of the rare pass, its gathering alone and its functions
    alone, each less an empty parallel loop's (``fork and join``), from the state after
    the first three passes (restored before each call)."""
    currents = first_three_passes(simulator)
    saved = {name: getattr(simulator, name).copy() for name in RESTORED}

    def restore(clear_flags: bool = False) -> None:
        for name, values in saved.items():
            getattr(simulator, name)[...] = values
        if clear_flags:
            simulator.rare[...] = False

    def rare_pass() -> None:
        rare_blocks(
            currents, simulator.voltage, simulator.refractory, simulator.pre,
            simulator.spiked, simulator.rare, simulator.spike_count, simulator.decoders,
            simulator.partial_weighted, simulator.lif,
        )  # fmt: skip

    expm1_args, log1p_args = function_arguments(simulator, currents)

    def functions() -> None:
        _functions_alone(expm1_args, log1p_args, sums)

    blocks = simulator.partial_weighted.shape[0]
    sums = np.zeros(blocks, simulator.dtype)
    indices = np.zeros(blocks, np.int64)
    numba.set_num_threads(1)
    try:
        rare_pass()  # compile, untimed
        functions()
        _empty_blocks(indices)
        fork = timed_calls(lambda: _empty_blocks(indices), lambda: None, calls, repeats)
        found = {
            "rare pass": timed_calls(rare_pass, restore, calls, repeats) - fork,
            "gathering alone": timed_calls(rare_pass, lambda: restore(True), calls, repeats) - fork,
            "expm1 and log1p alone": timed_calls(functions, lambda: None, calls, repeats) - fork,
        }
    finally:
        restore()
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    found["the rest"] = (
        found["rare pass"] - found["gathering alone"] - found["expm1 and log1p alone"]
    )
    found["fork and join"] = fork
    found["flags"] = float(saved["rare"].sum())
    found["expm1 calls"] = float(len(expm1_args))
    found["log1p calls"] = float(len(log1p_args))
    return found


ROWS = ("rare pass", "gathering alone", "expm1 and log1p alone", "the rest")
