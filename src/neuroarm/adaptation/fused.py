"""The ``fused`` backend: the network as nengo built it, advanced by one compiled kernel.

Everything numerical is read from nengo's builder: gains, biases, scaled encoders,
initial voltages and refractory times, learned-weight initial values, the discretised
coefficients of every Lowpass synapse (``synapse.make_step``), the LIF parameters and the
PES learning rate. The step itself (its equations, and where it differs from nengo's
reference simulator) is :func:`neuroarm.adaptation.fused_kernel.fused_step`.
"""

from __future__ import annotations

import time

import nengo
import numba
import numpy as np

from neuroarm.adaptation.fused_kernel import SPLIT, fused_step
from neuroarm.adaptation.network import AdaptationNetwork, NodeIO
from neuroarm.adaptation.threads import ThreadChooser


def lowpass_coefficients(synapse: nengo.synapses.LinearFilter, size: int, dt: float):
    """(a, b) of nengo's one-state step ``X = X * a + b * u`` for this synapse at dt."""
    shape = (size,)
    state = synapse.make_state(shape, shape, dt)
    step = synapse.make_step(shape, shape, dt, rng=None, state=state)
    if not isinstance(step, nengo.synapses.LinearFilter.OneX):
        raise ValueError(f"fused backend: {synapse} is not a one-state filter (Lowpass)")
    return float(step.a), float(step.b)


# Below this a PES pre-synaptic activity is set to zero, by bytes per float. 64 bits: the
# smallest normal number, as every filter. 32 bits: 1e-20 (a spike sets it to ~180),
# because the weight update alpha * e * p of a silent neuron's decaying p otherwise
# produces float32 subnormals (|alpha * e| ~ 1e-10), each a slow microcode assist on
# x86: measured here, they made the 32-bit step slower than the 64-bit one. An update
# below 1e-30 changes no float32 weight above 1e-23 (tested against nengo at 32 bits).
PRE_TINY = {8: float(np.finfo(np.float64).tiny), 4: 1e-20}


class FusedSimulator:
    """Advances the built adaptation network with :func:`fused_step`.

    Parameters
    ----------
    net
        The nengo network; it is built here with nengo's builder and read.
    io
        The node buffers the control loop writes and reads (as for the reference).
    dt
        Step [s].
    adaptive_threads
        Choose the thread count, all of numba's or 1, from the step times
        (:class:`ThreadChooser`); otherwise numba's count as set.
    """

    def __init__(
        self, net: AdaptationNetwork, io: NodeIO, dt: float, adaptive_threads: bool = False
    ) -> None:
        self.net = net
        self.io = io
        self.dt = float(dt)
        threads = numba.get_num_threads()
        self.chooser = ThreadChooser((threads, 1)) if adaptive_threads and threads > 1 else None
        self._timed_before = False  # the first step's time includes the kernel's loading
        # nengo's precision as the network was built (nengo_precision): every array here
        # is of it, so the kernel computes at it
        self.dtype = nengo.rc.float_dtype
        model = nengo.builder.Model(dt=self.dt, decoder_cache=nengo.cache.NoDecoderCache())
        model.build(net.network)
        self._read_built_model(model)

    def _read_built_model(self, model: nengo.builder.Model) -> None:
        net, dt = self.net, self.dt
        ensembles = net.ensembles
        neuron_types = {type(e.neuron_type) for e in ensembles}
        if neuron_types != {nengo.LIF}:
            raise ValueError(f"fused backend: needs LIF neurons, got {neuron_types}")
        lif = ensembles[0].neuron_type
        parameters = {
            (e.neuron_type.tau_rc, e.neuron_type.tau_ref, e.neuron_type.min_voltage,
             e.neuron_type.amplitude)
            for e in ensembles
        }  # fmt: skip
        if len(parameters) != 1:
            raise ValueError("fused backend: all ensembles need the same LIF parameters")
        n_neurons = {e.n_neurons for e in ensembles}
        if len(n_neurons) != 1:
            raise ValueError("fused backend: all ensembles need the same n_neurons")

        built = [model.params[e] for e in ensembles]
        dtype = self.dtype
        scaled = np.stack([b.scaled_encoders.T for b in built]).astype(dtype)
        self.enc = np.ascontiguousarray(scaled)
        self.bias = np.stack([b.bias for b in built]).astype(dtype)
        self.voltage = np.stack(
            [model.sig[e.neurons]["voltage"].initial_value for e in ensembles]
        ).astype(dtype)
        self.refractory = np.stack(
            [model.sig[e.neurons]["refractory_time"].initial_value for e in ensembles]
        ).astype(dtype)
        self.decoders = np.ascontiguousarray(
            np.stack(
                [model.sig[c]["weights"].initial_value for c in net.learned_connections]
            ).astype(dtype)
        )
        n_ens, dims, n = self.enc.shape
        n_out = self.decoders.shape[1]
        self.pre = np.zeros((n_ens, n), dtype)
        self.spiked = np.zeros((n_ens, n), dtype=np.bool_)
        self.rare = np.zeros((n_ens, n), dtype=np.bool_)
        self.spike_count = np.zeros((n_ens, n), dtype=np.int64)  # since the last reset
        self._n_ensembles, self._n_output = n_ens, n_out
        self.partial_weighted = np.zeros((n_ens * SPLIT, n_out), dtype)
        self.input_state = np.zeros((n_ens, dims), dtype)
        self.output_state = np.zeros((n_ens, n_out), dtype)
        self.error_state = np.zeros(n_out, dtype)
        self.alpha_error = np.zeros((n_ens, n_out), dtype)
        # the nodes' outputs as nengo's signals hold them (float32 at 32 bits)
        same = dtype == self.io.x.dtype == self.io.minus_training.dtype
        self.kernel_x = self.io.x if same else np.zeros(dims, dtype)
        self.kernel_minus_training = self.io.minus_training if same else np.zeros(n_out, dtype)

        input_synapses = {
            c.synapse for c in net.network.all_connections if c.pre_obj is net.input_node
        }
        learned = net.learned_connections[0]
        error_connection = next(
            c for c in net.network.all_connections if c.pre_obj is net.training_node
        )
        pes = {c.learning_rule_type for c in net.learned_connections}
        if len(input_synapses) != 1 or len(pes) != 1:
            raise ValueError("fused backend: ensembles need one input synapse and one PES rule")
        (input_synapse,) = input_synapses
        (rule,) = pes
        pre_a, pre_b = lowpass_coefficients(rule.pre_synapse, n, dt)
        self.synapses = np.array(
            [
                *lowpass_coefficients(input_synapse, dims, dt),
                *lowpass_coefficients(error_connection.synapse, n_out, dt),
                *lowpass_coefficients(learned.synapse, n_out, dt),
            ],
            dtype,
        )
        # exactly nengo's expressions (LIF.step and SimPES.make_step), at its precision
        full_factor = np.expm1(-np.full(1, dt, dtype) / lif.tau_rc)[0]
        self.lif = np.array(
            [dt, lif.tau_rc, lif.tau_ref, lif.min_voltage, lif.amplitude / dt, full_factor,
             pre_a, pre_b, np.finfo(dtype).tiny, PRE_TINY[dtype.itemsize]],
            dtype,
        )  # fmt: skip
        self.alpha = dtype.type(-rule.learning_rate * dt / n)

    def step(self) -> None:
        io = self.io
        started = time.perf_counter()
        if self.kernel_x is not io.x:  # 32 bits: the nodes' outputs rounded as nengo rounds them
            self.kernel_x[:] = io.x
            self.kernel_minus_training[:] = io.minus_training
        fused_step(*self.kernel_arguments())
        if self.chooser is None:
            return
        if self._timed_before:
            self.chooser.record(time.perf_counter() - started)
        else:  # the first step loaded or compiled the kernel
            self.chooser.count_untimed()
            self._timed_before = True

    def kernel_arguments(self) -> tuple:
        """The arguments of :func:`fused_step` for the next step, in its order: the
        network's arrays, the node buffers and the learning gate's gain as it is now."""
        return (
            self.enc, self.bias, self.voltage, self.refractory, self.pre, self.decoders,
            self.alpha_error, self.input_state, self.spiked, self.rare,
            self.partial_weighted, self.lif, self.synapses, self.error_state,
            self.output_state, self.kernel_x, self.kernel_minus_training,
            self.dtype.type(self.io.learning_gain), self.alpha, self.io.output,
            self.spike_count,
        )  # fmt: skip

    STATE_KEYS = (
        "voltage", "refractory", "pre", "decoders", "alpha_error", "input_state",
        "output_state", "error_state", "spiked",
    )  # fmt: skip

    def state(self) -> dict[str, np.ndarray]:
        """Everything that changes: voltages, refractory times, filters, weights."""
        return {key: getattr(self, key).copy() for key in self.STATE_KEYS}

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        for key in self.STATE_KEYS:
            getattr(self, key)[...] = state[key]

    @property
    def weights(self) -> list[np.ndarray]:
        """Learned decoders, one (n_output, n_neurons) array per ensemble."""
        return list(self.decoders.copy())

    @property
    def spikes(self) -> list[np.ndarray]:
        """This step's neuron outputs (1/dt where a neuron spiked, else 0)."""
        return list(np.where(self.spiked, self.lif[4], 0.0))

    @property
    def voltages(self) -> list[np.ndarray]:
        return list(self.voltage.copy())

    def close(self) -> None:
        return None
