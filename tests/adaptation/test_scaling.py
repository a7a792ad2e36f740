"""Input scaling onto the unit sphere and its calibration fit: the reference's map (sct)
against abr_control's own outputs and nengo's function, and the earlier map (tfww)."""

from pathlib import Path

import numpy as np
import pytest
from nengo.dists import ScatteredHypersphere
from scipy.special import betaincinv

from neuroarm.adaptation.scaling import InputScaling, fit_scaling

REFERENCE = Path(__file__).parents[1] / "data" / "abr_control" / "scaling.npz"
# worst difference measured against nengo's numpy evaluation (its SIMD sin/cos/arcsin
# differ from the C library's in the last bit): 4.4e-16 on unit vectors
SCT_TOLERANCE = 1e-15


def unit_cube(states, means, variances):
    return np.clip((states - means) / variances / 2 + 0.5, 0, 1)


def reference_states():
    ref = np.load(REFERENCE)
    return ref["means"], ref["variances"], ref["states"], ref["sphere"]


def test_the_default_map_is_the_references_on_its_own_outputs():
    means, variances, states, sphere = reference_states()
    scaling = InputScaling(means, variances)
    assert scaling.input_map == "sct"
    ours = np.array([scaling(state[:5], state[5:]) for state in states])
    np.testing.assert_allclose(ours, sphere, rtol=0, atol=SCT_TOLERANCE)
    # the 50 states on the cube's faces and centre are where a reflection or a branch
    # would go wrong
    np.testing.assert_allclose(ours[500:], sphere[500:], rtol=0, atol=SCT_TOLERANCE)


def test_nengos_sct_is_the_references_map_and_tfww_is_not():
    means, variances, states, sphere = reference_states()
    cube = unit_cube(states, means, variances)
    # equal but for the last bit: numpy's SIMD sin/cos/arcsin kernels differ by CPU (on an
    # AMD EPYC with AVX2, 276 of 6050 coordinates by up to 4.4e-16 from the reference's)
    sct = ScatteredHypersphere.spherical_transform_sct(cube)
    np.testing.assert_allclose(sct, sphere, rtol=0, atol=SCT_TOLERANCE)
    tfww = np.array([InputScaling(means, variances, "tfww")(s[:5], s[5:]) for s in states])
    assert np.abs(tfww - sphere).max() > 1.0, "tfww is another map of the cube"


@pytest.mark.parametrize("n_joints", [1, 2, 5, 7])
def test_sct_equals_nengos_function_one_sample_at_a_time(n_joints):
    """A third of the inputs fall outside the cube and are clipped to exactly 0 or 1."""
    rng = np.random.default_rng(n_joints)
    means, variances = rng.normal(size=2 * n_joints), rng.uniform(0.2, 2.0, 2 * n_joints)
    scaling = InputScaling(means, variances, "sct")
    for _ in range(2000):
        q, dq = rng.normal(means.reshape(2, -1), 1.4 * variances.reshape(2, -1))
        cube = unit_cube(np.concatenate([q, dq]), means, variances)
        expected = ScatteredHypersphere.spherical_transform_sct(cube[None].copy())[0]
        np.testing.assert_allclose(scaling(q, dq), expected, rtol=0, atol=SCT_TOLERANCE)


def test_sct_by_hand_in_two_dimensions():
    """One joint: the cube (c0, c1) maps to (cos a0, sin a0 cos a1, sin a0 sin a1) with
    a0 = pi t0, t0 = arcsin(sqrt(I^-1(1, 1/2; 2 r0))) / pi, and a1 = 2 pi t1,
    t1 = arcsin(sqrt(I^-1(1/2, 1/2; 2 r1))) / pi, where I^-1(1/2, 1/2; p) = sin^2(pi p / 2)
    (the arcsine law) gives t1 = r1 (reflected back: t1 = c1), and I(z; 1, 1/2) =
    1 - sqrt(1 - z) gives z0 = 1 - (1 - 2 r0)^2."""
    c0, c1 = 0.3, 0.8
    z0 = 1 - (1 - 2 * c0) ** 2
    a0 = np.arcsin(np.sqrt(z0))
    a1 = 2 * np.pi * c1
    expected = [np.cos(a0), np.sin(a0) * np.cos(a1), np.sin(a0) * np.sin(a1)]
    # q = 2 (c - 1/2) with means 0 and scales 1 lands on the cube point (c0, c1)
    got = InputScaling(np.zeros(2), np.ones(2))(np.array([2 * c0 - 1]), np.array([2 * c1 - 1]))
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15)
    assert betaincinv(1.0, 0.5, 2 * c0) == pytest.approx(z0, abs=1e-15)


def test_sct_centre_of_the_cube_is_the_equator_point():
    """c = 1/2 everywhere: every angle is pi/2 (the last pi), so y = (0, ..., 0, -1, 0)."""
    got = InputScaling(np.zeros(4), np.ones(4))(np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(got, [0, 0, 0, -1, 0], rtol=0, atol=1e-15)


@pytest.mark.parametrize("input_map", ["sct", "tfww"])
def test_scaled_input_lies_on_the_unit_sphere_with_one_more_dimension(input_map):
    scaling = InputScaling(np.zeros(10), np.ones(10), input_map)
    rng = np.random.default_rng(0)
    for _ in range(100):
        x = scaling(rng.normal(size=5), rng.normal(size=5))
        assert x.shape == (11,)
        assert np.linalg.norm(x) == pytest.approx(1.0, abs=1e-12)


def test_an_unknown_map_is_refused():
    with pytest.raises(ValueError, match="input_map='sphere' is not allowed"):
        InputScaling(np.zeros(2), np.ones(2), "sphere")


def test_the_tfww_formula_step_by_step():
    means = np.array([1.0, -1.0, 0.5, 0.0])
    variances = np.array([2.0, 0.5, 1.0, 4.0])
    q, dq = np.array([2.0, -1.2]), np.array([0.5, 100.0])
    cube = np.clip((np.concatenate([q, dq]) - means) / variances / 2 + 0.5, 0, 1)
    np.testing.assert_allclose(cube, [0.75, 0.3, 0.5, 1.0])
    expected = ScatteredHypersphere.spherical_transform_tfww(cube[None].copy())[0]
    np.testing.assert_array_equal(InputScaling(means, variances, "tfww")(q, dq), expected)


@pytest.mark.parametrize("n_joints", [1, 2, 5, 7])
def test_tfww_equals_nengos_transform_bit_for_bit(n_joints):
    """The fast path against nengo's own function, one sample per call as in the loop;
    a third of the inputs fall outside the cube and are clipped to exactly 0 or 1."""
    rng = np.random.default_rng(n_joints)
    means, variances = rng.normal(size=2 * n_joints), rng.uniform(0.2, 2.0, 2 * n_joints)
    scaling = InputScaling(means, variances, "tfww")
    for _ in range(5000):
        q, dq = rng.normal(means.reshape(2, -1), 1.4 * variances.reshape(2, -1))
        cube = np.clip((np.concatenate([q, dq]) - means) / variances / 2 + 0.5, 0, 1)
        expected = ScatteredHypersphere.spherical_transform_tfww(cube[None].copy())[0]
        got = scaling(q, dq)
        np.testing.assert_array_equal(got.view(np.int64), expected.view(np.int64))


@pytest.mark.parametrize("input_map", ["sct", "tfww"])
def test_nan_state_stays_nan(input_map):
    x = InputScaling(np.zeros(4), np.ones(4), input_map)(np.array([np.nan, 0.0]), np.zeros(2))
    assert np.isnan(x).any()


@pytest.mark.parametrize("input_map", ["sct", "tfww"])
def test_out_of_range_states_are_clipped_not_nan(input_map):
    scaling = InputScaling(np.zeros(4), np.full(4, 0.1), input_map)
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
