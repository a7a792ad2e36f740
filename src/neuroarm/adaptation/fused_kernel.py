"""The ``fused`` backend's compiled step: every neuron of the built network advanced one
nengo step in one call.

One step does, in the order of nengo's reference simulator
(``optimize=False``; per ensemble, in parallel over ensembles):

    W      += outer(alpha * e_prev, p)              PES delta of the previous step
    J       = bias + sum_k enc[:, k] * xf[k]        xf: input filter state (k = 0, 1, ...)
    xf      = xf * a_in + b_in * x                  input synapse, output used next step
    LIF     rt -= dt; dlt = clip(dt - rt, 0, dt); v -= (J - v) * expm1(-dlt / tau_rc);
            spike where v > 1: rt = tau_ref + dt + tau_rc * log1p(-(v - 1) / (J - 1)),
            v = 0; elsewhere v = max(v, min_voltage); s = spiked / dt
    p       = p * a_pre + b_pre * s                 PES pre-synapse, used this step
    of      = of * a_out + b_out * (W @ s)          output synapse, output used next step
    e       = gain * ef;  ef = ef * a_err + b_err * (-u_train)   (gate, error synapse)
    alpha   = -learning_rate * dt / n_neurons

and the output this step is the sum over ensembles of ``of`` before its update.

Where this differs from nengo's reference simulator, and why (bounded by the tests):

- The sums ``J`` and ``W @ s`` are computed in index order; nengo hands them to BLAS,
  whose kernels may add in another order, so J and the outputs can differ in the last
  bit or two. That never changed a spike in the tests (a spike needs v within ~1e-16 of
  threshold), and outputs and weights stay equal to ~1e-13.
- expm1 and log1p of the few neurons whose refractory period ends mid-step or that
  spike come from the C library; numpy uses its own SIMD versions, which differ in the
  last bit for a few percent of arguments. The common factor expm1(-dt / tau_rc) of all
  other neurons is numpy's, so those updates are bit-identical.
- Filter states that fall below the smallest normal float (2.2e-308) are set to zero.
  nengo keeps them as subnormals: a silent neuron's filter decays into the smallest
  subnormal and stays there (times a decay factor above 1/2 it rounds back to itself),
  and every product with a subnormal costs x86 a microcode assist; that makes nengo's
  step 2-3x slower inside a run. A subnormal changes nothing above ~1e-300.
"""

from __future__ import annotations

import math

import numba
import numpy as np

SPLIT = 2  # blocks per ensemble, so that 2 threads share 5 ensembles evenly


@numba.njit(cache=True, inline="always")
def _flush(value: float, tiny: float) -> float:
    """Subnormal to zero (see the module docstring); ``tiny``: the smallest normal
    number of the precision."""
    return value if abs(value) >= tiny else tiny - tiny


@numba.njit(cache=True, inline="always")
def block_bounds(block: int, n_neurons: int) -> tuple[int, int, int]:
    """Block ``block`` of the kernel's ``n_ensembles * SPLIT``: its ensemble and its
    neurons ``start:stop`` (SPLIT blocks per ensemble, the last one shorter)."""
    size = (n_neurons + SPLIT - 1) // SPLIT
    start = (block % SPLIT) * size
    return block // SPLIT, start, min(start + size, n_neurons)


@numba.njit(cache=True, inline="always")
def encode(J, enc, bias, input_state, e, start):
    """J = bias + scaled_encoders @ xf for the block of ensemble ``e`` from neuron
    ``start`` (J's size), each neuron summed over k = 0, 1, ... in order.

    Four input dimensions per pass over J: J + r0 x0 + r1 x1 + r2 x2 + r3 x3, added left
    to right, is the sum one dimension per pass makes, with a quarter of J's loads and
    stores (J stays in L1; the encoders stream from L3). The blocks' rows are taken as
    1-D contiguous slices here (a 2-D view of a block would not be, and its loops would
    not vectorise)."""
    m = J.size
    stop = start + m
    dimensions = enc.shape[1]
    J[:] = 0.0
    k = 0
    while k + 4 <= dimensions:
        x0, x1, x2, x3 = (input_state[e, k], input_state[e, k + 1], input_state[e, k + 2],
                          input_state[e, k + 3])  # fmt: skip
        r0, r1 = enc[e, k, start:stop], enc[e, k + 1, start:stop]
        r2, r3 = enc[e, k + 2, start:stop], enc[e, k + 3, start:stop]
        for j in range(m):
            J[j] = (((J[j] + r0[j] * x0) + r1[j] * x1) + r2[j] * x2) + r3[j] * x3
        k += 4
    while k < dimensions:
        xk = input_state[e, k]
        row = enc[e, k, start:stop]
        for j in range(m):
            J[j] = J[j] + row[j] * xk
        k += 1
    bias_b = bias[e, start:stop]
    for j in range(m):
        J[j] = bias_b[j] + J[j]


@numba.njit(cache=True, inline="always")
def pes_update(weights, alpha_error, p_b, e, start):
    """The pending PES delta W += outer(alpha * e_prev, p_prev) for the block of ``p_b``
    (ensemble ``e``, from neuron ``start``): one pass over each learned row whose factor
    is not zero."""
    m = p_b.size
    for i in range(weights.shape[1]):
        ae = alpha_error[e, i]
        if ae != 0.0:
            w_i = weights[e, i, start : start + m]
            for j in range(m):
                w_i[j] = w_i[j] + ae * p_b[j]


@numba.njit(cache=True, inline="always")
def lif_common(J, v_b, rt_b, p_b, s_b, r_b, dt, min_voltage, full_factor, a_pre, pre_tiny):
    """The LIF update of the neurons not refractory this step and the PES pre-synapse as
    if no neuron spiked, in one vectorisable pass; ``r_b`` flags the rare neurons
    (refractoriness ending mid-step, or a spike) that :func:`lif_rare` finishes."""
    zero, one = dt - dt, dt / dt
    for j in range(J.size):
        rt = rt_b[j] - dt
        delta_t = min(max(dt - rt, zero), dt)
        v = v_b[j]
        updated = v - (J[j] - v) * full_factor
        full = delta_t == dt
        v = updated if full else v
        v_b[j] = min_voltage if v < min_voltage else v
        rt_b[j] = rt
        s_b[j] = False
        p_b[j] = _flush(p_b[j] * a_pre, pre_tiny)
        # mid-step end of refractoriness, or a spike: finished below
        r_b[j] = (not full and delta_t > zero) or v > one


@numba.njit(cache=True, inline="always")
def lif_rare(
    J, v_b, rt_b, p_b, s_b, r_b, count_b, weights, e, start, partial, dt, tau_rc, tau_ref,
    min_voltage, spike_height, b_pre,
):  # fmt: skip
    """Finish the rare neurons of one block: the mid-step end of refractoriness, and the
    spikes (refractory time, reset, spike flag and count, the pre-synapse's jump, and
    each spike's learned weights added into the block's ``partial`` sum in index order).

    The flagged neurons' indices are gathered first without a branch (every index is
    written, the count advanced by the flag), then finished in index order, so the
    numbers are those of a test of each neuron's flag; that test was mispredicted at
    nearly every rare neuron (a few percent, at random places), and the pass took longer
    (``benchmarks/results/rare_pass.zen5.md``)."""
    zero, one = dt - dt, dt / dt
    flagged = np.empty(J.size, np.int32)
    n_flagged = 0
    for j in range(J.size):
        flagged[n_flagged] = j
        n_flagged += r_b[j]
    for k in range(n_flagged):
        j = flagged[k]
        rt = rt_b[j]
        delta_t = min(max(dt - rt, zero), dt)
        v = v_b[j]
        if delta_t != dt and delta_t > zero:
            v = v - (J[j] - v) * math.expm1(-delta_t / tau_rc)
            v_b[j] = min_voltage if v < min_voltage else v
        if v > one:
            t_spike = dt + tau_rc * math.log1p(-(v - one) / (J[j] - one))
            rt_b[j] = tau_ref + t_spike
            v_b[j] = zero
            s_b[j] = True
            count_b[j] += 1
            # p was p_prev * a_pre + b_pre * 0 = p_prev * a_pre exactly
            p_b[j] = p_b[j] + b_pre * spike_height
            for i in range(weights.shape[1]):
                partial[i] += weights[e, i, start + j] * spike_height


@numba.njit(cache=True, fastmath=False, parallel=True)
def fused_step(
    enc, bias, voltage, refractory, pre, weights, alpha_error, input_state, spikes,
    rare, partial_weighted, lif, synapses, error_state, output_state, x,
    minus_training, gain, alpha, output, spike_count,
):  # fmt: skip
    """Advance every neuron one step, SPLIT blocks per ensemble in parallel.

    Per block, in nengo's order: J (:func:`encode`); the pending PES delta
    (:func:`pes_update`); one vectorisable pass doing the LIF update of neurons not
    refractory this step and the PES pre-synapse as if no neuron spiked
    (:func:`lif_common`); then a pass over the rare neurons (refractoriness ending
    mid-step, spikes) that finishes them (:func:`lif_rare`). A block's spikes add into
    its own partial weighted sum in index order; the caller adds the blocks in order, so
    the result does not depend on the number of threads. ``spike_count`` counts each
    neuron's spikes (it changes no other number).
    """
    n_ensembles, dimensions, n_neurons = enc.shape
    n_output = weights.shape[1]
    dt, tau_rc, tau_ref, min_voltage, spike_height, full_factor, a_pre, b_pre, tiny, pre_tiny = lif
    a_in, b_in, a_err, b_err, a_out, b_out = synapses
    # 0 of the arrays' precision: a literal 0.0 would make float32 arithmetic float64
    # (exact: dt - dt = 0)
    zero = dt - dt
    # the output node reads the output synapses' state before this step updates it
    gate = np.empty(n_output, dtype=error_state.dtype)
    for i in range(n_output):
        total = output_state[0, i]
        for e in range(1, n_ensembles):
            total = total + output_state[e, i]
        output[i] = total
        # learning gate on the error synapse's state, then the error synapse
        gate[i] = gain * error_state[i]
        error_state[i] = _flush(error_state[i] * a_err + b_err * minus_training[i], tiny)
    partial_weighted[:] = 0.0
    for block in numba.prange(n_ensembles * SPLIT):
        e, start, stop = block_bounds(block, n_neurons)
        # 0-based loops over slices: numba then knows indices are >= 0 and vectorises
        J = np.empty(stop - start, dtype=enc.dtype)  # per block: stays in cache
        v_b = voltage[e, start:stop]
        rt_b = refractory[e, start:stop]
        p_b = pre[e, start:stop]
        s_b = spikes[e, start:stop]
        r_b = rare[e, start:stop]
        encode(J, enc, bias, input_state, e, start)
        pes_update(weights, alpha_error, p_b, e, start)
        lif_common(J, v_b, rt_b, p_b, s_b, r_b, dt, min_voltage, full_factor, a_pre, pre_tiny)
        lif_rare(
            J, v_b, rt_b, p_b, s_b, r_b, spike_count[e, start:stop], weights, e, start,
            partial_weighted[block], dt, tau_rc, tau_ref, min_voltage, spike_height, b_pre,
        )  # fmt: skip
    # output synapses (blocks added in order), input synapses, and this step's PES error
    for e in range(n_ensembles):
        for i in range(n_output):
            weighted = zero
            for b in range(SPLIT):
                weighted = weighted + partial_weighted[e * SPLIT + b, i]
            output_state[e, i] = _flush(output_state[e, i] * a_out + b_out * weighted, tiny)
            alpha_error[e, i] = alpha * gate[i]
        for k in range(dimensions):
            input_state[e, k] = _flush(input_state[e, k] * a_in + b_in * x[k], tiny)
