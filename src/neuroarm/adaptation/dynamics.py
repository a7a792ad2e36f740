"""Dynamics adaptation: the network that learns the torques the PD controller is missing.

Each control step the loop hands :meth:`DynamicsAdaptation.step` the scaled joint state
``x`` (on the unit sphere, n_input + 1 values) and the OSC's training signal u_train
(one value per adapted joint). The network advances exactly one simulator step of
``dt`` and returns its output u_adapt [N m]. PES moves the decoders so that the output
follows the training signal: the error fed to PES is -u_train (the-paper.md#network).

Backends step the same nengo network:

- ``nengo``: nengo's reference simulator, ``nengo.Simulator(...).step()`` once per step
  (:mod:`neuroarm.adaptation.reference`).
- ``fused``: the same built network advanced by one compiled kernel per step
  (:mod:`neuroarm.adaptation.fused`), tested equal to the reference.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import nengo
import numpy as np

from neuroarm.adaptation.activity import Activity
from neuroarm.adaptation.fused import FusedSimulator
from neuroarm.adaptation.network import (
    AdaptationNetwork,
    InterceptTriangle,
    NodeIO,
    build_network,
    draw_encoders,
    draw_intercepts,
    per_ensemble,
    pes_learning_rate,
)
from neuroarm.adaptation.network_params import PARAMS
from neuroarm.adaptation.precision import nengo_precision
from neuroarm.adaptation.reference import ReferenceSimulator
from neuroarm.checks import check_all, integer_at_least, rules_of

RULES = {
    "n_input": integer_at_least(1),
    "n_output": integer_at_least(1),
    **rules_of(PARAMS),
}


class DynamicsAdaptation:
    """n_ensembles LIF ensembles whose decoders PES learns online from a training signal.

    Parameters
    ----------
    n_input
        Joint-state inputs before the spherical transform (2 x adapted joints); the
        ensembles represent ``n_input + 1`` dimensions.
    n_output
        Adapted joints (output torques).
    n_neurons
        Neurons per ensemble.
    n_ensembles
        Number of ensembles, each seeing the whole input.
    learning_rate, pes_reference_neurons
        PES learning rate the network is built with; nengo divides its step by n_neurons
        (None) or, as a hypothesis test, by n_ref (:func:`.network.pes_learning_rate`).
    seed, dt, radius
        Seeds every random draw (encoders, intercepts, nengo's gains and biases); the
        simulator step [s], one per control step; ensemble radius, ``None``: sqrt(n_input + 1).
    intercepts, encoders
        Per-ensemble arrays to use instead of drawing them from ``seed``.
    max_rates
        Per ensemble, each neuron's firing rate [Hz] at the radius along its encoder,
        from which nengo builds gains and biases; ``None``: nengo's default,
        Uniform(200, 400) drawn from the seed.
    initial_voltage, initial_refractory_time
        Per ensemble, each neuron's LIF voltage (threshold 1) and remaining refractory
        time [s] at t = 0; ``None``: nengo's defaults (voltages Uniform(0, 1) from the
        simulator's seed, refractory times 0).
    initial_weights
        Per ensemble, the learned connection's (n_output, n_neurons) weights at t = 0
        [N m s per spike]; ``None``: zeros.
    intercept_triangle
        The triangular distribution intercepts are drawn from.
    tau_input, tau_output, tau_training, pes_pre_synapse, tau_rc, tau_ref
        Lowpass time constants [s] of the input, output, error and PES pre-synapses;
        LIF membrane and refractory time constants [s].
    backend
        Which simulator steps the network, :data:`BACKENDS`.
    adaptive_threads
        ``fused`` only: choose its thread count from its step times (1 or numba's).
    precision
        Bits of every float of the network and its simulator, 64 or 32 (nengo's
        ``precision`` setting, :mod:`neuroarm.adaptation.precision`); both backends
        compute at it.
    """

    def __init__(
        self,
        n_input: int,
        n_output: int,
        n_neurons: int = PARAMS["n_neurons"].default,
        n_ensembles: int = PARAMS["n_ensembles"].default,
        learning_rate: float = PARAMS["learning_rate"].default,
        seed: int = 0,
        *,
        pes_reference_neurons: int | None = PARAMS["pes_reference_neurons"].default,
        dt: float = 0.001,
        radius: float | None = PARAMS["radius"].default,
        intercepts: Sequence[np.ndarray] | None = None,
        encoders: Sequence[np.ndarray] | None = None,
        max_rates: Sequence[np.ndarray] | None = None,
        initial_voltage: Sequence[np.ndarray] | None = None,
        initial_refractory_time: Sequence[np.ndarray] | None = None,
        initial_weights: Sequence[np.ndarray] | None = None,
        intercept_triangle: InterceptTriangle | None = None,
        tau_input: float = PARAMS["tau_input"].default,
        tau_output: float = PARAMS["tau_output"].default,
        tau_training: float = PARAMS["tau_training"].default,
        pes_pre_synapse: float = PARAMS["pes_pre_synapse"].default,
        tau_rc: float = PARAMS["tau_rc"].default,
        tau_ref: float = PARAMS["tau_ref"].default,
        backend: str = PARAMS["backend"].default,
        adaptive_threads: bool = False,
        precision: int = PARAMS["precision"].default,
    ) -> None:
        arguments = locals()
        check_all("DynamicsAdaptation", RULES, **{name: arguments[name] for name in RULES})
        self.n_input = n_input
        self.n_output = n_output
        self.dimensions = n_input + 1
        self.n_neurons = n_neurons
        self.n_ensembles = n_ensembles
        self.learning_rate = float(learning_rate)
        self.pes_learning_rate = pes_learning_rate(learning_rate, n_neurons, pes_reference_neurons)
        self.seed = int(seed)
        self.dt = float(dt)
        self.backend = backend
        self.precision = precision
        self._adaptive_threads = adaptive_threads
        self.radius = math.sqrt(self.dimensions) if radius is None else float(radius)

        self._draw(intercepts, encoders, intercept_triangle or InterceptTriangle())
        n = (n_neurons,)
        self.max_rates = self._per_ensemble(max_rates, n, "max_rates")
        self.initial_state = {
            key: self._per_ensemble(values, n, name)
            for key, name, values in (
                ("voltage", "initial_voltage", initial_voltage),
                ("refractory_time", "initial_refractory_time", initial_refractory_time),
            )
            if values is not None
        }
        self.initial_weights = self._per_ensemble(
            initial_weights, (n_output, n_neurons), "initial_weights"
        )

        self.io = NodeIO.zeros(self.dimensions, n_output)
        with nengo_precision(precision):
            self._build(tau_rc, tau_ref, tau_input, tau_output, tau_training, pes_pre_synapse)
        self._activity_steps = 0
        self._weight_updates = 0

    def _build(self, tau_rc, tau_ref, tau_input, tau_output, tau_training, pes_pre_synapse):
        """The nengo network and the backend's simulator of it (at nengo's precision)."""
        n_output, n_neurons, n_ensembles = self.n_output, self.n_neurons, self.n_ensembles
        self.net: AdaptationNetwork = build_network(
            dimensions=self.dimensions,
            n_output=n_output,
            n_neurons=n_neurons,
            n_ensembles=n_ensembles,
            learning_rate=self.pes_learning_rate,
            seed=self.seed,
            radius=self.radius,
            encoders=self.encoders,
            intercepts=self.intercepts,
            neuron_types=[
                nengo.LIF(
                    tau_rc=tau_rc,
                    tau_ref=tau_ref,
                    initial_state={k: v[e] for k, v in self.initial_state.items()} or None,
                )
                for e in range(n_ensembles)
            ],
            max_rates=self.max_rates,
            initial_weights=self.initial_weights,
            tau_input=tau_input,
            tau_output=tau_output,
            tau_training=tau_training,
            pes_pre_synapse=pes_pre_synapse,
            io=self.io,
        )
        if self.backend == "fused":
            self.simulator: ReferenceSimulator | FusedSimulator = FusedSimulator(
                self.net, self.io, self.dt, self._adaptive_threads
            )
        else:
            self.simulator = ReferenceSimulator(self.net, self.dt, self.seed)

    def _draw(self, intercepts, encoders, triangle: InterceptTriangle) -> None:
        """Intercepts and encoders per ensemble: the given ones, or drawn from the seed
        (intercepts of every ensemble first, then encoders, as always)."""
        rng = np.random.RandomState(self.seed)
        n, d = self.n_neurons, self.dimensions
        if intercepts is None:
            intercepts = [draw_intercepts(n, d, triangle, rng) for _ in range(self.n_ensembles)]
        if encoders is None:
            encoders = [draw_encoders(n, d, rng) for _ in range(self.n_ensembles)]
        self.intercepts = self._per_ensemble(intercepts, (n,), "intercepts")
        self.encoders = self._per_ensemble(encoders, (n, d), "encoders")

    def _per_ensemble(
        self, arrays: Sequence[np.ndarray] | None, shape: tuple[int, ...], name: str
    ) -> list[np.ndarray] | None:
        return per_ensemble(arrays, self.n_ensembles, shape, f"DynamicsAdaptation: {name}")

    def set_learning_rate(self, learning_rate: float) -> None:
        """Learn at ``learning_rate`` from the next step on (via the learning gate).

        A network built with learning rate 0 cannot learn; any other rate works.
        """
        RULES["learning_rate"].check("learning_rate", learning_rate, "DynamicsAdaptation")
        if self.learning_rate == 0.0:
            if learning_rate != 0.0:
                raise ValueError(
                    "DynamicsAdaptation: built with learning_rate 0, cannot learn at "
                    f"{learning_rate}; build with the largest rate any phase uses"
                )
            return
        self.io.learning_gain = learning_rate / self.learning_rate

    def step(self, x: np.ndarray, training_signal: np.ndarray) -> np.ndarray:
        """Advance one step with input ``x`` and training signal; return u_adapt [N m]."""
        self.io.x[:] = x
        np.negative(training_signal, out=self.io.minus_training)
        self.simulator.step()
        self.count_steps(1)
        return self.io.output.copy()

    def count_steps(self, steps: int) -> None:
        """Count ``steps`` steps taken (and their PES updates, if learning) in
        :meth:`activity`; :meth:`step` counts its own, a compiled loop its reach's."""
        self._activity_steps += steps
        if self.learning_rate != 0.0 and self.io.learning_gain != 0.0:
            self._weight_updates += steps * self.n_neurons * self.n_ensembles * self.n_output

    def activity(self) -> Activity:
        """Spikes and PES weight updates since :meth:`reset_activity` (or the build)."""
        return Activity(
            steps=self._activity_steps,
            spikes_per_neuron=self.simulator.spike_count.ravel().copy(),
            weight_updates=self._weight_updates,
            n_output=self.n_output,
            dt=self.dt,
        )

    def reset_activity(self) -> None:
        self.simulator.spike_count[...] = 0
        self._activity_steps = 0
        self._weight_updates = 0

    @property
    def weights(self) -> list[np.ndarray]:
        """Learned decoders, one (n_output, n_neurons) array per ensemble."""
        return self.simulator.weights

    def state(self) -> dict[str, np.ndarray]:
        """The simulator's full state (voltages, refractory times, filters, weights).

        The learning gain is not part of it: it follows the phase (set_learning_rate).
        """
        return self.simulator.state()

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        """Restore a :meth:`state` of a network built from the same parameters."""
        self.simulator.set_state(state)

    def close(self) -> None:
        self.simulator.close()
