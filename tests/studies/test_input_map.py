"""The input-map rule's verdicts at and around their thresholds (hand-worked)."""

import numpy as np
import pytest

from neuroarm.studies.input_map.measure import MATTERS, NONE, SMALL, judge


@pytest.mark.parametrize(
    ("differences", "number", "verdict"),
    [
        ([-0.10] * 4, "test_mean", MATTERS),  # exactly 10%, no spread: the CI is the point
        ([-0.0999] * 4, "test_mean", SMALL),  # just under 10%
        ([0.15, 0.12, 0.11], "train_mean", MATTERS),
        ([0.2, -0.2, 0.1, -0.1], "test_mean", NONE),  # the interval includes 0
        ([5.0] * 3, "test_reach", MATTERS),  # exactly 5 points
        ([4.99] * 3, "test_reach", SMALL),
        ([-6.0, 6.0], "train_reach", NONE),
    ],
)
def test_the_verdicts(differences, number, verdict):
    assert judge(np.array(differences), number).verdict == verdict


def test_the_interval_is_students_t_on_the_paired_differences():
    d = np.array([-0.30, -0.11, -0.23])
    got = judge(d, "test_mean")
    half = 4.302652729911275 * d.std(ddof=1) / np.sqrt(3)  # t(0.975, 2)
    assert (got.mean, got.low, got.high) == pytest.approx(
        (d.mean(), d.mean() - half, d.mean() + half)
    )
    assert got.lower == 3 and got.n == 3


def test_one_pair_gives_no_interval_and_no_verdict():
    assert judge(np.array([-0.5]), "test_mean").verdict == NONE
