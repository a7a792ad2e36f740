"""The variance components' intervals and verdicts, by hand (variance_rule.md)."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.studies.variance import report as variance_report
from neuroarm.studies.variance.measure import (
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


def test_a_reading_is_judged_only_with_both_designs_at_ten_runs():
    rows = []
    for reading, n_network, n_targets in (("a", 10, 10), ("b", 10, 9), ("c", 0, 10)):
        rows += [{"reading": reading, "design": NETWORK}] * n_network
        rows += [{"reading": reading, "design": TARGETS}] * n_targets
    counts = variance_report.design_counts(pd.DataFrame(rows))
    assert counts[("b", TARGETS)] == 9 and counts[("c", NETWORK)] == 0
    assert variance_report.complete_readings(counts) == {"a"}


def test_the_table_withholds_the_verdict_of_an_incomplete_reading():
    rng = np.random.default_rng(3)
    rows = []
    for reading in ("a", "b"):
        for design, scale in ((NETWORK, 1.0), (TARGETS, 10.0)):
            for seed in range(10):
                rows.append({"reading": reading, "design": design, "seed": seed,
                             "test_mean": 800 + scale * rng.normal(0, 20),
                             "train_mean": 900 + scale * rng.normal(0, 20)})  # fmt: skip
    found = components(pd.DataFrame(rows))
    assert {c.verdict for c in found} == {TARGETS_DOMINATE}
    shown = variance_report.table(found, {"a"}, half=20.0).set_index(["reading", "number"]).verdict
    assert set(shown.loc["a"]) == {TARGETS_DOMINATE}
    assert set(shown.loc["b"]) == {variance_report.NOT_JUDGED}


def test_the_implication_sets_a_new_draws_sd_beside_the_papers_half_width():
    """s2 network 9 and s2 targets 16 give one new draw's sd 5 (sqrt 25): 2.5 times a
    half-width of 2; the targets' share 16 / 25 = 0.64. An unjudged reading is left out."""
    from neuroarm.studies.common.stats import Estimate
    from neuroarm.studies.variance.measure import Components

    def made(reading: str) -> Components:
        return Components(reading, "test_mean", 10, 10, Estimate(9.0), Estimate(16.0),
                          Estimate(16 / 9), 0.64, NEITHER, 5.0)  # fmt: skip

    text = variance_report.implication([made("a"), made("b")], {"a"}, 2.0)
    assert (
        "- a, test_mean: one new draw's sd 5 steps, 2.5 times the half-width (2.0 steps); "
        "the targets' share 0.64 (neither shown to dominate)." in text.splitlines()
    )
    assert "- b," not in text
    assert variance_report.implication([made("b")], {"a"}, 2.0) == "No reading is judged yet.\n"
