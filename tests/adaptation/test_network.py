"""The adaptive network: built from nengo objects as the spec says, and learning with PES."""

import nengo
import numpy as np
import pytest
from nengo.dists import CosineSimilarity, ScatteredHypersphere

from neuroarm.adaptation import DynamicsAdaptation, InterceptTriangle


def small(**kwargs):
    params = {"n_input": 4, "n_output": 2, "n_neurons": 60, "n_ensembles": 2, "seed": 3,
              "backend": "nengo"}  # fmt: skip
    return DynamicsAdaptation(**{**params, **kwargs})


def drive(adaptation, steps, training=(1.0, -0.5), seed=0):
    """Feed a slowly turning input and a constant training signal; return the outputs."""
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=adaptation.dimensions)
    outputs = []
    for step in range(steps):
        x = direction + np.sin(0.01 * step) * np.roll(direction, 1)
        outputs.append(adaptation.step(x / np.linalg.norm(x), np.asarray(training)))
    return np.array(outputs)


def test_network_is_made_of_nengo_objects_as_the_spec_says():
    adaptation = small(learning_rate=1e-4)
    net = adaptation.net
    assert len(net.ensembles) == 2
    for ensemble, connection in zip(net.ensembles, net.learned_connections, strict=True):
        assert isinstance(ensemble, nengo.Ensemble)
        assert ensemble.n_neurons == 60 and ensemble.dimensions == 5
        assert ensemble.radius == pytest.approx(np.sqrt(5))
        assert isinstance(ensemble.neuron_type, nengo.LIF)
        assert isinstance(connection.learning_rule_type, nengo.PES)
        assert connection.learning_rule_type.learning_rate == 1e-4
        assert connection.learning_rule_type.pre_synapse.tau == 0.005
        assert connection.synapse.tau == 0.2
        assert connection.pre_obj is ensemble.neurons or connection.pre_obj == ensemble.neurons
        np.testing.assert_array_equal(connection.transform.init, np.zeros((2, 60)))
    sim = adaptation.simulator.simulator
    for ensemble in net.ensembles:
        encoders = sim.data[ensemble].encoders
        np.testing.assert_allclose(np.linalg.norm(encoders, axis=1), 1.0)


def test_intercepts_and_encoders_are_drawn_from_the_seed_as_the_spec_says():
    adaptation = small()
    rng = np.random.RandomState(3)
    expected_intercepts = [
        CosineSimilarity(7).ppf(1 - rng.triangular(0.35, 0.45, 0.55, size=60)) for _ in range(2)
    ]
    expected_encoders = [
        ScatteredHypersphere(surface=True).sample(60, 5, rng=rng) for _ in range(2)
    ]
    for got, expected in zip(adaptation.intercepts, expected_intercepts, strict=True):
        np.testing.assert_array_equal(got, expected)
    for got, expected in zip(adaptation.encoders, expected_encoders, strict=True):
        np.testing.assert_array_equal(got, expected)
    built = adaptation.simulator.simulator.data[adaptation.net.ensembles[0]]
    np.testing.assert_allclose(built.intercepts, expected_intercepts[0])


def test_given_intercepts_and_encoders_are_used():
    encoders = [np.tile(np.eye(5)[0], (60, 1))] * 2
    intercepts = [np.full(60, 0.1)] * 2
    adaptation = small(encoders=encoders, intercepts=intercepts)
    built = adaptation.simulator.simulator.data[adaptation.net.ensembles[1]]
    np.testing.assert_allclose(built.encoders, encoders[1])
    np.testing.assert_array_equal(built.intercepts, intercepts[1])


def test_without_learning_the_output_stays_zero():
    outputs = drive(small(learning_rate=0.0), 300)
    np.testing.assert_array_equal(outputs, 0.0)


def test_pes_moves_the_output_along_the_training_signal():
    outputs = drive(small(learning_rate=1e-3), 1500, training=(1.0, -0.5))
    assert outputs[-1, 0] > 0.05 and outputs[-1, 1] < -0.025
    assert np.all(np.isfinite(outputs))


def test_same_seed_same_network_and_outputs_to_the_last_bit():
    """Builds differ in nengo's operator order; the numbers must not."""
    builds = [small(learning_rate=1e-4, n_ensembles=5) for _ in range(4)]
    outputs = [drive(build, 400) for build in builds]
    for other, build in zip(outputs[1:], builds[1:], strict=True):
        np.testing.assert_array_equal(other, outputs[0])
        for wa, wb in zip(build.weights, builds[0].weights, strict=True):
            np.testing.assert_array_equal(wa, wb)


def test_a_learning_gain_equals_building_at_that_rate():
    reference = small(learning_rate=1e-4)
    gated = small(learning_rate=4e-4)
    gated.set_learning_rate(1e-4)
    np.testing.assert_allclose(drive(gated, 800), drive(reference, 800), rtol=1e-10, atol=1e-14)


def test_learning_rate_zero_freezes_the_weights():
    adaptation = small(learning_rate=1e-3)
    drive(adaptation, 300)
    adaptation.set_learning_rate(0.0)
    drive(adaptation, 30)  # let the 5 ms / 12 ms filters settle; no learning from here
    frozen = adaptation.weights
    drive(adaptation, 300)
    for before, after in zip(frozen, adaptation.weights, strict=True):
        np.testing.assert_array_equal(before, after)


def test_a_network_built_without_learning_cannot_be_switched_on():
    with pytest.raises(ValueError, match="built with learning_rate 0"):
        small(learning_rate=0.0).set_learning_rate(1e-4)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_neurons": 0}, "n_neurons=0 is not allowed: an integer >= 1"),
        ({"learning_rate": -1.0}, "learning_rate=-1.0 is not allowed: a number >= 0"),
        ({"backend": "loihi"}, "backend='loihi' is not allowed: one of \\('nengo', 'fused'\\)"),
        ({"intercepts": [np.zeros(3)] * 2}, r"intercepts per ensemble must have shape \(60,\)"),
    ],
)
def test_bad_arguments_are_refused_with_the_rule(kwargs, message):
    with pytest.raises(ValueError, match=message):
        small(**kwargs)


def test_bad_intercept_triangle_is_refused():
    with pytest.raises(ValueError, match="left <= mode <= right"):
        InterceptTriangle(0.5, 0.4, 0.6)


@pytest.mark.parametrize("backend", ["nengo", "fused"])
def test_pes_divided_by_its_own_size_at_the_reference_size_is_nengos_rule(backend):
    default = small(learning_rate=1e-4, backend=backend)
    at_reference = small(learning_rate=1e-4, backend=backend, pes_reference_neurons=60)
    np.testing.assert_array_equal(drive(at_reference, 300), drive(default, 300))
    for wa, wb in zip(at_reference.weights, default.weights, strict=True):
        np.testing.assert_array_equal(wa, wb)


@pytest.mark.parametrize("reference, factor", [(30, 2.0), (120, 0.5)])
def test_pes_divided_by_a_reference_size_scales_every_step_by_n_over_it(reference, factor):
    """With no feedback from the output to the input or the error, PES's weights are a sum
    of steps linear in the rate: dividing by n_ref instead of n = 60 scales them by 60 / n_ref."""
    default = small(learning_rate=1e-4)
    scaled = small(learning_rate=1e-4, pes_reference_neurons=reference)
    drive(default, 300), drive(scaled, 300)
    assert scaled.pes_learning_rate == pytest.approx(1e-4 * factor)
    for ws, wd in zip(scaled.weights, default.weights, strict=True):
        assert np.abs(wd).max() > 0
        np.testing.assert_allclose(ws, factor * wd, rtol=1e-9, atol=1e-300)


def test_a_reference_size_below_one_is_refused():
    with pytest.raises(ValueError, match="pes_reference_neurons"):
        small(pes_reference_neurons=0)
