"""The adaptive network of DeWolf et al. (2016) as nengo objects (the-paper.md#network).

    input Node (n+1 values on the unit sphere)
      │ Lowpass(tau_input)                                     for each of n_ensembles:
      ▼
    Ensemble: n_neurons LIF, n+1 dims, radius, encoders ~ ScatteredHypersphere(surface),
              intercepts = CosineSimilarity(n+3).ppf(1 - u), u ~ triangular(0.35, 0.45, 0.55)
      │ .neurons, transform zeros(n_output, n_neurons), Lowpass(tau_output),
      │ learning_rule_type PES(learning_rate, pre_synapse)
      ▼
    output Node: one slice of n_output per ensemble; the output is their sum [N m]

    training Node (-training signal) ─Lowpass(tau_training)─► gate Node ─► learning rules

The gate node multiplies the filtered error by ``learning_gain`` (1 by default). PES is
linear in its error, so a gain k makes the rule learn at k * learning_rate from that step
on: this is how a phase runs at another learning rate (0 for a frozen test phase) in
one built network. With k = 1 the error reaching PES is bit-for-bit the spec's.

Each ensemble writes its own slice of the output node and the slices are summed in a
fixed order outside the network. This equals all ensembles feeding one n_output node,
but nengo's operator order (and so the order it adds several connections into one
signal, which changes the last bit) varies from build to build; with one writer per
element the result is bit-for-bit reproducible.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import nengo
import numpy as np
from nengo.dists import CosineSimilarity, ScatteredHypersphere

from neuroarm.checks import Param, Rule

FRACTION = Rule(lambda v: 0.0 <= v <= 1.0, "a fraction in [0, 1] (left <= mode <= right)")
# the triangle each neuron's active proportion u of the sphere is drawn from; the
# intercept is CosineSimilarity(d + 2).ppf(1 - u)
INTERCEPT_PARAMS = {
    "left": Param(0.35, FRACTION, "the triangle's lowest active proportion u"),
    "mode": Param(0.45, FRACTION, "its most likely u"),
    "right": Param(0.55, FRACTION, "its highest u"),
}


@dataclass(frozen=True)
class InterceptTriangle:
    """Triangular distribution of u = the active proportion of the sphere per neuron."""

    left: float = INTERCEPT_PARAMS["left"].default
    mode: float = INTERCEPT_PARAMS["mode"].default
    right: float = INTERCEPT_PARAMS["right"].default

    def __post_init__(self) -> None:
        if not 0.0 <= self.left <= self.mode <= self.right <= 1.0 or self.left == self.right:
            raise ValueError(
                "intercepts: need 0 <= left <= mode <= right <= 1 with left < right, "
                f"got left={self.left}, mode={self.mode}, right={self.right}"
            )


def draw_intercepts(
    n_neurons: int, dimensions: int, triangle: InterceptTriangle, rng: np.random.RandomState
) -> np.ndarray:
    """intercept = CosineSimilarity(d + 2).ppf(1 - u), u ~ triangular(left, mode, right)."""
    u = rng.triangular(triangle.left, triangle.mode, triangle.right, size=n_neurons)
    return CosineSimilarity(dimensions + 2).ppf(1.0 - u)


def draw_encoders(n_neurons: int, dimensions: int, rng: np.random.RandomState) -> np.ndarray:
    """Encoders scattered over the surface of the unit hypersphere."""
    return ScatteredHypersphere(surface=True).sample(n_neurons, dimensions, rng=rng)


@dataclass
class NodeIO:
    """What the network's nodes read and write each step: the loop's side of the network.

    ``x``: scaled joint state (input node); ``minus_training``: -u_train (training node);
    ``learning_gain``: the gate's gain; ``output``: u_adapt, summed over ensembles [N m].
    """

    x: np.ndarray
    minus_training: np.ndarray
    output: np.ndarray
    learning_gain: float = 1.0

    @classmethod
    def zeros(cls, dimensions: int, n_output: int) -> NodeIO:
        return cls(np.zeros(dimensions), np.zeros(n_output), np.zeros(n_output))


@dataclass
class AdaptationNetwork:
    """The built-to-be nengo network and the objects a simulator backend needs."""

    network: nengo.Network
    ensembles: list[nengo.Ensemble]
    learned_connections: list[nengo.Connection]
    input_node: nengo.Node
    training_node: nengo.Node
    gate_node: nengo.Node
    output_node: nengo.Node


def pes_learning_rate(learning_rate: float, n_neurons: int, reference_neurons: int | None) -> float:
    """The rate to build nengo's PES with, so that it steps as asked.

    nengo's PES steps each decoder by -learning_rate * dt / n_neurons * error * activity,
    so the decoded output learns at a speed independent of n_neurons (since nengo 2.1.0).
    ``reference_neurons`` None keeps that rule. An integer n_ref builds PES with
    learning_rate * n_neurons / n_ref, whose step is -learning_rate * dt / n_ref * error *
    activity, as a rule not divided by the ensemble's size would take: a hypothesis test,
    never the paper's method. At n_neurons = n_ref it is nengo's rule to the last bit.
    """
    if reference_neurons is None:
        return float(learning_rate)
    return float(learning_rate) * (n_neurons / reference_neurons)


def build_network(
    *,
    dimensions: int,
    n_output: int,
    n_neurons: int,
    n_ensembles: int,
    learning_rate: float,
    seed: int,
    radius: float,
    encoders: list[np.ndarray],
    intercepts: list[np.ndarray],
    neuron_types: list[nengo.neurons.NeuronType],
    max_rates: list[np.ndarray] | None = None,
    initial_weights: list[np.ndarray] | None = None,
    tau_input: float,
    tau_output: float,
    tau_training: float,
    pes_pre_synapse: float,
    io: NodeIO,
) -> AdaptationNetwork:
    """Assemble the network; its nodes read and write ``io``. ``max_rates`` and
    ``initial_weights`` (one array per ensemble) default to nengo's max-rate
    distribution and zeros."""

    def write_output(t: float, per_ensemble: np.ndarray) -> None:
        # summed in a fixed order (ensemble 0, 1, ...) for bit-reproducible outputs
        np.sum(per_ensemble.reshape(n_ensembles, n_output), axis=0, out=io.output)

    with nengo.Network(label="dynamics adaptation", seed=seed) as network:
        input_node = nengo.Node(lambda t: io.x, size_out=dimensions, label="input")
        training_node = nengo.Node(
            lambda t: io.minus_training, size_out=n_output, label="minus training signal"
        )
        gate_node = nengo.Node(
            lambda t, error: io.learning_gain * error, size_in=n_output, label="learning gate"
        )
        output_node = nengo.Node(write_output, size_in=n_ensembles * n_output, label="output")
        nengo.Connection(training_node, gate_node, synapse=nengo.Lowpass(tau_training))

        ensembles, learned = [], []
        for index in range(n_ensembles):
            rates = {} if max_rates is None else {"max_rates": max_rates[index]}
            ensemble = nengo.Ensemble(
                n_neurons,
                dimensions,
                radius=radius,
                encoders=encoders[index],
                intercepts=intercepts[index],
                neuron_type=neuron_types[index],
                label=f"adapt[{index}]",
                **rates,
            )
            nengo.Connection(input_node, ensemble, synapse=nengo.Lowpass(tau_input))
            connection = nengo.Connection(
                ensemble.neurons,
                output_node[index * n_output : (index + 1) * n_output],
                transform=(
                    np.zeros((n_output, n_neurons))
                    if initial_weights is None
                    else initial_weights[index]
                ),
                synapse=nengo.Lowpass(tau_output),
                learning_rule_type=nengo.PES(
                    learning_rate=learning_rate, pre_synapse=nengo.Lowpass(pes_pre_synapse)
                ),
            )
            nengo.Connection(gate_node, connection.learning_rule, synapse=None)
            ensembles.append(ensemble)
            learned.append(connection)

    return AdaptationNetwork(
        network, ensembles, learned, input_node, training_node, gate_node, output_node
    )


def per_ensemble(
    arrays: Sequence[np.ndarray] | None, n_ensembles: int, shape: tuple[int, ...], name: str
) -> list[np.ndarray] | None:
    """One float array of ``shape`` per ensemble, checked (one error line naming ``name``
    otherwise); None stays None."""
    if arrays is None:
        return None
    if len(arrays) != n_ensembles:
        raise ValueError(f"{name} needs one array per ensemble ({n_ensembles}), got {len(arrays)}")
    checked = [np.asarray(array, dtype=float) for array in arrays]
    for array in checked:
        if array.shape != shape:
            raise ValueError(f"{name} per ensemble must have shape {shape}, got {array.shape}")
    return checked
