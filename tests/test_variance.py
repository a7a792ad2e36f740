"""The variance components' intervals and verdicts, by hand (variance_rule.md)."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.analysis.variance import (
    NEITHER,
    NETWORK,
    NETWORK_DOMINATES,
    TARGETS,
    TARGETS_DOMINATE,
    components,
    ratio_interval,
    variance_interval,
)


def test_the_chi_square_interval_by_hand():
    x = np.array([1.0, 2.0, 4.0, 7.0])
    s2 = x.var(ddof=1)
    got = variance_interval(x)
    assert got.value == pytest.approx(s2)
    assert got.low == pytest.approx(3 * s2 / stats.chi2.ppf(0.975, 3))
    assert got.high == pytest.approx(3 * s2 / stats.chi2.ppf(0.025, 3))


def test_the_f_interval_by_hand():
    a, b = np.arange(10.0) * 3, np.arange(10.0)
    got = ratio_interval(a, b)
    assert got.value == pytest.approx(9.0)
    assert got.low == pytest.approx(9.0 / stats.f.ppf(0.975, 9, 9))
    assert got.high == pytest.approx(9.0 / stats.f.ppf(0.025, 9, 9))


def frame(network, targets):
    rows = [{"reading": "r", "design": NETWORK, "test_mean": v, "train_mean": v} for v in network]
    rows += [{"reading": "r", "design": TARGETS, "test_mean": v, "train_mean": v} for v in targets]
    return pd.DataFrame(rows)


@pytest.mark.parametrize(
    ("scale", "verdict"),
    # targets' sd = scale x the network's, 10 runs each: F(9, 9) 95% bounds ~ 0.25-4.03
    [
        (5.0, TARGETS_DOMINATE),
        (0.2, NETWORK_DOMINATES),
        (1.0, NEITHER),
        # ratio 4.1: the interval's low end just above 1; ratio 3.0: just below (0.75)
        (np.sqrt(4.1), TARGETS_DOMINATE),
        (np.sqrt(3.0), NEITHER),
        (np.sqrt(1 / 4.1), NETWORK_DOMINATES),
        (np.sqrt(1 / 3.0), NEITHER),
    ],
)
def test_the_verdict_follows_the_f_interval(scale, verdict):
    base = np.linspace(-1, 1, 10) * 100 + 800
    found = components(frame(base, (base - 800) * scale + 800))
    assert {c.number: c.verdict for c in found} == {"test_mean": verdict, "train_mean": verdict}
    share = scale**2 / (scale**2 + 1)
    assert found[0].share_targets == pytest.approx(share)
