"""The joint_range input scaling (no joint angle ever leaves the cube) and the count of
clipped inputs that every record's saturation columns come from."""

import numpy as np
import pytest

from neuroarm.adaptation.scaling import (
    ANGLE_CLIPPED,
    ANY_CLIPPED,
    N_CLIP_COUNTERS,
    InputScaling,
    joint_range_scaling,
)
from neuroarm.adaptation.sphere_maps import SCT
from neuroarm.plant.arm import Arm

# the shipped Jaco2's adapted joints 0-4: 0, 3 and 4 continuous, 1 and 2 limited (its MJCF)
HOME = np.array([2.0, 3.14, 1.57, 4.71, 0.0])
LIMITS = np.array(
    [[np.nan, np.nan], [0.872665, 5.41052], [0.331613, 5.95157], [np.nan, np.nan], [np.nan, np.nan]]
)
BOUNDS = np.array([3.0, 4.5, 3.0, 2.0, 3.0])


def scaling() -> InputScaling:
    return joint_range_scaling(HOME, LIMITS, BOUNDS, SCT, range_margin=0.0)


def counters() -> np.ndarray:
    return np.zeros(N_CLIP_COUNTERS, np.int64)


def test_the_means_and_scales_by_hand():
    s = scaling()
    # continuous: home and pi; limited: the range's middle and half its width; dq: 0, bound
    np.testing.assert_allclose(
        s.means, [2.0, (0.872665 + 5.41052) / 2, (0.331613 + 5.95157) / 2, 4.71, 0.0, 0, 0, 0, 0, 0]
    )
    np.testing.assert_allclose(
        s.variances,
        [np.pi, (5.41052 - 0.872665) / 2, (5.95157 - 0.331613) / 2, np.pi, np.pi, *BOUNDS],
    )
    assert s.periodic.tolist() == [True, False, False, True, True, *[False] * 5]


def test_the_shipped_jaco2_gives_the_same_scaling():
    arm = Arm.load("jaco2")
    joints = np.arange(5)
    from_arm = joint_range_scaling(
        arm.home_q[joints], arm.joint_limits[joints], BOUNDS, SCT, range_margin=0.0
    )
    np.testing.assert_allclose(from_arm.means, scaling().means, atol=0.002)  # HOME is rounded
    np.testing.assert_array_equal(from_arm.variances, scaling().variances)
    np.testing.assert_array_equal(from_arm.periodic, scaling().periodic)


def test_a_continuous_joint_a_whole_turn_on_gives_the_same_input():
    s = scaling()
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = HOME + rng.uniform(-3, 3, 5)
        q[[1, 2]] = rng.uniform(LIMITS[[1, 2], 0], LIMITS[[1, 2], 1])
        dq = rng.uniform(-1, 1, 5)
        turned = q.copy()
        turned[[0, 3, 4]] += 2 * np.pi * rng.integers(-20, 21, 3)
        # the same angle, rounded after up to 20 turns: the cube point agrees to ~1e-14
        np.testing.assert_allclose(s(turned, dq), s(q, dq), rtol=0, atol=1e-12)


def test_the_cube_coordinate_of_a_continuous_joint_by_hand():
    s = scaling()
    dq = np.zeros(5)
    for offset, cube in ((0.0, 0.5), (np.pi / 2, 0.75), (-np.pi / 2, 0.25), (1.5 * np.pi, 0.25)):
        q = HOME.copy()
        q[0] = HOME[0] + offset
        assert s.to_unit_cube(q, dq)[0] == pytest.approx(cube, abs=1e-15)


def test_no_joint_angle_coordinate_clips_anywhere_in_joint_space():
    s = scaling()
    rng = np.random.default_rng(1)
    clips = counters()
    n = 20000
    for _ in range(n):
        q = rng.uniform(-200, 200, 5)  # continuous joints: any number of turns
        q[[1, 2]] = rng.uniform(LIMITS[[1, 2], 0], LIMITS[[1, 2], 1])  # limited: their range
        dq = rng.uniform(-1, 1, 5) * BOUNDS  # within the bounds
        cube = s.to_unit_cube(q, dq, clips)
        assert np.all((cube >= 0) & (cube <= 1))
    # and at the limited joints' limits exactly, on the cube's faces, still unclipped
    for edge in (0, 1):
        q = HOME.copy()
        q[[1, 2]] = LIMITS[[1, 2], edge]
        np.testing.assert_allclose(s.to_unit_cube(q, np.zeros(5), clips)[[1, 2]], edge, atol=1e-15)
    assert clips.tolist() == [0, 0]


def test_a_winding_run_keeps_its_input_varying():
    """Joints 0, 3 and 4 wind tens of radians away from home, as under the calibrated
    scaling's runs: the input keeps varying with the state. Under a clipped scaling
    fitted near home the same states give one input."""
    s = scaling()
    calibrated = InputScaling(HOME.tolist() + [0.0] * 5, [0.12, 0.77, 0.65, 0.17, 0.35, *BOUNDS])
    t = np.linspace(0, 1, 500)
    qs = (
        HOME
        + np.outer(t, [-85.9, 0.5, 0.5, 93.2, -131.7])
        + 0.3 * np.sin(40 * np.outer(t, [1, 2, 3, 4, 5]))
    )
    dqs = 0.5 * np.cos(40 * np.outer(t, [1, 2, 3, 4, 5]))
    late = slice(100, None)  # after the joints have left the calibrated range
    ours = np.array([s(q, dq) for q, dq in zip(qs, dqs, strict=True)])[late]
    theirs = np.array([calibrated(q, dq) for q, dq in zip(qs, dqs, strict=True)])[late]
    assert ours.std(axis=0).min() > 0.02  # every sphere coordinate keeps moving
    assert theirs[:, 1:].std(axis=0).max() < 1e-12  # the collapse: (±1, 0, ..., 0)
    assert np.abs(theirs[:, 0]).min() == 1.0


def test_two_different_states_give_different_sphere_points():
    s = scaling()
    rng = np.random.default_rng(2)
    for _ in range(500):
        q = HOME + rng.uniform(-3, 3, 5)
        q[[1, 2]] = rng.uniform(LIMITS[[1, 2], 0] + 0.1, LIMITS[[1, 2], 1] - 0.1)
        dq = rng.uniform(-0.9, 0.9, 5) * BOUNDS
        other_q, other_dq = q.copy(), dq.copy()
        joint = rng.integers(10)
        (other_q if joint < 5 else other_dq)[joint % 5] += 0.05
        assert np.linalg.norm(s(q, dq) - s(other_q, other_dq)) > 1e-3


def test_the_count_of_a_hand_made_clipped_state():
    s = scaling()
    clips = counters()
    s(HOME, np.zeros(5), clips)  # home at rest: nothing clips
    assert clips.tolist() == [0, 0]
    fast = np.zeros(5)
    fast[1] = 1.01 * BOUNDS[1]  # one velocity past its bound
    s(HOME, fast, clips)
    assert clips.tolist() == [1, 0]
    past = HOME.copy()
    past[2] = LIMITS[2, 1] + 0.01  # a limited joint past its range (MuJoCo's soft limit)
    s(past, fast, clips)  # both clip in one call: one step with any, one with an angle
    assert (clips[ANY_CLIPPED], clips[ANGLE_CLIPPED]) == (2, 1)
    s(past, np.zeros(5), clips)
    assert clips.tolist() == [3, 2]
    on_bound = np.zeros(5)
    on_bound[0] = BOUNDS[0]  # exactly at the bound: on the cube's face, not clipped
    s(HOME, on_bound, clips)
    assert clips.tolist() == [3, 2]


def test_a_calibrated_scaling_off_its_posture_counts_angle_clips():
    calibrated = InputScaling(HOME.tolist() + [0.0] * 5, [0.12, 0.77, 0.65, 0.17, 0.35, *BOUNDS])
    clips = counters()
    q = HOME.copy()
    q[0] += 0.25  # 0.25 / 0.12 / 2 + 0.5 = 1.54: clipped
    calibrated(q, np.zeros(5), clips)
    calibrated(HOME + 0.1, np.zeros(5), clips)  # joint 0: 0.1 / 0.12 / 2 + 0.5 = 0.92
    assert clips.tolist() == [1, 1]


def test_nan_is_not_a_clip():
    clips = counters()
    scaling()(np.full(5, np.nan), np.zeros(5), clips)
    assert clips.tolist() == [0, 0]


@pytest.mark.parametrize(
    ("limits", "bounds", "message"),
    [
        (LIMITS[:4], BOUNDS, "limits of shape"),
        (LIMITS, BOUNDS[:4], "as many velocity bounds"),
        (LIMITS, [3.0, 0.0, 3.0, 2.0, 3.0], "velocity_bounds=.* is not allowed"),
    ],
)
def test_bad_joint_range_arguments_are_one_line(limits, bounds, message):
    with pytest.raises(ValueError, match=message):
        joint_range_scaling(HOME, limits, bounds, SCT, range_margin=0.0)


def test_the_range_margin_widens_only_the_limited_joints():
    s = joint_range_scaling(HOME, LIMITS, BOUNDS, SCT, range_margin=0.1)
    half = (LIMITS[1:3, 1] - LIMITS[1:3, 0]) / 2
    np.testing.assert_allclose(s.variances[1:3], half + 0.1)
    np.testing.assert_array_equal(s.variances[[0, 3, 4]], np.pi)
    clips = counters()
    for past, clipped in ((0.05, 0), (0.0999, 0), (0.1001, 1), (0.2, 2)):
        q = HOME.copy()
        q[2] = LIMITS[2, 0] - past  # below joint 2's lower limit
        s(q, np.zeros(5), clips)
        assert clips[ANGLE_CLIPPED] == clipped, past
