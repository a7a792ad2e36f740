"""Input scaling onto the unit sphere and its calibration fit."""

import numpy as np
import pytest
from nengo.dists import ScatteredHypersphere

from neuroarm.adaptation.scaling import InputScaling, fit_scaling


def test_scaled_input_lies_on_the_unit_sphere_with_one_more_dimension():
    scaling = InputScaling(np.zeros(10), np.ones(10))
    rng = np.random.default_rng(0)
    for _ in range(100):
        x = scaling(rng.normal(size=5), rng.normal(size=5))
        assert x.shape == (11,)
        assert np.linalg.norm(x) == pytest.approx(1.0, abs=1e-12)


def test_the_formula_step_by_step():
    means = np.array([1.0, -1.0, 0.5, 0.0])
    variances = np.array([2.0, 0.5, 1.0, 4.0])
    q, dq = np.array([2.0, -1.2]), np.array([0.5, 100.0])
    cube = np.clip((np.concatenate([q, dq]) - means) / variances / 2 + 0.5, 0, 1)
    np.testing.assert_allclose(cube, [0.75, 0.3, 0.5, 1.0])
    expected = ScatteredHypersphere.spherical_transform_tfww(cube[None].copy())[0]
    np.testing.assert_array_equal(InputScaling(means, variances)(q, dq), expected)


@pytest.mark.parametrize("n_joints", [1, 2, 5, 7])
def test_equals_nengos_transform_bit_for_bit(n_joints):
    """The fast path against nengo's own function, one sample per call as in the loop;
    a third of the inputs fall outside the cube and are clipped to exactly 0 or 1."""
    rng = np.random.default_rng(n_joints)
    means, variances = rng.normal(size=2 * n_joints), rng.uniform(0.2, 2.0, 2 * n_joints)
    scaling = InputScaling(means, variances)
    for _ in range(5000):
        q, dq = rng.normal(means.reshape(2, -1), 1.4 * variances.reshape(2, -1))
        cube = np.clip((np.concatenate([q, dq]) - means) / variances / 2 + 0.5, 0, 1)
        expected = ScatteredHypersphere.spherical_transform_tfww(cube[None].copy())[0]
        got = scaling(q, dq)
        np.testing.assert_array_equal(got.view(np.int64), expected.view(np.int64))


def test_nan_state_stays_nan():
    x = InputScaling(np.zeros(4), np.ones(4))(np.array([np.nan, 0.0]), np.zeros(2))
    assert np.isnan(x).any()


def test_out_of_range_states_are_clipped_not_nan():
    scaling = InputScaling(np.zeros(4), np.full(4, 0.1))
    x = scaling(np.array([1e6, -1e6]), np.array([np.pi, -50.0]))
    assert np.all(np.isfinite(x))
    assert np.linalg.norm(x) == pytest.approx(1.0)


def test_inputs_are_not_modified():
    scaling = InputScaling(np.zeros(4), np.ones(4))
    q, dq = np.array([0.2, 0.3]), np.array([0.1, -0.1])
    scaling(q, dq)
    np.testing.assert_array_equal(q, [0.2, 0.3])
    np.testing.assert_array_equal(dq, [0.1, -0.1])


def test_fit_scaling_uses_mean_and_n_std_times_std_with_a_floor():
    rng = np.random.default_rng(1)
    states = np.column_stack([rng.normal(3.0, 0.5, 5000), np.full(5000, 7.0)])
    fitted = fit_scaling(states, n_std=2.0, min_variance=1e-3)
    np.testing.assert_allclose(fitted.means, states.mean(axis=0))
    np.testing.assert_allclose(fitted.variances, [2.0 * states[:, 0].std(), 1e-3])


@pytest.mark.parametrize(
    ("means", "variances", "message"),
    [
        ([0.0, 0.0], [1.0], "equal length"),
        ([0.0], [0.0], "variances=\\[0.0\\] is not allowed: finite numbers, all > 0"),
        ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], "an even number"),
        ([np.nan, 0.0], [1.0, 1.0], "means=\\[nan, 0.0\\] is not allowed: finite numbers"),
    ],
)
def test_bad_scaling_is_refused(means, variances, message):
    with pytest.raises(ValueError, match=message):
        InputScaling(np.array(means), np.array(variances))
