"""The classical integral term: PES with constant activities, its clamp, its phases."""

import nengo
import numpy as np
import pytest

from neuroarm.adaptation.integral import IntegralTerm

DT = 0.001


def training_signals(steps: int, n_output: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return 3.0 * np.sin(0.01 * np.arange(steps)[:, None] + np.arange(n_output)) + rng.normal(
        size=(steps, n_output)
    )


def pes_with_constant_activity(signals: np.ndarray, kappa: float, n_neurons: int = 7):
    """nengo's PES on n neurons whose activity is a constant 1 (rectified linear, gain 0,
    bias 1), decoders from zero, no synapses: the network stand-in of the docstring."""
    n_output = signals.shape[1]
    current = {"u": np.zeros(n_output)}
    with nengo.Network(seed=0) as net:
        minus_training = nengo.Node(lambda t: -current["u"], size_out=n_output)
        pre = nengo.Ensemble(
            n_neurons,
            1,
            neuron_type=nengo.RectifiedLinear(),
            gain=np.zeros(n_neurons),
            bias=np.ones(n_neurons),
        )
        output = nengo.Node(size_in=n_output)
        connection = nengo.Connection(
            pre.neurons,
            output,
            transform=np.zeros((n_output, n_neurons)),
            synapse=None,
            learning_rule_type=nengo.PES(learning_rate=kappa, pre_synapse=None),
        )
        nengo.Connection(minus_training, connection.learning_rule, synapse=None)
        probe = nengo.Probe(output, synapse=None)
    outputs = []
    with nengo.Simulator(net, dt=DT, progress_bar=False) as sim:
        for u in signals:
            current["u"] = u
            sim.step()
            outputs.append(sim.data[probe][-1].copy())
    return np.array(outputs)


# gain 0 makes nengo derive intercepts and max rates as inf / nan, which it never uses
@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")
@pytest.mark.filterwarnings("ignore:invalid value:RuntimeWarning")
@pytest.mark.parametrize("kappa", [1e-4, 0.5, 3.0])
def test_it_is_pes_with_every_activity_a_constant_one(kappa):
    signals = training_signals(400, 3)
    expected = pes_with_constant_activity(signals, kappa)
    term = IntegralTerm(3, ki=kappa, limit=1e9, dt=DT, learning_rate=1.0)
    got = np.array([term.step(None, u) for u in signals])
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
    assert np.abs(got).max() > 0, "it integrated something"


def test_the_clamp_holds_the_output_and_stops_wind_up():
    term = IntegralTerm(2, ki=10.0, limit=1.5, dt=DT, learning_rate=1.0)
    push = np.array([4.0, -4.0])
    outputs = np.array([term.step(None, push) for _ in range(1000)])  # would reach +-40
    np.testing.assert_array_equal(outputs[-1], [1.5, -1.5])
    assert np.abs(outputs).max() == 1.5
    # no wind-up: reversing the signal leaves the limit at once
    back = term.step(None, -push)
    assert back[0] == 1.5
    assert term.step(None, -push)[0] == pytest.approx(1.5 - 10.0 * DT * 4.0)


def test_a_frozen_phase_holds_the_integral_and_the_state_restores_it():
    term = IntegralTerm(1, ki=2.0, limit=10.0, dt=DT, learning_rate=5e-5)
    for _ in range(100):
        term.step(None, np.array([1.0]))
    held = term.state()
    term.set_learning_rate(0.0)
    for _ in range(100):
        term.step(None, np.array([5.0]))
    np.testing.assert_array_equal(term.integral, held["integral"])
    term.set_learning_rate(1e-4)  # twice the built rate: twice the gain
    before = term.integral.copy()
    term.step(None, np.array([1.0]))
    np.testing.assert_allclose(term.integral - before, 2 * 2.0 * DT * 1.0)
    term.set_state(held)
    np.testing.assert_array_equal(term.integral, held["integral"])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"ki": -1.0}, "ki=-1.0"), ({"limit": 0.0}, "limit=0.0"), ({"ki": float("nan")}, "ki=nan")],
)
def test_bad_gains_are_one_clear_error(kwargs, message):
    params = {"n_output": 2, "ki": 1.0, "limit": 1.0, "dt": DT, "learning_rate": 1.0, **kwargs}
    with pytest.raises(ValueError, match=f"IntegralTerm: {message} is not allowed"):
        IntegralTerm(**params)
